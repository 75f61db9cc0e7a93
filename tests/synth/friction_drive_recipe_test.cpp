// The friction-drive recipe's analysis (seed 002): the stick linearisation against the
// rigid-contact pole of Thm 2's loop, the sampled loop against the continuous one, the
// disturbance-regime certificates and the tuning of omitted robust gains.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "smc/synth/recipes/friction_drive.hpp"

namespace smc::synth::recipes {
namespace {

FrictionDriveDesignSpec spec_for(runtime::FrictionDriveLaw law, double torque_bound) {
  FrictionDriveDesignSpec s;
  s.path = "test.toml";
  s.design_sha256 = std::string(64, '0');
  s.name = "test";
  s.law = law;
  s.k = 0.1;
  if (law == runtime::FrictionDriveLaw::robust) {
    s.kp = 0.5;
    s.ki = 0.5;
  }
  s.torque_bound = torque_bound;
  return s;
}

const emit::CertificateRecord* certificate(const RecipeOutcome& o, const std::string& prefix) {
  for (const auto& c : o.gains.certificates) {
    if (c.name.rfind(prefix, 0) == 0) return &c;
  }
  return nullptr;
}

// With a stiff contact the slow mode of Thm 2's loop is the rigid one:
// (I + J (r/ρ)²) ė = −k (r/ρ)² e, i.e. λ = −k (r/ρ)² / (I + J (r/ρ)²) ≈ −0.291 s⁻¹.
TEST(FrictionDriveStick, MasterSlaveSlowPoleIsTheRigidContactPole) {
  const auto spec = spec_for(runtime::FrictionDriveLaw::master_slave, 0.0);
  const auto o = choose_friction_drive_gains(spec);
  const auto a = analyse_friction_drive_stick(spec, friction_drive_gains(o.gains));
  const double n2 = (0.5 / 0.3) * (0.5 / 0.3);
  const double rigid = 0.1 * n2 / (0.4 + 0.2 * n2);
  EXPECT_NEAR(a.continuous_decay, rigid, 1e-3 * rigid);
  // Sampling at 1 ms: the slow eigenvalue maps to e^{−λ Ts}.
  EXPECT_NEAR(a.sampled_radius, std::exp(-rigid * 1e-3), 1e-6);
  EXPECT_TRUE(o.pass) << o.summary();
}

TEST(FrictionDriveStick, KappaRangeFollowsTheBoundAndTheSampledLoopFailsAtALongPeriod) {
  auto spec = spec_for(runtime::FrictionDriveLaw::robust, 1.0);
  const auto o = choose_friction_drive_gains(spec);
  const auto a = analyse_friction_drive_stick(spec, friction_drive_gains(o.gains));
  EXPECT_DOUBLE_EQ(a.kappa_min, 1.0 - 1.0 / (0.5 * 4.0));
  EXPECT_DOUBLE_EQ(a.kappa_max, 1.0 + 1.0 / (0.5 * 4.0));
  EXPECT_GT(a.continuous_decay, 0.0);
  EXPECT_LT(a.sampled_radius, 1.0);
  // A high slave-error gain is stable in continuous time but not when sampled at 50 ms: the
  // rigid-contact pole −(k (r/ρ)² + kP r/ρ)/(I + J (r/ρ)²) ≈ −175 s⁻¹ lies beyond −2/Ts = −40 s⁻¹.
  spec.kp = 100.0;
  spec.sample_period = 0.05;
  const auto slow = choose_friction_drive_gains(spec);
  const auto* continuous = certificate(slow, "stick equilibrium asymptotically stable");
  ASSERT_NE(continuous, nullptr);
  EXPECT_TRUE(continuous->holds);
  const auto* sampled = certificate(slow, "sampled stick loop");
  ASSERT_NE(sampled, nullptr);
  EXPECT_FALSE(sampled->holds);
  EXPECT_FALSE(slow.pass);
}

TEST(FrictionDriveRegimeCertificate, EachRegimeOfTheBound) {
  {
    const auto o = choose_friction_drive_gains(spec_for(runtime::FrictionDriveLaw::robust, 1.4));
    EXPECT_TRUE(o.pass) << o.summary();
  }
  {
    auto s = spec_for(runtime::FrictionDriveLaw::robust, 1.6);
    const auto refused = choose_friction_drive_gains(s);
    const auto* c = certificate(refused, "disturbance regime");
    ASSERT_NE(c, nullptr);
    EXPECT_FALSE(c->holds);
    EXPECT_NE(c->detail.find("BISTABLE"), std::string::npos);
    s.recover_from_slip = false;
    EXPECT_TRUE(choose_friction_drive_gains(s).pass);
  }
  {
    const auto o = choose_friction_drive_gains(spec_for(runtime::FrictionDriveLaw::robust, 2.0));
    const auto* c = certificate(o, "disturbance regime");
    ASSERT_NE(c, nullptr);
    EXPECT_FALSE(c->holds);
    EXPECT_NE(c->detail.find("NO EQUILIBRIUM"), std::string::npos);
  }
  {
    // Thm 2's P law cannot reject a torque: refused with the predicted stall.
    const auto o = choose_friction_drive_gains(spec_for(runtime::FrictionDriveLaw::master_slave, 1.0));
    const auto* c = certificate(o, "zero steady-state speed error");
    ASSERT_NE(c, nullptr);
    EXPECT_FALSE(c->holds);
    EXPECT_NEAR(c->margin, -0.09 / (0.25 * 0.1), 1e-12);
  }
}

TEST(FrictionDriveTuning, OmittedRobustGainsAreTunedAndBeatThePapersDecay) {
  const auto paper_spec = spec_for(runtime::FrictionDriveLaw::robust, 1.0);
  const auto paper = analyse_friction_drive_stick(paper_spec, friction_drive_gains(choose_friction_drive_gains(paper_spec).gains));
  auto free_spec = paper_spec;
  free_spec.kp.reset();
  free_spec.ki.reset();
  const auto tuned_outcome = choose_friction_drive_gains(free_spec);
  EXPECT_TRUE(tuned_outcome.pass) << tuned_outcome.summary();
  const auto g = friction_drive_gains(tuned_outcome.gains);
  EXPECT_GE(g.kp, free_spec.tuning_min);
  EXPECT_LE(g.ki, free_spec.tuning_max);
  const auto tuned = analyse_friction_drive_stick(free_spec, g);
  EXPECT_GT(tuned.sampled_decay(), paper.sampled_decay());
  EXPECT_GT(tuned.continuous_decay, paper.continuous_decay);
}

}  // namespace
}  // namespace smc::synth::recipes
