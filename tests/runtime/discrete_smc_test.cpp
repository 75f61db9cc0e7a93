// Misawa's discrete SMC (runtime/discrete_smc.hpp) and the scheduled proportional baseline:
// validation, the one-step bound |S(k+1)| ≤ W(k) and the invariance of the boundary layer
// for γ = 1 under every admissible input-gain error and disturbance, the counterexample for
// the paper's γ = 0.5, decay without chattering, and abuse (NaN, ±Inf, huge values).
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <limits>
#include <random>

#include "runtime_gain_fixtures.hpp"
#include "smc/runtime/discrete_smc.hpp"
#include "smc/runtime/scheduled_proportional.hpp"
#include "smc/runtime/smc_runtime.h"

namespace {

using smc::runtime::DiscreteSmc;
using smc::runtime::DiscreteSmcGains;
using smc::runtime::DiscreteSmcStatus;
using smc::runtime::ScheduledProportional;
using smc::runtime::ScheduledProportionalGains;
using smc::runtime::ScheduledProportionalStatus;
using Vec = DiscreteSmc::Vector3;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

double worst_bound(const DiscreteSmcGains& g, double p) {
  const double b2 = g.beta * g.beta;
  return std::abs(g.g) * (b2 - 1.0) * std::abs(p) + (1.0 + b2) * g.sigma + 2.0 * b2 * g.epsilon;
}

TEST(DiscreteSmc, ValidationNamesTheFirstBadField) {
  EXPECT_EQ(smc::runtime::validate(smc_test::eha_discrete_smc_gains(1e12)), DiscreteSmcStatus::ok);
  auto bad = [](auto mutate) {
    DiscreteSmcGains g = smc_test::eha_discrete_smc_gains(1e12);
    mutate(g);
    return smc::runtime::validate(g);
  };
  EXPECT_EQ(bad([](auto& g) { g.c1 = 0.0; }), DiscreteSmcStatus::invalid_surface);
  EXPECT_EQ(bad([](auto& g) { g.c2 = kNan; }), DiscreteSmcStatus::invalid_surface);
  EXPECT_EQ(bad([](auto& g) { g.ts = -1e-3; }), DiscreteSmcStatus::invalid_sample_period);
  EXPECT_EQ(bad([](auto& g) { g.g = 0.0; }), DiscreteSmcStatus::invalid_input_gain);
  EXPECT_EQ(bad([](auto& g) { g.f_0 = kInf; }), DiscreteSmcStatus::invalid_drift);
  EXPECT_EQ(bad([](auto& g) { g.beta = 0.99; }), DiscreteSmcStatus::invalid_beta);
  EXPECT_EQ(bad([](auto& g) { g.beta = std::sqrt(3.0); }), DiscreteSmcStatus::invalid_beta);
  EXPECT_EQ(bad([](auto& g) { g.beta = 1.7320508; }), DiscreteSmcStatus::ok);
  EXPECT_EQ(bad([](auto& g) { g.sigma = -1.0; }), DiscreteSmcStatus::invalid_sigma);
  EXPECT_EQ(bad([](auto& g) { g.epsilon = 0.0; }), DiscreteSmcStatus::invalid_epsilon);
  EXPECT_EQ(bad([](auto& g) { g.gamma = 0.0; }), DiscreteSmcStatus::invalid_gamma);
  EXPECT_EQ(bad([](auto& g) { g.gamma = 1.01; }), DiscreteSmcStatus::invalid_gamma);
  EXPECT_EQ(bad([](auto& g) { g.u_max = 0.0; }), DiscreteSmcStatus::invalid_output_limit);
  EXPECT_EQ(bad([](auto& g) { g.phi_initial = -1.0; }), DiscreteSmcStatus::invalid_initial_layer);
  DiscreteSmc c;
  EXPECT_EQ(c.step(Vec{0, 0, 0}, Vec{0, 0, 0}, Vec{0, 0, 0}), 0.0);
  EXPECT_TRUE(c.fault()) << "not set up";
  EXPECT_STREQ(smc::runtime::to_string(DiscreteSmcStatus::invalid_beta), "invalid_beta");
}

TEST(DiscreteSmc, NominalPlantReachesTheSurfaceInOneStep) {
  // Δb = 1, d = 0, S(0) far outside the layer: S(1) = g(p̂ − u) is bounded by W(0) and the
  // layer then holds it; with β = 1 and Σ = 0, |S(k+1)| = (K/φ)|S(k)| ≤ |S(k)|/1.1.
  DiscreteSmcGains g = smc_test::eha_discrete_smc_gains(1e12);
  g.beta = 1.0;
  g.sigma = 0.0;
  DiscreteSmc c;
  ASSERT_EQ(c.setup(g), DiscreteSmcStatus::ok);
  Vec x{0.0, 0.0, 0.0};
  double s = 50.0;
  for (int k = 0; k < 400; ++k) {
    const Vec xd{x[0], x[1], x[2] + s};  // C(xd − x) = s
    const double u = c.step(x, xd, xd);
    ASSERT_FALSE(c.fault());
    EXPECT_NEAR(c.surface_value(), s, 1e-9 * std::max(1.0, std::abs(s)));
    const double s_next = g.g * (c.equivalent_control() - u);
    if (k >= 1) {
      EXPECT_LE(std::abs(s_next), std::abs(s) / 1.1 + 1e-15);
    }
    s = s_next;
  }
  EXPECT_LT(std::abs(s), 1e-12);
}

/// One closed-loop step of the S dynamics S(k+1) = g(p̂ − Δb u) − d around the controller.
struct Harness {
  DiscreteSmcGains gains;
  DiscreteSmc controller;
  std::mt19937 gen{7};
  double s = 0.0;

  /// Returns S(k+1); `x` random (so the drift is exercised), `ref` the reference increment.
  double step(double delta_b, double d, double ref, const Vec& x) {
    const Vec xd{x[0], x[1], x[2] + s};
    const Vec xd_next{xd[0], xd[1], xd[2] + ref};
    const double u = controller.step(x, xd, xd_next);
    return gains.g * (controller.equivalent_control() - delta_b * u) - d;
  }
};

TEST(DiscreteSmc, OneStepBoundAndLayerInvarianceUnderEveryAdmissibleUncertainty) {
  std::mt19937 gen(2026);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int inside_checks = 0;
  for (int trial = 0; trial < 200; ++trial) {
    Harness h;
    h.gains = smc_test::eha_discrete_smc_gains(1e12);
    h.gains.beta = 1.0 + 0.72 * unit(gen);
    h.gains.sigma = std::pow(10.0, -3.0 + 3.0 * unit(gen));
    h.gains.epsilon = std::pow(10.0, -3.0 + 2.0 * unit(gen));
    h.gains.g = (unit(gen) < 0.2 ? -1.0 : 1.0) * std::pow(10.0, -1.0 + 2.0 * unit(gen));
    ASSERT_EQ(h.controller.setup(h.gains), DiscreteSmcStatus::ok);
    h.s = 100.0 * (unit(gen) - 0.5);
    const double beta = h.gains.beta;
    for (int k = 0; k < 300; ++k) {
      // Adversarial extremes and random interior values of Δb ∈ [1/β, β] and |d| ≤ Σ.
      const int mode = static_cast<int>(unit(gen) * 3.0);
      const double delta_b = mode == 0 ? beta : (mode == 1 ? 1.0 / beta : 1.0 / beta + (beta - 1.0 / beta) * unit(gen));
      const double d = (unit(gen) < 0.5 ? -1.0 : 1.0) * (mode == 2 ? unit(gen) : 1.0) * h.gains.sigma;
      const double ref = 0.5 * (unit(gen) - 0.5);
      const Vec x{0.01 * (unit(gen) - 0.5), 0.05 * (unit(gen) - 0.5), 5.0 * (unit(gen) - 0.5)};
      const double s_next = h.step(delta_b, d, ref, x);
      ASSERT_FALSE(h.controller.fault());
      ASSERT_FALSE(h.controller.saturated());
      const double p = h.controller.equivalent_control();
      const double tol = 1e-9 * (1.0 + std::abs(h.gains.g * p) + std::abs(h.s));
      EXPECT_LE(std::abs(s_next), worst_bound(h.gains, p) + tol) << "trial " << trial << ", k " << k;
      // γ = 1: the next layer covers the worst case, so S(k+1) is inside it.
      EXPECT_LE(std::abs(s_next), h.controller.layer_width() + tol) << "trial " << trial << ", k " << k;
      ++inside_checks;
      h.s = s_next;
    }
  }
  EXPECT_EQ(inside_checks, 200 * 300);
}

TEST(DiscreteSmc, ThePapersShrunkLayerCanBeLeft) {
  // γ = 0.5, β = 1, Σ ≫ ε: φ = 1.1(Σ + 2ε) while the worst case is 2Σ + 2ε. With S at the
  // layer edge and d = Σ against it, S(k+1) = −K − Σ leaves the layer; with γ = 1 it cannot.
  for (double gamma : {0.5, 1.0}) {
    Harness h;
    h.gains = smc_test::eha_discrete_smc_gains(1e12);
    h.gains.beta = 1.0;
    h.gains.sigma = 1.0;
    h.gains.epsilon = 0.01;
    h.gains.gamma = gamma;
    h.gains.phi_initial = 1.0;
    ASSERT_EQ(h.controller.setup(h.gains), DiscreteSmcStatus::ok);
    h.s = 0.0;
    const Vec x{0.0, 0.0, 0.0};
    h.s = h.step(1.0, 0.0, 0.0, x);  // φ(1) set from p̂(0) = 0
    const double phi = h.controller.layer_width();
    h.s = phi;  // at the edge of the layer
    const double s_next = h.step(1.0, h.gains.sigma, 0.0, x);
    if (gamma < 1.0) {
      EXPECT_GT(std::abs(s_next), h.controller.layer_width() * 1.5) << "γ = 0.5 is not invariant";
    } else {
      EXPECT_LE(std::abs(s_next), h.controller.layer_width() * (1.0 + 1e-12));
    }
  }
}

TEST(DiscreteSmc, AbuseNeverGivesANonFiniteOrOutOfRangeCommand) {
  DiscreteSmcGains g = smc_test::eha_discrete_smc_gains(1e12);
  g.u_max = 300.0;
  DiscreteSmc c;
  ASSERT_EQ(c.setup(g), DiscreteSmcStatus::ok);
  std::mt19937 gen(99);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double specials[] = {kNan, kInf, -kInf, 1e308, -1e308, 4.9e-324, 0.0};
  auto value = [&] {
    const double r = unit(gen);
    if (r < 0.1) return specials[static_cast<int>(unit(gen) * 7.0) % 7];
    return (unit(gen) - 0.5) * std::pow(10.0, 6.0 * unit(gen) - 3.0);
  };
  bool any_fault = false;
  for (int k = 0; k < 200000; ++k) {
    const Vec x{value(), value(), value()}, xd{value(), value(), value()}, xn{value(), value(), value()};
    bool valid = true;
    for (std::size_t i = 0; i < 3; ++i) valid = valid && std::isfinite(x[i]) && std::isfinite(xd[i]) && std::isfinite(xn[i]);
    const double u = c.step(x, xd, xn);
    ASSERT_TRUE(std::isfinite(u));
    ASSERT_LE(std::abs(u), g.u_max);
    if (!valid) {
      ASSERT_TRUE(c.fault());
      any_fault = true;
    }
    ASSERT_TRUE(std::isfinite(c.layer_width()));
    ASSERT_GT(c.layer_width(), 0.0);
  }
  EXPECT_TRUE(any_fault);
  c.reset();
  EXPECT_FALSE(c.fault());
  EXPECT_EQ(c.layer_width(), g.phi_initial);
}

TEST(ScheduledProportional, PapersGainScheduleAndSaturation) {
  ScheduledProportionalGains g{6980.0, 42800.0, 5e-4, 300.0};
  ScheduledProportional c;
  ASSERT_EQ(c.setup(g), ScheduledProportionalStatus::ok);
  EXPECT_DOUBLE_EQ(c.step(0.0, 1e-3), 6980.0 * 1e-3);     // |e| > band: far gain
  EXPECT_DOUBLE_EQ(c.step(0.0, 4e-4), 42800.0 * 4e-4);    // inside the band: near gain
  EXPECT_DOUBLE_EQ(c.step(1e-3, 0.0), -6980.0 * 1e-3);
  EXPECT_DOUBLE_EQ(c.step(0.0, 1.0), 300.0);              // saturated
  EXPECT_DOUBLE_EQ(c.step(0.0, 1e308), 300.0);            // overflow of P·e: clamped
  EXPECT_FALSE(c.fault());
  EXPECT_EQ(c.step(kNan, 0.0), 0.0);
  EXPECT_TRUE(c.fault());
  c.reset();
  EXPECT_FALSE(c.fault());
  EXPECT_EQ(smc::runtime::validate(ScheduledProportionalGains{-1.0, 1.0, 0.0, 1.0}),
            ScheduledProportionalStatus::invalid_gain);
  EXPECT_EQ(smc::runtime::validate(ScheduledProportionalGains{1.0, 1.0, kNan, 1.0}),
            ScheduledProportionalStatus::invalid_band);
  EXPECT_EQ(smc::runtime::validate(ScheduledProportionalGains{1.0, 1.0, 0.0, 0.0}),
            ScheduledProportionalStatus::invalid_output_limit);
  ScheduledProportional unset;
  EXPECT_EQ(unset.step(0.0, 1.0), 0.0);
  EXPECT_TRUE(unset.fault());
}

}  // namespace

namespace {

TEST(DiscreteSmcCApi, MatchesTheCppControllerAndIsNullSafe) {
  const DiscreteSmcGains g = smc_test::eha_discrete_smc_gains(1e12);
  const smc_discrete_smc_gains cg = {g.c1,  g.c2,     g.ts,     g.g,       g.f_x3,  g.f_x2,  g.f_x2x3,     g.f_x2x2,
                                     g.f_0, g.beta,   g.sigma,  g.epsilon, g.gamma, g.u_max, g.phi_initial};
  smc_discrete_smc handle{};
  ASSERT_EQ(smc_discrete_smc_setup(&handle, &cg), SMC_DISCRETE_SMC_OK);
  DiscreteSmc cpp;
  ASSERT_EQ(cpp.setup(g), DiscreteSmcStatus::ok);
  for (int k = 0; k < 100; ++k) {
    const double x[3] = {1e-5 * k, 1e-3, 0.1}, xd[3] = {1e-3, 0.0, 0.0}, xn[3] = {1e-3, 0.0, 0.0};
    const double u_c = smc_discrete_smc_step(&handle, x, xd, xn);
    const double u_cpp = cpp.step({x[0], x[1], x[2]}, {xd[0], xd[1], xd[2]}, {xn[0], xn[1], xn[2]});
    ASSERT_EQ(u_c, u_cpp);
  }
  EXPECT_EQ(smc_discrete_smc_surface(&handle), cpp.surface_value());
  EXPECT_EQ(smc_discrete_smc_layer_width(&handle), cpp.layer_width());
  EXPECT_EQ(smc_discrete_smc_fault(&handle), 0);
  EXPECT_EQ(smc_discrete_smc_step(&handle, nullptr, nullptr, nullptr), 0.0);
  EXPECT_EQ(smc_discrete_smc_fault(&handle), 1);
  smc_discrete_smc_reset(&handle);
  EXPECT_EQ(smc_discrete_smc_fault(&handle), 0);
  smc_discrete_smc never{};
  EXPECT_EQ(smc_discrete_smc_step(&never, nullptr, nullptr, nullptr), 0.0);
  EXPECT_EQ(smc_discrete_smc_fault(&never), 1);
  EXPECT_EQ(smc_discrete_smc_setup(nullptr, &cg), SMC_DISCRETE_SMC_NULL_ARGUMENT);
  EXPECT_STREQ(smc_discrete_smc_status_string(SMC_DISCRETE_SMC_INVALID_BETA), "invalid_beta");
  EXPECT_STREQ(smc_discrete_smc_status_string(SMC_DISCRETE_SMC_NULL_ARGUMENT), "null_argument");
  smc_discrete_smc_gains bad = cg;
  bad.beta = 2.0;
  EXPECT_EQ(smc_discrete_smc_setup(&handle, &bad), SMC_DISCRETE_SMC_INVALID_BETA);
}

}  // namespace
