// Campaigns of a designed gain set (recipes/campaign.hpp): the [campaign] table of a design
// file, the recipes' sample evaluators (a nominal sample passes; statistics are bit-identical
// for any thread count), sample parameters applied to a scenario, the margin of a sample, and
// a design refused by the worst-case search's counterexample.
#include <gtest/gtest.h>

#include "test_files.hpp"

#include <cmath>
#include <fstream>
#include <stdexcept>
#include <string>

#include "smc/synth/recipes/campaign.hpp"
#include "smc/synth/recipes/eha.hpp"
#include "smc/synth/recipes/electropneumatic.hpp"
#include "smc/synth/recipes/hydraulic_exciter.hpp"

namespace smc::synth::recipes {
namespace {

const std::string kEha = std::string(SMCSYNTH_TEST_DATA_DIR) + "/../../examples/eha_case3.toml";

using smc_test::text_of;
using smc_test::write;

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

TEST(CampaignSamples, DisturbanceShapesComposeInOrderAndErrorsNameTheParameter) {
  verify::Scenario s;
  s.disturbance = verify::Signal::steps(1.0, {2.0}, {3.0});
  (void)apply_sample_parameters(s, {{"scenario.disturbance_scale", 2.0},
                                    {"scenario.disturbance_step", 0.5},
                                    {"scenario.disturbance_step_time", 1.0},
                                    {"scenario.disturbance_sine_amplitude", 0.25},
                                    {"scenario.disturbance_sine_frequency", 4.0},
                                    {"scenario.disturbance_sine_start", 0.5}});
  // d = 2 × (1 → 3 at t = 2) + 0.5 from t = 1 + 0.25 sin(2π 4 (t − 0.5)) from t = 0.5.
  for (const double t : {0.1, 0.7, 1.5, 2.5, 3.3}) {
    const double base = 2.0 * (t < 2.0 ? 1.0 : 3.0) + (t >= 1.0 ? 0.5 : 0.0);
    const double sine = t >= 0.5 ? 0.25 * std::sin(2.0 * std::acos(-1.0) * 4.0 * (t - 0.5)) : 0.0;
    EXPECT_NEAR(s.disturbance.value(t), base + sine, 1e-12) << t;
  }
  // Replace comes first: a constant, then scaled.
  verify::Scenario r;
  r.disturbance = verify::Signal::steps(1.0, {2.0}, {3.0});
  (void)apply_sample_parameters(r, {{"scenario.disturbance", 4.0}, {"scenario.disturbance_scale", 0.5}});
  EXPECT_EQ(r.disturbance.value(0.0), 2.0);
  EXPECT_EQ(r.disturbance.value(5.0), 2.0);
  const auto error_of = [](const std::map<std::string, double>& p) {
    verify::Scenario x;
    x.disturbance.moves.push_back({1.0, 2.0, 1.0});  // a ramp on [1, 2]
    try {
      (void)apply_sample_parameters(x, p);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error_of({{"scenario.disturbance_sine_amplitude", 1.0}}).find("scenario.disturbance_sine_frequency"),
            std::string::npos);
  EXPECT_NE(error_of({{"scenario.disturbance_sine_frequency", 3.0}}).find("disturbance_sine_amplitude"), std::string::npos);
  EXPECT_NE(error_of({{"scenario.disturbance_step_time", 3.0}}).find("needs scenario.disturbance_step"), std::string::npos);
  EXPECT_NE(error_of({{"scenario.disturbance_step", 1.0}, {"scenario.disturbance_step_time", 1.5}}).find("inside a ramp"),
            std::string::npos);
  EXPECT_NE(error_of({{"scenario.disturbance_shape", 1.0}}).find("unknown scenario field"), std::string::npos);
}

TEST(CampaignEnvelope, TheTrackingErrorIsInterpolatedOnTheGridOfTheRun) {
  verify::TimeSeries ts;
  for (int k = 0; k <= 100; ++k) {
    const double t = 0.04 * k;  // 0 … 4 s
    ts.time.push_back(t);
    ts.reference.push_back(1.0);
    ts.output.push_back(1.0 - (3.0 * t - 0.5 * t * t));  // e = 3 t − t²/2, piecewise linear in between
  }
  const std::vector<double> e = tracking_error_envelope(ts);
  ASSERT_EQ(e.size(), kEnvelopePoints);
  const std::vector<double> grid = envelope_grid();
  EXPECT_EQ(grid.front(), 0.0);
  EXPECT_EQ(grid.back(), 1.0);
  for (std::size_t g = 0; g < grid.size(); ++g) {
    const double t = 4.0 * grid[g];
    // Linear interpolation of a parabola sampled every 0.04 s: error ≤ h²/8 · |e''| = 2e-4.
    EXPECT_NEAR(e[g], 3.0 * t - 0.5 * t * t, 2.1e-4) << t;
  }
  const auto o = sample_outcome(true, "", {}, {}, ts);
  EXPECT_EQ(o.envelope_values, e);
  EXPECT_EQ(o.envelope_time_scale, 4.0);
  // ISE = ∫₀⁴ (3t − t²/2)² dt = 51.2, ITAE = ∫₀⁴ t (3t − t²/2) dt = 32 (e > 0 on (0, 4]).
  const auto [ise, itae] = tracking_error_integrals(ts);
  EXPECT_NEAR(ise, 51.2, 0.02);
  EXPECT_NEAR(itae, 32.0, 0.02);
  ASSERT_EQ(o.metrics.size(), 2U);
  EXPECT_EQ(o.metrics[0].first, "ise");
  EXPECT_EQ(o.metrics[1].first, "itae");
  EXPECT_EQ(o.metrics[1].second, itae);
  verify::TimeSeries empty;
  EXPECT_TRUE(tracking_error_envelope(empty).empty());
  ts.output.pop_back();  // inconsistent columns: no envelope
  EXPECT_TRUE(tracking_error_envelope(ts).empty());
}

TEST(CampaignEnvelope, ADesignCampaignDrawsTheEnvelopeOfEverySample) {
  std::string text = text_of(std::string(SMCSYNTH_TEST_DATA_DIR) + "/../../examples/hydraulic_exciter.toml");
  text.replace(text.find("vertices = true"), 15, "vertices = false");
  text += "\n[campaign]\nsamples = 6\nscenario = \"bump\"\n"
          "[[campaign.parameter]]\nname = \"scenario.disturbance_sine_amplitude\"\ndistribution = \"uniform\"\n"
          "low = 0.0\nhigh = 200.0\n"
          "[[campaign.parameter]]\nname = \"scenario.disturbance_sine_frequency\"\ndistribution = \"uniform\"\n"
          "low = 1.0\nhigh = 5.0\n";
  const auto spec = read_hydraulic_exciter_design(write("campaign_envelope.toml", text));
  const RecipeOutcome chosen = choose_hydraulic_exciter_gains(spec);
  ASSERT_TRUE(chosen.pass) << chosen.summary();
  const CampaignRun run =
      run_campaign_study(spec.campaign, hydraulic_exciter_sample_evaluator(spec, chosen.gains, "bump"), 6, 2, 3, false, false);
  const verify::Envelope& env = run.campaign.envelope;
  EXPECT_EQ(env.count, 6U);
  EXPECT_EQ(env.time_scale, 2.0);  // the bump scenario's duration
  for (std::size_t g = 0; g < env.grid.size(); ++g) {
    EXPECT_LE(env.min[g], env.mean[g]);
    EXPECT_LE(env.mean[g], env.max[g]);
  }
  emit::Report report;
  std::vector<std::string> failures;
  add_campaign_to_report(report, run, failures);
  ASSERT_EQ(report.plots.size(), 1U);
  EXPECT_EQ(report.plots[0].x_label, "time [s]");
  EXPECT_EQ(report.plots[0].series.size(), 3U);
  EXPECT_DOUBLE_EQ(report.plots[0].series[0].x.back(), 2.0);
  EXPECT_NE(campaign_json(run).find("\"envelope\""), std::string::npos);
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
