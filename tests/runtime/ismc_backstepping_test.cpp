// ISMC + nonstandard backstepping of seed 003 (runtime/ismc_backstepping.hpp) and the two
// differentiators (runtime/differentiators.hpp): validation, s(0) = 0 and the integral state,
// the law term by term with the sign(uh) resolution of a4, saturation, the differentiators'
// accuracy on a sine, abuse, and the C API against C++.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "runtime_gain_fixtures.hpp"
#include "smc/runtime/differentiators.hpp"
#include "smc/runtime/ismc_backstepping.hpp"
#include "smc/runtime/smc_runtime.h"

namespace {

using namespace smc::runtime;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(IsmcBackstepping, ValidationNamesTheFirstBadGroup) {
  const auto with = [](auto change) {
    IsmcBacksteppingGains g = smc_test::exciter_ismc_gains();
    change(g);
    return validate(g);
  };
  EXPECT_EQ(validate(smc_test::exciter_ismc_gains()), IsmcBacksteppingStatus::ok);
  EXPECT_EQ(with([](auto& g) { g.surface = static_cast<ExciterSurface>(5); }), IsmcBacksteppingStatus::invalid_mode);
  EXPECT_EQ(with([](auto& g) { g.mass = 0.0; }), IsmcBacksteppingStatus::invalid_model);
  EXPECT_EQ(with([](auto& g) { g.supply_pressure = -1.0; }), IsmcBacksteppingStatus::invalid_model);
  EXPECT_EQ(with([](auto& g) { g.n1 = kNan; }), IsmcBacksteppingStatus::invalid_surface);
  EXPECT_EQ(with([](auto& g) {
              g.surface = ExciterSurface::conventional;
              g.lambda = 0.0;
            }),
            IsmcBacksteppingStatus::invalid_surface);
  EXPECT_EQ(with([](auto& g) { g.phi = 0.0; }), IsmcBacksteppingStatus::invalid_switching);
  EXPECT_EQ(with([](auto& g) { g.k0 = -1.0; }), IsmcBacksteppingStatus::invalid_backstepping);
  EXPECT_EQ(with([](auto& g) { g.alpha = 0.0; }), IsmcBacksteppingStatus::invalid_differentiator);
  EXPECT_EQ(with([](auto& g) {
              g.alpha = 0.0;
              g.differentiator = ExciterDifferentiator::levant;
            }),
            IsmcBacksteppingStatus::ok);  // the unused differentiator is not checked
  EXPECT_EQ(with([](auto& g) { g.ts = 0.0; }), IsmcBacksteppingStatus::invalid_sample_period);
  EXPECT_EQ(with([](auto& g) { g.u_max = kInf; }), IsmcBacksteppingStatus::invalid_output_limit);
  IsmcBackstepping c;
  EXPECT_EQ(c.step({0, 0, 0, 0}, {0, 0, 0}), 0.0);  // never set up
  EXPECT_TRUE(c.fault());
}

TEST(IsmcBackstepping, IntegralSurfaceStartsAtZeroAndTheLawFollowsItsTerms) {
  const IsmcBacksteppingGains g = smc_test::exciter_ismc_gains();
  IsmcBackstepping c;
  ASSERT_EQ(c.setup(g), IsmcBacksteppingStatus::ok);
  const ExciterMeasurement x{0.012, 0.03, 5.9e6, 3.4e6};
  const ExciterReference r{0.01, 0.05, 1.5};
  const double uh = c.step(x, r);
  const double e1 = 0.002, e2 = -0.02;
  EXPECT_NEAR(c.sliding_variable(), 0.0, 1e-18);  // z_I(0) = −e2(0)
  const double un = g.mass * (-g.n1 * e1 - g.n2 * e2 + g.gravity + g.damping / g.mass * x.velocity + r.acceleration);
  EXPECT_NEAR(c.ideal_force(), un, 1e-9);  // s = 0: no switching term
  EXPECT_NEAR(c.integral_state(), -e2 + g.ts * (g.n1 * e1 + g.n2 * e2), 1e-15);
  // uh = r / a4(sign r): a4 uh reproduces the demanded force rate on the side of its sign.
  const double force = x.pressure_1 * g.area_1 - x.pressure_2 * g.area_2;
  const double ee = force - un;
  EXPECT_NEAR(c.force_error(), ee, 1e-9);
  const double v1 = g.volume_1 + g.area_1 * x.position, v2 = g.volume_2 - g.area_2 * x.position;
  const double a3 = g.bulk_modulus * (g.area_1 * g.area_1 / v1 + g.area_2 * g.area_2 / v2);
  const double rate = a3 * x.velocity + c.ideal_force_rate() - g.k_e * ee - g.k0 * std::max(-1.0, std::min(1.0, ee / g.phi0));
  const double a4 = c.force_rate_gain(x.position, x.pressure_1, x.pressure_2, rate);
  EXPECT_GT(a4, 0.0);
  EXPECT_NEAR(uh * a4, rate, 1e-9 * std::abs(rate));
  EXPECT_EQ(uh > 0.0, rate > 0.0);
  // The other side's a4 differs (sign(uh) matters).
  EXPECT_NE(c.force_rate_gain(x.position, x.pressure_1, x.pressure_2, -rate), a4);
  // Conventional surface: s = e2 + λ e1 from the first sample.
  IsmcBacksteppingGains cg = g;
  cg.surface = ExciterSurface::conventional;
  IsmcBackstepping conv;
  ASSERT_EQ(conv.setup(cg), IsmcBacksteppingStatus::ok);
  conv.step(x, r);
  EXPECT_NEAR(conv.sliding_variable(), e2 + g.lambda * e1, 1e-15);
}

TEST(IsmcBackstepping, CommandSaturates) {
  IsmcBackstepping c;
  ASSERT_EQ(c.setup(smc_test::exciter_ismc_gains()), IsmcBacksteppingStatus::ok);
  const double uh = c.step({0.0, 10.0, 5.2e6, 5.1e6}, {0.0, 10.0, 0.0});  // a3 ż alone needs |uh| ≫ 1
  EXPECT_EQ(std::abs(uh), 1.0);
  EXPECT_TRUE(c.saturated());
}

TEST(Differentiators, TrackTheDerivativeOfASineWithinTheirBounds) {
  const double ts = 1e-4, w = 2.0 * M_PI, amp = 4000.0;  // f = 4000 sin(2π t) [N]
  AtanDifferentiator smd;
  LevantDifferentiator red;
  ASSERT_TRUE(smd.setup(3e4, 0.05, 2e-3, ts));
  ASSERT_TRUE(red.setup(2e5, ts));
  double smd_err = 0.0, red_err = 0.0;
  for (int k = 0; k < 30000; ++k) {
    const double t = k * ts, f = amp * std::sin(w * t), df = amp * w * std::cos(w * t);
    const double a = smd.step(f), b = red.step(f);
    if (t > 1.0) {
      smd_err = std::max(smd_err, std::abs(a - df));
      red_err = std::max(red_err, std::abs(b - df));
    }
  }
  // The spec's bound for the atan SMD: τ sup|f̈| + sup|f̈|/(αγ cos²(h/α)), h = sup|ḟ|.
  const double h = amp * w, ddf = amp * w * w, c = std::cos(h / 3e4);
  const double bound = 2e-3 * ddf + ddf / (3e4 * 0.05 * c * c);
  EXPECT_LT(smd_err, 1.1 * bound) << "bound " << bound;
  EXPECT_LT(red_err, 0.02 * h);  // Levant: O(L Ts) = 20 N/s against |ḟ| = 25 kN/s
  EXPECT_FALSE(smd.setup(0.0, 0.05, 2e-3, ts));
  EXPECT_FALSE(red.setup(-1.0, ts));
}

TEST(IsmcBackstepping, AbuseNeverGivesANonFiniteOrOutOfRangeCommand) {
  for (int variant = 0; variant < 4; ++variant) {
    IsmcBacksteppingGains g = smc_test::exciter_ismc_gains();
    g.differentiator = variant & 1 ? ExciterDifferentiator::levant : ExciterDifferentiator::atan_smd;
    g.surface = variant & 2 ? ExciterSurface::conventional : ExciterSurface::integral;
    IsmcBackstepping c;
    ASSERT_EQ(c.setup(g), IsmcBacksteppingStatus::ok);
    std::mt19937 gen(static_cast<unsigned>(variant) + 3U);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const double specials[] = {kNan, kInf, -kInf, 1e308, -1e308, 4.9e-324, 0.0};
    auto value = [&](double scale) {
      if (unit(gen) < 0.05) return specials[static_cast<int>(unit(gen) * 7.0) % 7];
      return (unit(gen) - 0.5) * scale * std::pow(10.0, 4.0 * unit(gen) - 2.0);
    };
    bool any_fault = false;
    for (int k = 0; k < 200000; ++k) {
      const ExciterMeasurement x{value(0.2), value(1.0), value(1e7), value(1e7)};
      const ExciterReference r{value(0.2), value(1.0), value(10.0)};
      const bool valid = std::isfinite(x.position) && std::isfinite(x.velocity) && std::isfinite(x.pressure_1) &&
                         std::isfinite(x.pressure_2) && std::isfinite(r.position) && std::isfinite(r.velocity) &&
                         std::isfinite(r.acceleration);
      const double uh = c.step(x, r);
      ASSERT_TRUE(std::isfinite(uh));
      ASSERT_LE(std::abs(uh), g.u_max);
      ASSERT_TRUE(std::isfinite(c.integral_state()));
      if (!valid) {
        ASSERT_TRUE(c.fault());
        any_fault = true;
      }
    }
    EXPECT_TRUE(any_fault);
    c.reset();
    EXPECT_FALSE(c.fault());
    EXPECT_EQ(c.integral_state(), 0.0);
  }
}

TEST(IsmcBacksteppingCApi, MatchesTheCppControllerAndIsNullSafe) {
  const IsmcBacksteppingGains g = smc_test::exciter_ismc_gains();
  IsmcBackstepping cpp;
  ASSERT_EQ(cpp.setup(g), IsmcBacksteppingStatus::ok);
  smc_ismc_backstepping c{};
  const double x0[4] = {0, 0, 5e6, 5e6}, r0[3] = {0, 0, 0};
  EXPECT_EQ(smc_ismc_backstepping_step(&c, x0, r0), 0.0);
  EXPECT_EQ(smc_ismc_backstepping_fault(&c), 1);
  const smc_ismc_backstepping_gains cg{0, 0, 0, g.mass, g.damping, g.gravity, g.area_1, g.area_2, g.volume_1, g.volume_2,
                                       g.bulk_modulus, g.flow_gain, g.supply_pressure, g.tank_pressure, g.n1, g.n2, g.lambda,
                                       g.rho, g.phi, g.k_e, g.k0, g.phi0, g.alpha, g.gamma, g.tau_d, g.levant_l, g.ts, g.u_max};
  ASSERT_EQ(smc_ismc_backstepping_setup(&c, &cg), SMC_ISMC_BACKSTEPPING_OK);
  for (int k = 0; k < 2000; ++k) {
    const double t = k * g.ts;
    const double x[4] = {0.01 * std::sin(t), 0.01 * std::cos(t), 5.3e6 + 1e4 * k, 3.4e6}, r[3] = {0.01 * t, 0.01, 0.0};
    ASSERT_EQ(smc_ismc_backstepping_step(&c, x, r), cpp.step({x[0], x[1], x[2], x[3]}, {r[0], r[1], r[2]}));
  }
  EXPECT_EQ(smc_ismc_backstepping_sliding_variable(&c), cpp.sliding_variable());
  EXPECT_EQ(smc_ismc_backstepping_ideal_force(&c), cpp.ideal_force());
  EXPECT_EQ(smc_ismc_backstepping_force_error(&c), cpp.force_error());
  EXPECT_EQ(smc_ismc_backstepping_step(&c, nullptr, r0), 0.0);
  EXPECT_EQ(smc_ismc_backstepping_fault(&c), 1);
  smc_ismc_backstepping_reset(&c);
  EXPECT_EQ(smc_ismc_backstepping_fault(&c), 0);
  EXPECT_EQ(smc_ismc_backstepping_setup(nullptr, &cg), SMC_ISMC_BACKSTEPPING_NULL_ARGUMENT);
  EXPECT_EQ(smc_ismc_backstepping_step(nullptr, x0, r0), 0.0);
  smc_ismc_backstepping_gains bad = cg;
  bad.surface = 7;
  EXPECT_EQ(smc_ismc_backstepping_setup(&c, &bad), SMC_ISMC_BACKSTEPPING_INVALID_MODE);
  EXPECT_STREQ(smc_ismc_backstepping_status_string(SMC_ISMC_BACKSTEPPING_INVALID_MODEL), "invalid_model");
  EXPECT_STREQ(smc_ismc_backstepping_status_string(SMC_ISMC_BACKSTEPPING_NULL_ARGUMENT), "null_argument");
}

}  // namespace
