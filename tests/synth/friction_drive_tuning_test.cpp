// Tuning of the friction-drive recipe (seed 002): the stick-loop tuning of omitted robust
// gains by Ipopt (no worse than the coarse grid on its own objective, within its Schur-margin
// constraint and the recipe's certificates, deterministic) and the [tuning] table (improves
// the objective over the design file's gains without violating a certificate; errors name
// the key).
#include <gtest/gtest.h>

#include "test_files.hpp"

#include <cmath>
#include <fstream>
#include <stdexcept>
#include <string>

#include "smc/synth/recipes/friction_drive.hpp"

namespace smc::synth::recipes {
namespace {

const std::string kExamples = std::string(SMCSYNTH_TEST_DATA_DIR) + "/../../examples/";

using smc_test::text_of;
using smc_test::write;

FrictionDriveDesignSpec free_robust_spec() {
  FrictionDriveDesignSpec s;
  s.path = "test.toml";
  s.design_sha256 = std::string(64, '0');
  s.name = "test";
  s.law = runtime::FrictionDriveLaw::robust;
  s.k = 0.1;
  s.torque_bound = 1.0;
  return s;
}

runtime::FrictionDriveGains robust_gains(double kp, double ki) {
  runtime::FrictionDriveGains g;
  g.law = runtime::FrictionDriveLaw::robust;
  g.k = 0.1;
  g.kp = kp;
  g.ki = ki;
  const auto p = friction_drive_parameters(free_robust_spec());
  g.master_radius = p.master_radius;
  g.slave_radius = p.slave_radius;
  g.ts = 1e-3;
  g.u_max = 20.0;
  return g;
}

TEST(FrictionDriveStickTuning, IpoptIsNoWorseThanTheGridAndKeepsTheCertificates) {
  const auto spec = free_robust_spec();
  const FrictionDriveStickTuning t = tune_friction_drive_stick(spec);
  ASSERT_TRUE(t.used_ipopt) << t.reason << " / " << t.ipopt.summary();
  EXPECT_TRUE(t.ipopt.success()) << t.ipopt.summary();
  EXPECT_LE(t.ipopt.max_violation, 1e-8);
  EXPECT_LE(t.cost, t.grid_cost);
  EXPECT_DOUBLE_EQ(t.cost, friction_drive_stick_cost(spec, robust_gains(t.kp, t.ki)));
  EXPECT_GE(t.kp, spec.tuning_min);
  EXPECT_LE(t.kp, spec.tuning_max);
  EXPECT_GE(t.ki, spec.tuning_min);
  EXPECT_LE(t.ki, spec.tuning_max);
  // The margin constraint: every sampled loop has its spectral radius below r̄.
  const auto a = analyse_friction_drive_stick(spec, robust_gains(t.kp, t.ki));
  EXPECT_LT(a.sampled_radius, t.margin_radius);
  EXPECT_GT(a.continuous_decay, 0.0);
  // The recipe uses these gains, and every certificate of steps 1–3 holds for them.
  const auto o = choose_friction_drive_gains(spec);
  ASSERT_TRUE(o.pass) << o.summary();
  const auto g = friction_drive_gains(o.gains);
  EXPECT_EQ(g.kp, t.kp);
  EXPECT_EQ(g.ki, t.ki);
  bool noted = false;
  for (const auto& n : o.report.notes) noted = noted || n.find("Ipopt") != std::string::npos;
  EXPECT_TRUE(noted) << "the report names the method";
  // The paper's (0.5, 0.5) cost more on this objective.
  EXPECT_LT(t.cost, friction_drive_stick_cost(spec, robust_gains(0.5, 0.5)));
}

TEST(FrictionDriveStickTuning, IsDeterministicAndTunesOnlyTheOmittedGain) {
  const auto spec = free_robust_spec();
  const auto a = tune_friction_drive_stick(spec);
  const auto b = tune_friction_drive_stick(spec);
  EXPECT_EQ(a.kp, b.kp);
  EXPECT_EQ(a.ki, b.ki);
  EXPECT_EQ(a.ipopt.iterations, b.ipopt.iterations);
  auto only_ki = spec;
  only_ki.kp = 0.5;
  const auto c = tune_friction_drive_stick(only_ki);
  EXPECT_FALSE(c.free_kp);
  EXPECT_TRUE(c.free_ki);
  EXPECT_EQ(c.kp, 0.5);
  EXPECT_LE(c.cost, c.grid_cost);
  EXPECT_LE(c.cost, friction_drive_stick_cost(only_ki, robust_gains(0.5, 0.5)));
  auto wrong = spec;
  wrong.law = runtime::FrictionDriveLaw::master_slave;
  EXPECT_THROW((void)tune_friction_drive_stick(wrong), std::invalid_argument);
}

TEST(FrictionDriveStickTuning, WithoutAFeasibleStartItFallsBackAndSaysSo) {
  // With gains in [5e3, 1e4] no grid pair makes the sampled loop Schur at Ts = 1 ms: Ipopt is
  // not run, the fallback is stated in the report and the Schur certificate refuses the design.
  auto spec = free_robust_spec();
  spec.tuning_min = 5e3;
  spec.tuning_max = 1e4;
  ASSERT_GE(analyse_friction_drive_stick(spec, robust_gains(5e3, 5e3)).sampled_radius, 1.0);
  const auto t = tune_friction_drive_stick(spec);
  EXPECT_FALSE(t.used_ipopt);
  EXPECT_EQ(t.ipopt.objective_evaluations, 0U);
  EXPECT_NE(t.reason.find("no grid point satisfies the Schur-margin constraint"), std::string::npos) << t.reason;
  const auto o = choose_friction_drive_gains(spec);
  EXPECT_FALSE(o.pass);
  bool noted = false;
  for (const auto& n : o.report.notes) noted = noted || n.find("FALLBACK to the grid point") != std::string::npos;
  EXPECT_TRUE(noted);
}

TEST(FrictionDriveStickTuning, TheCostIsTheLyapunovSumOfTheSampledLoop) {
  // Unstable gains (the loop is not Schur) cost +inf; a stable pair a finite, positive amount,
  // and a larger disturbance bound costs quadratically more at the nominal contact.
  const auto spec = free_robust_spec();
  const auto fast = robust_gains(1e4, 0.5);
  ASSERT_GE(analyse_friction_drive_stick(spec, fast).sampled_radius, 1.0);
  EXPECT_TRUE(std::isinf(friction_drive_stick_cost(spec, fast)));
  const double j = friction_drive_stick_cost(spec, robust_gains(0.5, 0.5));
  EXPECT_GT(j, 0.0);
  EXPECT_TRUE(std::isfinite(j));
  auto none = spec;
  none.torque_bound = 0.0;  // one κ = 1, a 1 N m step
  auto small = spec;
  small.torque_bound = 1e-9;  // κ ≈ 1 on the whole grid, a 1e-9 N m step
  EXPECT_NEAR(friction_drive_stick_cost(small, robust_gains(0.5, 0.5)) * 1e18,
              friction_drive_stick_cost(none, robust_gains(0.5, 0.5)), 1e-6 * j);
}

std::string tuning_table(double low, double high) {
  return "\n[tuning]\nscenario = \"disturbed\"\nobjective = { settling_time = 1.0 }\n"
         "global_evaluations = 8\nlocal_evaluations = 4\n"
         "[[tuning.gain]]\nname = \"controller.kp\"\nlow = " +
         std::to_string(low) + "\nhigh = " + std::to_string(high) +
         "\n"
         "[[tuning.gain]]\nname = \"controller.ki\"\nlow = " +
         std::to_string(low) + "\nhigh = " + std::to_string(high) + "\n";
}

TEST(FrictionDriveTuningTable, ImprovesOnTheDesignFileWithinTheCertificates) {
  const auto spec = read_friction_drive_design(kExamples + "friction_drive_tuned.toml");
  ASSERT_TRUE(spec.tuning.present);
  ASSERT_EQ(spec.tuning.gains.size(), 2U);
  EXPECT_EQ(spec.tuning.gains[0].initial, 0.5);
  const auto t = tune_friction_drive(spec);
  EXPECT_EQ(t.result.status, tune::TuningStatus::improved) << t.result.summary();
  EXPECT_LT(t.result.best_evaluation.objective, t.result.initial_evaluation.objective);
  const auto chosen = choose_friction_drive_gains(t.tuned);
  EXPECT_TRUE(chosen.pass) << chosen.summary();
  const auto again = tune_friction_drive(spec);
  EXPECT_EQ(again.result.best, t.result.best);  // deterministic
}

TEST(FrictionDriveTuningTable, ErrorsNameTheKey) {
  const std::string base = text_of(kExamples + "friction_drive.toml");
  const auto fails = [&](const std::string& text, const std::string& what) {
    try {
      (void)read_friction_drive_design(write("fd_tune_bad.toml", text));
      ADD_FAILURE() << "expected " << what;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  std::string unknown = base + tuning_table(0.1, 2.0);
  unknown.replace(unknown.find("controller.kp"), 13, "controller.kq");
  fails(unknown, "tuning.gain[0].name");
  fails(base + tuning_table(1.0, 2.0), "controller.kp: the design value 0.500000 lies outside [low, high]");
  std::string omitted = base + tuning_table(0.1, 2.0);
  omitted.replace(omitted.find("kp = 0.5"), 8, "");
  fails(omitted, "the robust law's kp and ki must be given in [controller] with a [tuning] table");
}

}  // namespace
}  // namespace smc::synth::recipes
