// Gain tuning (synth/tune/tuner.hpp, recipes/tuning.hpp): certificates as hard constraints
// (an infeasible point is never the best), improvement over the design file's values on two
// seeds (electropneumatic ASMC, hydraulic exciter) without violating a certificate, the
// [tuning] table's errors, determinism.
#include <gtest/gtest.h>

#include "test_files.hpp"

#include <cmath>
#include <fstream>
#include <stdexcept>
#include <string>

#include "smc/synth/recipes/electropneumatic.hpp"
#include "smc/synth/recipes/hydraulic_exciter.hpp"
#include "smc/synth/tune/tuner.hpp"

namespace smc::synth {
namespace {

const std::string kExamples = std::string(SMCSYNTH_TEST_DATA_DIR) + "/../../examples/";

using smc_test::text_of;
using smc_test::write;

TEST(Tuner, ConstraintsAreHardAndTheOptimumLiesOnTheirBoundary) {
  // min (x − 0.7)² + (y − 0.2)²  s.t. x + y ≥ 1.2 (infeasible below): optimum (0.85, 0.35).
  std::vector<tune::TunableParameter> box = {{"x", 0.0, 1.0, 0.9}, {"y", 0.0, 1.0, 0.9}};
  std::size_t infeasible_seen = 0;
  const auto f = [&](const std::vector<double>& v) {
    tune::TuningEvaluation e;
    e.feasible = v[0] + v[1] >= 1.2;
    e.objective = (v[0] - 0.7) * (v[0] - 0.7) + (v[1] - 0.2) * (v[1] - 0.2);
    if (!e.feasible) {
      e.reason = "x + y < 1.2";
      ++infeasible_seen;
    }
    return e;
  };
  tune::TuningOptions o;
  o.global_evaluations = 120;
  o.local_evaluations = 120;
  const auto r = tune::tune(box, f, o);
  EXPECT_EQ(r.status, tune::TuningStatus::improved) << r.summary();
  EXPECT_GE(r.best[0] + r.best[1], 1.2);  // never an infeasible best, although its objective is lower
  EXPECT_NEAR(r.best[0], 0.85, 0.02);
  EXPECT_NEAR(r.best[1], 0.35, 0.02);
  EXPECT_GT(r.infeasible_evaluations, 0U);
  EXPECT_EQ(r.infeasible_evaluations, infeasible_seen);
  for (std::size_t i = 1; i < r.trace.size(); ++i) EXPECT_LT(r.trace[i].second, r.trace[i - 1].second);
  const auto again = tune::tune(box, f, o);
  EXPECT_EQ(again.best, r.best);  // deterministic
  // An infeasible start is reported as such.
  box[0].initial = box[1].initial = 0.1;
  EXPECT_EQ(tune::tune(box, f, o).status, tune::TuningStatus::infeasible_start);
  const auto never = [](const std::vector<double>&) { return tune::TuningEvaluation{}; };
  EXPECT_EQ(tune::tune(box, never, o).status, tune::TuningStatus::no_feasible_point);
  EXPECT_THROW(tune::tune({}, f, o), std::invalid_argument);
  EXPECT_THROW(tune::tune({{"x", 1.0, 0.0, 0.5}}, f, o), std::invalid_argument);
  tune::TuningOptions bad;
  bad.global_evaluations = bad.local_evaluations = 0;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

TEST(TuningSeeds, ElectropneumaticAdaptationGainsImproveOnTheDesignFile) {
  std::string text = text_of(kExamples + "electropneumatic.toml");
  text += "\n[tuning]\nscenario = \"sine\"\nobjective = { max_position_error = 1000.0, chattering_index = 0.01 }\n"
          "global_evaluations = 14\nlocal_evaluations = 6\n"
          "[[tuning.gain]]\nname = \"adaptation.gamma_c1\"\nlow = 0.0\nhigh = 4e5\n"
          "[[tuning.gain]]\nname = \"adaptation.theta_bound1\"\nlow = 50.0\nhigh = 600.0\n";
  const auto spec = recipes::read_electropneumatic_design(write("tune_ep.toml", text));
  ASSERT_TRUE(spec.tuning.present);
  const auto t = recipes::tune_electropneumatic(spec);
  EXPECT_EQ(t.result.status, tune::TuningStatus::improved) << t.result.summary();
  EXPECT_LT(t.result.best_evaluation.objective, t.result.initial_evaluation.objective);
  // The tuned design keeps every certificate.
  const auto chosen = recipes::choose_electropneumatic_gains(t.tuned);
  EXPECT_TRUE(chosen.pass) << chosen.summary();
}

TEST(TuningSeeds, HydraulicExciterBacksteppingGainsImproveWithinTheCertificates) {
  std::string text = text_of(kExamples + "hydraulic_exciter.toml");
  text.replace(text.find("vertices = true"), 15, "vertices = false");
  text += "\n[tuning]\nscenario = \"bump\"\nobjective = { rms_error = 1e4, rms_force_error = 1e-2 }\n"
          "global_evaluations = 12\nlocal_evaluations = 6\n"
          "[[tuning.gain]]\nname = \"controller.k_e\"\nlow = 50.0\nhigh = 400.0\n"
          "[[tuning.gain]]\nname = \"controller.phi\"\nlow = 0.005\nhigh = 0.05\n";
  const auto spec = recipes::read_hydraulic_exciter_design(write("tune_x.toml", text));
  const auto [result, tuned] = recipes::tune_hydraulic_exciter(spec);
  EXPECT_EQ(result.status, tune::TuningStatus::improved) << result.summary();
  EXPECT_GT(result.infeasible_evaluations, 0U) << "thin layers are refused by the certificates";
  const auto chosen = recipes::choose_hydraulic_exciter_gains(tuned);
  EXPECT_TRUE(chosen.pass) << chosen.summary();
}

TEST(TuningReport, TheComparisonPairsTheSameScenarioMetricsAndTheCampaign) {
  const auto report = [](double x, const std::string& p95) {
    emit::Report r;
    emit::Scenario sc;
    sc.name = "step";
    sc.metrics.push_back({"rms_error", x, "m"});
    r.scenarios.push_back(sc);
    emit::Table c;
    c.caption = "Monte Carlo campaign (scenario step): 8 samples";
    c.header = {"metric", "mean", "std", "min", "p05", "p50", "p95", "p99", "max"};
    c.rows.push_back({"rms_error", "1", "0", "1", "1", "1.5", p95, "3", "4"});
    r.comparisons.push_back(c);
    return r;
  };
  const emit::Table t = recipes::tuning_comparison(report(2.0, "3.5"), report(1.0, "2.5"));
  ASSERT_EQ(t.rows.size(), 4U);
  EXPECT_EQ(t.rows[0], (std::vector<std::string>{"step", "rms_error", "2", "1", "m"}));
  EXPECT_EQ(t.rows[2], (std::vector<std::string>{"campaign", "rms_error p95", "3.5", "2.5", ""}));
  // No feasible point: the design file's run is returned and refused.
  recipes::RecipeOutcome design_file;
  design_file.pass = true;
  recipes::TuningSpec spec;
  spec.present = true;
  spec.objective = {{"rms_error", 1.0}};
  spec.gains = {{"controller.k", 1.0, 2.0, 1.5}};
  tune::TuningResult none;
  none.status = tune::TuningStatus::no_feasible_point;
  none.initial_evaluation.reason = "a certificate fails";
  const recipes::RecipeOutcome refused = recipes::conclude_tuning(spec, none, design_file, {});
  EXPECT_FALSE(refused.pass);
  ASSERT_FALSE(refused.failures.empty());
  EXPECT_EQ(refused.failures.back(), "tuning: no feasible point (a certificate fails)");
  // A tuned run keeps its own verdict and gains the comparison table.
  tune::TuningResult found;
  found.status = tune::TuningStatus::improved;
  found.best = {1.2};
  recipes::RecipeOutcome tuned;
  tuned.pass = true;
  tuned.report = report(1.0, "2.5");
  const recipes::RecipeOutcome kept = recipes::conclude_tuning(spec, found, design_file, tuned);
  EXPECT_TRUE(kept.pass);
  EXPECT_EQ(kept.report.comparisons.back().caption, t.caption);
}

TEST(TuningSection, ErrorsNameTheKey) {
  const std::string base = text_of(kExamples + "electropneumatic.toml");
  const auto fails = [&](const std::string& tail, const std::string& what) {
    try {
      (void)recipes::read_electropneumatic_design(write("tune_bad.toml", base + tail));
      ADD_FAILURE() << "expected " << what;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  fails("\n[tuning]\nobjective = { max_position_error = 1.0 }\n[[tuning.gain]]\nname = \"adaptation.colour\"\nlow = 0\nhigh = 1\n",
        "tuning.gain[0].name");
  fails("\n[tuning]\nobjective = { max_position_error = 1.0 }\n[[tuning.gain]]\nname = \"adaptation.gamma_c1\"\nlow = 0\nhigh = 10\n",
        "lies outside [low, high]");
  fails("\n[tuning]\nobjective = { max_position_error = -1.0 }\n[[tuning.gain]]\nname = \"adaptation.gamma_c1\"\nlow = 0\nhigh = 1e6\n",
        "must be > 0");
  fails("\n[tuning]\n[[tuning.gain]]\nname = \"adaptation.gamma_c1\"\nlow = 0\nhigh = 1e6\n", "tuning.objective");
}

}  // namespace
}  // namespace smc::synth
