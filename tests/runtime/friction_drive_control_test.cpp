// The friction-drive speed laws of seed 002 (runtime/friction_drive_control.hpp): validation,
// the three laws against their formulas, the conditional-integration anti-windup, abuse with
// non-finite and extreme inputs, and the C API against the C++ controller.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "smc/runtime/friction_drive_control.hpp"
#include "smc/runtime/smc_runtime.h"

namespace {

using smc::runtime::FrictionDriveControl;
using smc::runtime::FrictionDriveGains;
using smc::runtime::FrictionDriveLaw;
using smc::runtime::FrictionDriveStatus;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

FrictionDriveGains gains(FrictionDriveLaw law) {
  FrictionDriveGains g;
  g.law = law;
  g.k = 0.1;
  g.kp = law == FrictionDriveLaw::robust ? 0.5 : 0.0;
  g.ki = law == FrictionDriveLaw::robust ? 0.5 : 0.0;
  g.master_radius = 0.3;
  g.slave_radius = 0.5;
  g.ts = 1e-3;
  g.u_max = 20.0;
  return g;
}

TEST(FrictionDriveControl, ValidationNamesTheFirstBadField) {
  FrictionDriveControl c;
  EXPECT_EQ(c.setup(gains(FrictionDriveLaw::robust)), FrictionDriveStatus::ok);
  auto with = [](FrictionDriveLaw law, auto change) {
    FrictionDriveGains g = gains(law);
    change(g);
    return smc::runtime::validate(g);
  };
  EXPECT_EQ(with(FrictionDriveLaw::robust, [](auto& g) { g.law = static_cast<FrictionDriveLaw>(7); }),
            FrictionDriveStatus::invalid_law);
  EXPECT_EQ(with(FrictionDriveLaw::robust, [](auto& g) { g.k = 0.0; }), FrictionDriveStatus::invalid_k);
  EXPECT_EQ(with(FrictionDriveLaw::robust, [](auto& g) { g.k = kNan; }), FrictionDriveStatus::invalid_k);
  EXPECT_EQ(with(FrictionDriveLaw::robust, [](auto& g) { g.kp = -1.0; }), FrictionDriveStatus::invalid_kp);
  EXPECT_EQ(with(FrictionDriveLaw::master_slave, [](auto& g) { g.kp = 0.5; }), FrictionDriveStatus::invalid_kp);
  EXPECT_EQ(with(FrictionDriveLaw::robust, [](auto& g) { g.ki = 0.0; }), FrictionDriveStatus::invalid_ki);
  EXPECT_EQ(with(FrictionDriveLaw::master_slave, [](auto& g) { g.ki = 0.5; }), FrictionDriveStatus::invalid_ki);
  EXPECT_EQ(with(FrictionDriveLaw::kinematic, [](auto& g) { g.ki = 0.5; }), FrictionDriveStatus::ok);
  EXPECT_EQ(with(FrictionDriveLaw::robust, [](auto& g) { g.master_radius = 0.0; }), FrictionDriveStatus::invalid_radius);
  EXPECT_EQ(with(FrictionDriveLaw::robust, [](auto& g) { g.slave_radius = kInf; }), FrictionDriveStatus::invalid_radius);
  EXPECT_EQ(with(FrictionDriveLaw::robust, [](auto& g) { g.ts = 0.0; }), FrictionDriveStatus::invalid_sample_period);
  EXPECT_EQ(with(FrictionDriveLaw::robust, [](auto& g) { g.u_max = -1.0; }), FrictionDriveStatus::invalid_output_limit);
  FrictionDriveGains bad = gains(FrictionDriveLaw::robust);
  bad.k = -1.0;
  EXPECT_EQ(c.setup(bad), FrictionDriveStatus::invalid_k);
  EXPECT_EQ(c.step(1.0, 1.0, 2.0), 0.0);
  EXPECT_TRUE(c.fault());
  EXPECT_STREQ(smc::runtime::to_string(FrictionDriveStatus::invalid_ki), "invalid_ki");
}

TEST(FrictionDriveControl, EachLawFollowsItsFormula) {
  const double w = 1.5, w1 = 2.0, wd = 2.0;
  {
    FrictionDriveControl c;
    ASSERT_EQ(c.setup(gains(FrictionDriveLaw::kinematic)), FrictionDriveStatus::ok);
    // Thm 1: ω1 = (r ω − k e)/ρ, so ṽ = r ω − ρ ω1 = k e.
    const double u = c.step(w, kNan, wd);  // the master speed is not read
    EXPECT_NEAR(u, (0.5 * w - 0.1 * (w - wd)) / 0.3, 1e-15);
    EXPECT_NEAR(0.5 * w - 0.3 * u, 0.1 * (w - wd), 1e-15);
    EXPECT_FALSE(c.fault());
  }
  {
    FrictionDriveControl c;
    ASSERT_EQ(c.setup(gains(FrictionDriveLaw::master_slave)), FrictionDriveStatus::ok);
    EXPECT_NEAR(c.step(w, w1, wd), -0.1 * (w1 - (0.5 / 0.3) * wd), 1e-15);  // Thm 2
  }
  {
    FrictionDriveControl c;
    ASSERT_EQ(c.setup(gains(FrictionDriveLaw::robust)), FrictionDriveStatus::ok);
    const double e = w - wd, e1 = w1 - (0.5 / 0.3) * wd;
    EXPECT_NEAR(c.step(w, w1, wd), -0.1 * e1 - 0.5 * e, 1e-15);  // η = 0 at the first sample
    EXPECT_NEAR(c.integral(), 1e-3 * e, 1e-18);
    EXPECT_NEAR(c.step(w, w1, wd), -0.1 * e1 - 0.5 * e - 0.5 * 1e-3 * e, 1e-15);  // (31)-(33)
  }
}

TEST(FrictionDriveControl, IntegralDoesNotWindUpWhileSaturatedAndUnwindsAtOnce) {
  FrictionDriveGains g = gains(FrictionDriveLaw::robust);
  g.u_max = 1.0;
  FrictionDriveControl c;
  ASSERT_EQ(c.setup(g), FrictionDriveStatus::ok);
  // A slave stuck far below target for 100 s: v = −k e1 − kP e − kI η is large and positive.
  for (int k = 0; k < 100000; ++k) {
    EXPECT_LE(std::abs(c.step(0.0, 0.0, 20.0)), 1.0);
  }
  EXPECT_TRUE(c.saturated());
  // Without anti-windup η would be −2000 rad; it stopped where the command saturated.
  EXPECT_GT(c.integral(), -1e-3 * 2.0);
  EXPECT_LE(std::abs(g.ki * c.integral()), g.u_max);
  // Once on target the command leaves the limit on the next sample.
  c.step(20.0, (0.5 / 0.3) * 20.0, 20.0);
  EXPECT_FALSE(c.saturated());
}

TEST(FrictionDriveControl, AbuseNeverGivesANonFiniteOrOutOfRangeCommand) {
  for (const FrictionDriveLaw law : {FrictionDriveLaw::kinematic, FrictionDriveLaw::master_slave, FrictionDriveLaw::robust}) {
    FrictionDriveGains g = gains(law);
    if (law == FrictionDriveLaw::kinematic) g.ki = 0.2;
    FrictionDriveControl c;
    ASSERT_EQ(c.setup(g), FrictionDriveStatus::ok);
    std::mt19937 gen(7);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const double specials[] = {kNan, kInf, -kInf, 1e308, -1e308, 4.9e-324, 0.0};
    auto value = [&] {
      if (unit(gen) < 0.1) return specials[static_cast<int>(unit(gen) * 7.0) % 7];
      return (unit(gen) - 0.5) * std::pow(10.0, 8.0 * unit(gen) - 3.0);
    };
    bool any_fault = false;
    for (int k = 0; k < 200000; ++k) {
      const double w = value(), w1 = value(), wd = value();
      const bool valid = std::isfinite(w) && std::isfinite(wd) && (law == FrictionDriveLaw::kinematic || std::isfinite(w1));
      const double u = c.step(w, w1, wd);
      ASSERT_TRUE(std::isfinite(u));
      ASSERT_LE(std::abs(u), g.u_max);
      ASSERT_TRUE(std::isfinite(c.integral()));
      ASSERT_LE(std::abs(c.integral()), c.integral_limit() == 0.0 ? 0.0 : c.integral_limit());
      if (!valid) {
        ASSERT_TRUE(c.fault());
        any_fault = true;
      }
    }
    EXPECT_TRUE(any_fault);
    c.reset();
    EXPECT_FALSE(c.fault());
    EXPECT_EQ(c.integral(), 0.0);
  }
}

TEST(FrictionDriveCApi, MatchesTheCppControllerAndIsNullSafe) {
  const FrictionDriveGains g = gains(FrictionDriveLaw::robust);
  FrictionDriveControl cpp;
  ASSERT_EQ(cpp.setup(g), FrictionDriveStatus::ok);
  smc_friction_drive c{};
  EXPECT_EQ(smc_friction_drive_step(&c, 1.0, 1.0, 2.0), 0.0);  // zero-initialised: not set up
  EXPECT_EQ(smc_friction_drive_fault(&c), 1);
  const smc_friction_drive_gains cg{SMC_FRICTION_DRIVE_LAW_ROBUST, g.k, g.kp, g.ki, g.master_radius, g.slave_radius,
                                    g.ts, g.u_max};
  ASSERT_EQ(smc_friction_drive_setup(&c, &cg), SMC_FRICTION_DRIVE_OK);
  for (int k = 0; k < 1000; ++k) {
    const double w = 0.002 * k, w1 = 3.0 - 0.001 * k;
    ASSERT_EQ(smc_friction_drive_step(&c, w, w1, 2.0), cpp.step(w, w1, 2.0));
  }
  EXPECT_EQ(smc_friction_drive_integral(&c), cpp.integral());
  EXPECT_EQ(smc_friction_drive_step(&c, kNan, 0.0, 2.0), 0.0);
  EXPECT_EQ(smc_friction_drive_fault(&c), 1);
  smc_friction_drive_reset(&c);
  EXPECT_EQ(smc_friction_drive_fault(&c), 0);
  EXPECT_EQ(smc_friction_drive_setup(nullptr, &cg), SMC_FRICTION_DRIVE_NULL_ARGUMENT);
  EXPECT_EQ(smc_friction_drive_setup(&c, nullptr), SMC_FRICTION_DRIVE_NULL_ARGUMENT);
  EXPECT_EQ(smc_friction_drive_step(nullptr, 1.0, 1.0, 1.0), 0.0);
  smc_friction_drive_reset(nullptr);
  EXPECT_EQ(smc_friction_drive_fault(nullptr), 1);
  EXPECT_EQ(smc_friction_drive_integral(nullptr), 0.0);
  smc_friction_drive_gains bad = cg;
  bad.law = 9;
  EXPECT_EQ(smc_friction_drive_setup(&c, &bad), SMC_FRICTION_DRIVE_INVALID_LAW);
  EXPECT_STREQ(smc_friction_drive_status_string(SMC_FRICTION_DRIVE_INVALID_LAW), "invalid_law");
  EXPECT_STREQ(smc_friction_drive_status_string(SMC_FRICTION_DRIVE_NULL_ARGUMENT), "null_argument");
}

}  // namespace
