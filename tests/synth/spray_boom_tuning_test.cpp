// Gain tuning of the spray-boom recipe (recipes/spray_boom.hpp, recipes/tuning.hpp): the tuned
// gains improve the objective over the design file's while every certificate still holds
// (E = gain_margin × the certified bound, so the observer-gain certificates are hard
// constraints by construction), the search is deterministic, a fixed E above the bounds
// leaves no feasible point, and a bad [tuning] table is refused naming the problem.
#include <gtest/gtest.h>

#include "test_files.hpp"

#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include "smc/synth/recipes/spray_boom.hpp"
#include "smc/synth/tune/tuner.hpp"

namespace smc::synth {
namespace {

const std::string kExamples = std::string(SMCSYNTH_TEST_DATA_DIR) + "/../../examples/";

using smc_test::text_of;
using smc_test::write;

/// The example with its first scenario shortened to one 2 -> 3 bar step (run time) and a
/// [tuning] table of the observer-gain margin and the reaching gains.
std::string tuned_example() {
  std::string text = text_of(kExamples + "spray_boom.toml");
  const std::string steps = "duration = 8.0\nsetpoints = [[0.0, 2.0], [1.0, 3.0], [4.5, 2.0]]\nseed = 1";
  text.replace(text.find(steps), steps.size(), "duration = 3.5\nsetpoints = [[0.0, 2.0], [0.5, 3.0]]\nseed = 1");
  return text;
}

const std::string kTuning =
    "\n[tuning]\nscenario = \"steps\"\nobjective = { rms_error = 10.0, settling_time = 1.0 }\n"
    "global_evaluations = 12\nlocal_evaluations = 8\n"
    "[[tuning.gain]]\nname = \"controller.gain_margin\"\nlow = 0.1\nhigh = 0.9\n"
    "[[tuning.gain]]\nname = \"controller.a\"\nlow = 2.0\nhigh = 30.0\n"
    "[[tuning.gain]]\nname = \"controller.m1\"\nlow = 1.0\nhigh = 15.0\n";

TEST(SprayBoomTuning, ImprovesOnTheDesignFileWithEveryCertificateHoldingAndIsDeterministic) {
  const auto spec = recipes::read_spray_boom_design(write("sb_tune.toml", tuned_example() + kTuning));
  ASSERT_TRUE(spec.tuning.present);
  ASSERT_EQ(spec.tuning.gains.size(), 3U);
  EXPECT_EQ(spec.tuning.gains[0].initial, spec.gain_margin);
  const auto t = recipes::tune_spray_boom(spec);
  EXPECT_EQ(t.result.status, tune::TuningStatus::improved) << t.result.summary();
  ASSERT_TRUE(t.result.initial_evaluation.feasible) << t.result.initial_evaluation.reason;
  ASSERT_TRUE(t.result.best_evaluation.feasible);
  EXPECT_LT(t.result.best_evaluation.objective, t.result.initial_evaluation.objective);
  EXPECT_GT(t.tuned.gain_margin, 0.0);
  EXPECT_LT(t.tuned.gain_margin, 1.0);
  // The tuned design keeps every certificate, and the tuned values are the best point's.
  const auto chosen = recipes::choose_spray_boom_gains(t.tuned);
  EXPECT_TRUE(chosen.pass) << chosen.summary();
  ASSERT_FALSE(chosen.gains.certificates.empty());
  for (const auto& c : chosen.gains.certificates) EXPECT_TRUE(c.holds) << c.name << ": " << c.detail;
  EXPECT_EQ(chosen.gains.value("a"), t.result.best[1]);
  EXPECT_EQ(chosen.gains.value("m1"), t.result.best[2]);
  // Its scenario still meets the requirements, at the objective the search reported.
  const auto sample = recipes::spray_boom_sample_evaluator(t.tuned, chosen.gains, "steps")(0, {});
  EXPECT_TRUE(sample.ok && sample.pass) << sample.failure;
  EXPECT_DOUBLE_EQ(recipes::tuning_objective(spec.tuning, sample), t.result.best_evaluation.objective);
  // Deterministic: a second search ends at the same point.
  EXPECT_EQ(recipes::tune_spray_boom(spec).result.best, t.result.best);
}

TEST(SprayBoomTuning, AFixedObserverGainAboveTheBoundsLeavesNoFeasiblePoint) {
  std::string text = text_of(kExamples + "spray_boom.toml");
  text.replace(text.find("gain_margin = 0.4"), 17, "E = 20.0");
  text += "\n[tuning]\nobjective = { rms_error = 1.0 }\nglobal_evaluations = 5\nlocal_evaluations = 0\n"
          "[[tuning.gain]]\nname = \"controller.E\"\nlow = 15.0\nhigh = 40.0\n";
  const auto spec = recipes::read_spray_boom_design(write("sb_tune_e.toml", text));
  ASSERT_TRUE(spec.E.has_value());
  const auto t = recipes::tune_spray_boom(spec);
  EXPECT_EQ(t.result.status, tune::TuningStatus::no_feasible_point) << t.result.summary();
  EXPECT_TRUE(t.result.best.empty());
  EXPECT_EQ(t.result.infeasible_evaluations, t.result.evaluations);
  EXPECT_NE(t.result.initial_evaluation.reason.find("observer gain"), std::string::npos)
      << t.result.initial_evaluation.reason;
}

TEST(SprayBoomTuning, ABadTuningTableIsRefusedNamingTheProblem) {
  const std::string base = text_of(kExamples + "spray_boom.toml");
  const auto fails = [&](const std::string& text, const std::string& what) {
    try {
      (void)recipes::read_spray_boom_design(write("sb_tune_bad.toml", text));
      ADD_FAILURE() << "expected " << what;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  const std::string head = "\n[tuning]\nobjective = { rms_error = 1.0 }\n[[tuning.gain]]\n";
  fails(base + head + "name = \"controller.colour\"\nlow = 0.1\nhigh = 0.9\n", "tuning.gain[0].name");
  fails(base + head + "name = \"controller.a\"\nlow = 20.0\nhigh = 30.0\n",
        "controller.a: the design value 10.000000 lies outside [low, high]");
  fails(base + head + "name = \"controller.gain_margin\"\nlow = 0.2\nhigh = 1.2\n", "must lie in (0, 1)");
  fails(base + head + "name = \"controller.m1\"\nlow = 0.0\nhigh = 10.0\n", "controller.m1: low must be > 0");
  fails(base + head + "name = \"controller.E\"\nlow = 1.0\nhigh = 10.0\n", "controller.E must be given in [controller]");
  std::string fixed = base;
  fixed.replace(fixed.find("gain_margin = 0.4"), 17, "E = 3.0");
  fails(fixed + head + "name = \"controller.gain_margin\"\nlow = 0.1\nhigh = 0.9\n",
        "controller.gain_margin has no effect with a fixed controller.E");
  fails(base + "\n[tuning]\nobjective = { rms_error = 1.0 }\n", "tuning.gain");
  // Without a [tuning] table nothing is tuned.
  EXPECT_FALSE(recipes::read_spray_boom_design(kExamples + "spray_boom.toml").tuning.present);
}

TEST(SprayBoomTuning, DesignValuesByName) {
  recipes::SprayBoomDesignSpec s;
  for (const auto& name : recipes::spray_boom_tunable()) {
    recipes::set_spray_boom_design_value(s, name, 0.5);
    EXPECT_EQ(recipes::spray_boom_design_value(s, name), 0.5) << name;
  }
  EXPECT_THROW(recipes::set_spray_boom_design_value(s, "controller.gain_margin", 1.0), std::invalid_argument);
  EXPECT_THROW(recipes::set_spray_boom_design_value(s, "controller.a", -1.0), std::invalid_argument);
  EXPECT_THROW(recipes::set_spray_boom_design_value(s, "delay.h_max", 0.1), std::invalid_argument);
  EXPECT_THROW((void)recipes::spray_boom_design_value(s, "controller.h_hat"), std::invalid_argument);
}

}  // namespace
}  // namespace smc::synth
