// Campaigns of a designed gain set (recipes/campaign.hpp): the [campaign] table of a design
// file, the recipes' sample evaluators (a nominal sample passes; statistics are bit-identical
// for any thread count), sample parameters applied to a scenario, the margin of a sample, and
// a design refused by the worst-case search's counterexample.
#include <gtest/gtest.h>

#include <fstream>
#include <stdexcept>
#include <string>

#include "smc/synth/recipes/campaign.hpp"
#include "smc/synth/recipes/eha.hpp"
#include "smc/synth/recipes/electropneumatic.hpp"

namespace smc::synth::recipes {
namespace {

const std::string kEha = std::string(SMCSYNTH_TEST_DATA_DIR) + "/../../examples/eha_case3.toml";

std::string text_of(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::string write(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

TEST(CampaignSection, TheExampleDeclaresItsBoxAndTheErrorsNameTheKey) {
  const EhaDesignSpec spec = read_eha_design(kEha);
  ASSERT_TRUE(spec.campaign.present);
  EXPECT_EQ(spec.campaign.samples, 64U);
  EXPECT_EQ(spec.campaign.scenario, "case-III-step-P1");
  EXPECT_EQ(spec.campaign.set.parameters.size(), 8U);
  ASSERT_TRUE(spec.campaign.max_failure_probability.has_value());
  const std::string text = text_of(kEha);
  const auto fails_with = [&](const std::string& from, const std::string& to, const std::string& what) {
    const auto at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    const std::string path = write("campaign_bad.toml", text.substr(0, at) + to + text.substr(at + from.size()));
    try {
      (void)read_eha_design(path);
      ADD_FAILURE() << "expected an error containing '" << what << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  fails_with("name = \"plant.mass\"", "name = \"plant.weight\"", "unknown override 'weight'");
  fails_with("name = \"plant.mass\"", "name = \"mass\"", "expected plant.<override key>");
  fails_with("name = \"plant.mass\"\ndistribution = \"uniform\"\nlow = 19.76", "name = \"plant.mass\"\ndistribution = \"uniform\"\nlow = -5.0",
             "campaign.parameter");
  fails_with("distribution = \"normal\"", "distribution = \"lognormal\"", "distribution");
  fails_with("scenario = \"case-III-step-P1\"", "scenario = \"nope\"", "campaign.scenario");
  fails_with("seed = 11\n", "seed = 11\nsamplez = 3\n", "campaign.samplez: unknown key");
}

TEST(CampaignSamples, ParametersApplyToTheScenarioAndTheMarginIsTheTightestCheck) {
  verify::Scenario s;
  const auto rest = apply_sample_parameters(
      s, {{"plant.mass", 21.0}, {"scenario.noise_std", 1e-6}, {"scenario.disturbance", 3.0}, {"controller.h_hat", 0.2}});
  EXPECT_EQ(s.parameter_overrides.at("mass"), 21.0);
  EXPECT_EQ(s.noise_std, 1e-6);
  EXPECT_EQ(rest.size(), 1U);
  EXPECT_THROW(apply_sample_parameters(s, {{"scenario.colour", 1.0}}), std::invalid_argument);
  verify::MetricTable t;
  t.add("a", 0.5);
  t.add("b", 0.0);
  const auto checks = verify::check_requirements(
      {{"a", verify::Comparison::at_most, 1.0}, {"b", verify::Comparison::at_most, 0.0}}, t).checks;
  const auto o = sample_outcome(true, "", t, checks);
  EXPECT_TRUE(o.pass);
  EXPECT_DOUBLE_EQ(o.min_margin, 0.5);  // the zero-limit check holds and has no relative margin
  t.entries[1].second = 2.0;
  const auto f = sample_outcome(true, "", t, verify::check_requirements(
      {{"a", verify::Comparison::at_most, 1.0}, {"b", verify::Comparison::at_most, 0.0}}, t).checks);
  EXPECT_FALSE(f.pass);
  EXPECT_LT(f.min_margin, 0.0);
  EXPECT_FALSE(sample_outcome(false, "diverged", {}, {}).ok);
}

TEST(CampaignSamples, EhaCampaignIsDeterministicAcrossThreadCounts) {
  const EhaDesignSpec spec = read_eha_design(kEha);
  const RecipeOutcome chosen = choose_eha_gains(spec);
  ASSERT_TRUE(chosen.pass) << chosen.summary();
  const verify::SampleEvaluator e = eha_sample_evaluator(spec, chosen.gains, spec.campaign.scenario);
  const verify::SampleOutcome nominal = e(0, spec.campaign.set.nominal());
  EXPECT_TRUE(nominal.ok && nominal.pass) << nominal.failure;
  const CampaignRun one = run_campaign_study(spec.campaign, e, 12, 1, 5, false, false);
  const CampaignRun two = run_campaign_study(spec.campaign, e, 12, 2, 5, false, false);
  EXPECT_EQ(one.campaign.passed, 12U) << one.campaign.summary();
  ASSERT_EQ(one.campaign.metrics.size(), two.campaign.metrics.size());
  for (std::size_t i = 0; i < one.campaign.metrics.size(); ++i) {
    const auto &a = one.campaign.metrics[i], &b = two.campaign.metrics[i];
    EXPECT_EQ(a.name, b.name);
    EXPECT_TRUE(a.mean == b.mean || (std::isnan(a.mean) && std::isnan(b.mean))) << a.name;
    EXPECT_TRUE(a.p95 == b.p95 || (std::isnan(a.p95) && std::isnan(b.p95))) << a.name;
  }
  EXPECT_NE(campaign_json(one).find("\"schema\": \"smcsynth.campaign/1\""), std::string::npos);
  const std::string worst = write("worst.json", worst_parameters_json(one));
  const auto back = load_parameters_json(worst);
  EXPECT_EQ(back.size(), spec.campaign.set.parameters.size());
  EXPECT_THROW(load_parameters_json(write("notjson.json", "{\"parameters\": [1, 2]}")), std::invalid_argument);
}

TEST(CampaignDesign, ACounterexampleOfTheWorstCaseSearchRefusesTheGains) {
  std::string text = text_of(kEha);
  text.replace(text.find("samples = 64"), 12, "samples = 8");
  text.replace(text.find("max_failure_probability = 0.1"), 29, "worst_case = true\nworst_case_evaluations = 40");
  text += "\n[[campaign.parameter]]\nname = \"scenario.disturbance\"\ndistribution = \"uniform\"\nlow = 0.0\nhigh = 2000.0\n";
  const EhaDesignSpec spec = read_eha_design(write("campaign_refused.toml", text));
  const RecipeOutcome o = design_eha(spec);
  EXPECT_FALSE(o.pass);
  bool found = false;
  for (const auto& f : o.failures) found = found || f.rfind("worst-case search: counterexample", 0) == 0;
  EXPECT_TRUE(found) << o.summary();
}

}  // namespace
}  // namespace smc::synth::recipes
