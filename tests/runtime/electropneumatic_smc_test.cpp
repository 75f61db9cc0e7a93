// The seed-004 MIMO SMC / ASMC (runtime/electropneumatic_smc.hpp) and the lag-cascade
// references (runtime/reference_filter.hpp): validation, the inverse dynamics in flow space
// (the commanded openings realise the imposed jerk and pressure rate in the control model),
// adaptation with projection, faults, abuse and the C API.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "electropneumatic_fixture.hpp"
#include "smc/runtime/electropneumatic_smc.hpp"
#include "smc/runtime/reference_filter.hpp"
#include "smc/runtime/smc_runtime.h"

namespace rt = smc::runtime;

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

double poly(const double (&c)[6], double xi) {
  double v = 0.0, p = 1.0;
  for (double ci : c) {
    v += ci * p;
    p *= xi;
  }
  return v;
}

/// The control model of the header, evaluated independently: ȧ and ṗ_P for openings u.
struct ModelRates {
  double jerk, pressure_rate;
};
ModelRates control_model(const rt::ElectropneumaticSmcGains& g, const rt::PneumaticMeasurement& x, double up,
                         double un) {
  const double krt = g.polytropic_index * g.gas_constant * g.temperature;
  const double vp = g.dead_volume_p + g.area_p * (g.stroke / 2 + x.position);
  const double vn = g.dead_volume_n + g.area_n * (g.stroke / 2 - x.position);
  const double xp = (x.pressure_p - g.pressure_center) / g.pressure_half_range;
  const double xn = (x.pressure_n - g.pressure_center) / g.pressure_half_range;
  const double qp = poly(g.flow_p.phi, xp) + poly(up >= 0 ? g.flow_p.psi_fill : g.flow_p.psi_exhaust, xp) * up;
  const double qn = poly(g.flow_n.phi, xn) + poly(un >= 0 ? g.flow_n.psi_fill : g.flow_n.psi_exhaust, xn) * un;
  const double dpp = krt / vp * qp - g.polytropic_index * g.area_p * x.pressure_p * x.velocity / vp;
  const double dpn = krt / vn * qn + g.polytropic_index * g.area_n * x.pressure_n * x.velocity / vn;
  const double a = (g.area_p * x.pressure_p - g.area_n * x.pressure_n - g.viscous_friction * x.velocity -
                    (g.area_p - g.area_n) * g.atmospheric_pressure) / g.mass;
  return {(g.area_p * dpp - g.area_n * dpn - g.viscous_friction * a) / g.mass, dpp};
}

}  // namespace

TEST(ElectropneumaticSmc, DefaultsAreNotSetUpAndTheFixtureValidates) {
  EXPECT_EQ(rt::validate(rt::ElectropneumaticSmcGains{}), rt::ElectropneumaticSmcStatus::invalid_model);
  for (auto law : {rt::PneumaticLaw::classic_smc, rt::PneumaticLaw::adaptive_smc}) {
    EXPECT_EQ(rt::validate(smc_test::electropneumatic_gains(law)), rt::ElectropneumaticSmcStatus::ok);
  }
  rt::ElectropneumaticSmc c;
  EXPECT_EQ(c.status(), rt::ElectropneumaticSmcStatus::not_set_up);
  const auto u = c.step({0, 0, 3e5, 3e5}, {0, 0, 0, 0, 3e5, 0});
  EXPECT_EQ(u.u_p, 0.0);
  EXPECT_EQ(u.u_n, 0.0);
  EXPECT_TRUE(c.fault());
}

TEST(ElectropneumaticSmc, ValidationNamesTheFirstBadGroup) {
  using S = rt::ElectropneumaticSmcStatus;
  const auto base = smc_test::electropneumatic_gains(rt::PneumaticLaw::adaptive_smc);
  const auto with = [&](auto edit) {
    auto g = base;
    edit(g);
    return rt::validate(g);
  };
  EXPECT_EQ(with([](auto& g) { g.law = static_cast<rt::PneumaticLaw>(7); }), S::invalid_law);
  EXPECT_EQ(with([](auto& g) { g.mass = 0.0; }), S::invalid_model);
  EXPECT_EQ(with([](auto& g) { g.dead_volume_n = kNaN; }), S::invalid_model);
  EXPECT_EQ(with([](auto& g) { g.viscous_friction = -1.0; }), S::invalid_model);
  EXPECT_EQ(with([](auto& g) { g.pressure_half_range = 0.0; }), S::invalid_flow_model);
  EXPECT_EQ(with([](auto& g) { g.psi_min = 0.0; }), S::invalid_flow_model);
  EXPECT_EQ(with([](auto& g) { g.flow_n.psi_exhaust[3] = kNaN; }), S::invalid_flow_model);
  EXPECT_EQ(with([](auto& g) { g.c2 = 0.0; }), S::invalid_surface);
  EXPECT_EQ(with([](auto& g) { g.eta2 = -1.0; }), S::invalid_switching);
  EXPECT_EQ(with([](auto& g) { g.layer1 = kNaN; }), S::invalid_switching);
  EXPECT_EQ(with([](auto& g) { g.gamma_kd1 = -1e-3; }), S::invalid_adaptation);
  EXPECT_EQ(with([](auto& g) { g.theta_bound1 = 5.0; }), S::invalid_adaptation);  // (kp1, kd1) outside
  EXPECT_EQ(with([](auto& g) { g.c1_max = 300.0; }), S::invalid_adaptation);      // c1 outside its box
  EXPECT_EQ(with([](auto& g) { g.c2_min = 0.0; }), S::invalid_adaptation);
  EXPECT_EQ(with([](auto& g) { g.ts = 0.0; }), S::invalid_sample_period);
  EXPECT_EQ(with([](auto& g) { g.u_max = 1.5; }), S::invalid_output_limit);
  // The classic law ignores the adaptation fields.
  auto classic = base;
  classic.law = rt::PneumaticLaw::classic_smc;
  classic.theta_bound1 = 0.0;
  EXPECT_EQ(rt::validate(classic), S::ok);
  for (int s = 0; s <= 9; ++s) EXPECT_STRNE(rt::to_string(static_cast<S>(s)), "unknown");
}

// Input–output linearisation: without saturation or the ψ floor, the openings make the control
// model's jerk and ṗ_P exactly what the law imposes (G⁻¹ applied in flow space, the sign of
// each opening consistent with the ψ branch used).
TEST(ElectropneumaticSmc, OpeningsRealiseTheImposedJerkAndPressureRate) {
  auto g = smc_test::electropneumatic_gains(rt::PneumaticLaw::classic_smc);
  g.layer1 = 5.0;  // smooth terms so that the imposed rates are easy to state
  g.layer2 = 1e4;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> pos(-0.15, 0.15), vel(-0.3, 0.3), pp(2.5e5, 4.5e5), err(-2e-3, 2e-3);
  int checked = 0;
  for (int trial = 0; trial < 400; ++trial) {
    rt::ElectropneumaticSmc c;
    ASSERT_EQ(c.setup(g), rt::ElectropneumaticSmcStatus::ok);
    const double y = pos(rng), v = vel(rng), p_p = pp(rng);
    // p_N near the force balance at rest so that a stays moderate.
    const double p_n = (g.area_p * p_p - (g.area_p - g.area_n) * g.atmospheric_pressure) / g.area_n + 2e4 * err(rng) / 2e-3;
    const rt::PneumaticMeasurement x{y, v, p_p, p_n};
    const rt::PneumaticReference r{y - err(rng), v - 50 * err(rng), 0.5, 3.0, p_p - 5e3, 100.0};
    const auto u = c.step(x, r);
    if (c.saturated() || !c.invertible()) continue;
    const double a = c.acceleration(x);
    const double e = x.position - r.position, de = x.velocity - r.velocity, dde = a - r.acceleration;
    const double s1 = g.c1 * e + g.c2 * de + dde, s2 = x.pressure_p - r.pressure;
    EXPECT_NEAR(c.s1(), s1, 1e-9 * (1 + std::abs(s1)));
    const double w1 = r.jerk - g.c1 * de - g.c2 * dde - g.eta1 * rt::sat_unit(s1 / g.layer1);
    const double w2 = r.pressure_rate - g.eta2 * rt::sat_unit(s2 / g.layer2);
    const ModelRates m = control_model(g, x, u.u_p, u.u_n);
    EXPECT_NEAR(m.jerk, w1, 1e-6 * (1 + std::abs(w1)));
    EXPECT_NEAR(m.pressure_rate, w2, 1e-6 * (1 + std::abs(w2)));
    // G(x) (48)-(51) for the signs used: g12 < 0 (the lost minus sign of (49)), det > 0.
    const auto G = c.decoupling(x, u.u_p, u.u_n);
    EXPECT_GT(G.g11, 0.0);
    EXPECT_LT(G.g12, 0.0);
    EXPECT_GT(G.g21, 0.0);
    EXPECT_EQ(G.g22, 0.0);
    EXPECT_GT(G.determinant(), 0.0);
    ++checked;
  }
  EXPECT_GT(checked, 200);
}

TEST(ElectropneumaticSmc, ThePsiFloorIsReportedAndKeepsTheCommandBounded) {
  auto g = smc_test::electropneumatic_gains(rt::PneumaticLaw::classic_smc);
  for (double& c : g.flow_p.psi_fill) c = 0.0;  // a valve that cannot fill chamber P
  g.flow_p.psi_fill[0] = 1e-6;
  rt::ElectropneumaticSmc c;
  ASSERT_EQ(c.setup(g), rt::ElectropneumaticSmcStatus::ok);
  const auto u = c.step({0.0, 0.0, 3e5, 3.4e5}, {0.0, 0.0, 0.0, 0.0, 3.5e5, 1e6});  // needs fast filling
  EXPECT_FALSE(c.invertible());
  EXPECT_TRUE(c.saturated());
  EXPECT_EQ(u.u_p, g.u_max);
  EXPECT_FALSE(c.fault());
}

TEST(ElectropneumaticSmc, ClassicLawSwitchesWithTheSignOfTheSurfaces) {
  const auto g = smc_test::electropneumatic_gains(rt::PneumaticLaw::classic_smc);
  rt::ElectropneumaticSmc c;
  ASSERT_EQ(c.setup(g), rt::ElectropneumaticSmcStatus::ok);
  const rt::PneumaticMeasurement x{0.0, 0.0, 3e5, (g.area_p * 3e5 - (g.area_p - g.area_n) * 1e5) / g.area_n};
  const auto above = c.step(x, {0.0, 0.0, 0.0, 0.0, 3e5 - 10.0, 0.0});  // p_P above p_Pd: exhaust P
  c.reset();
  const auto below = c.step(x, {0.0, 0.0, 0.0, 0.0, 3e5 + 10.0, 0.0});
  EXPECT_LT(above.u_p, below.u_p);
  // ±η2 around a balanced state: the two openings straddle the one that holds p_P.
  const double hold = 0.5 * (above.u_p + below.u_p);
  EXPECT_LT(above.u_p, hold);
  EXPECT_GT(below.u_p, hold);
}

TEST(ElectropneumaticSmc, AdaptationGrowsKpAndStaysInsideEveryBoundUnderAbuse) {
  const auto g = smc_test::electropneumatic_gains(rt::PneumaticLaw::adaptive_smc);
  rt::ElectropneumaticSmc c;
  ASSERT_EQ(c.setup(g), rt::ElectropneumaticSmcStatus::ok);
  // A persistent position and velocity error: s1 ≠ 0, so kp1 grows (its law is γ s² ≥ 0) and
  // c1 moves (ĉ̇11 = γ_c1 s1 ė).
  const rt::PneumaticMeasurement x{0.01, 0.01, 3e5, 3.4e5};
  double kp_prev = c.kp1();
  for (int k = 0; k < 50; ++k) {
    c.step(x, {0.0, 0.0, 0.0, 0.0, 3e5, 0.0});
    EXPECT_GE(c.kp1(), kp_prev);
    kp_prev = c.kp1();
  }
  EXPECT_GT(c.kp1(), g.kp1);
  EXPECT_NE(c.c1_hat(), g.c1);
  // Random, huge inputs: every adapted parameter inside its projection set, outputs bounded.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int k = 0; k < 200000; ++k) {
    const double scale = std::pow(10.0, 6.0 * std::abs(unit(rng)));
    const rt::PneumaticMeasurement m{0.2 * unit(rng), scale * unit(rng), 4e5 + scale * unit(rng), 4e5 + scale * unit(rng)};
    const rt::PneumaticReference r{0.1 * unit(rng), unit(rng), 10 * unit(rng), 100 * unit(rng), 3e5, 1e3 * unit(rng)};
    const auto u = c.step(m, r);
    ASSERT_TRUE(std::isfinite(u.u_p) && std::isfinite(u.u_n));
    ASSERT_LE(std::abs(u.u_p), g.u_max);
    ASSERT_LE(std::abs(u.u_n), g.u_max);
    ASSERT_LE(std::hypot(c.kp1(), c.kd1()), g.theta_bound1 * (1 + 1e-12));
    ASSERT_LE(std::hypot(c.kp2(), c.kd2()), g.theta_bound2 * (1 + 1e-12));
    ASSERT_TRUE(c.kp1() >= 0 && c.kd1() >= 0 && c.kp2() >= 0 && c.kd2() >= 0);
    ASSERT_TRUE(c.c1_hat() >= g.c1_min && c.c1_hat() <= g.c1_max);
    ASSERT_TRUE(c.c2_hat() >= g.c2_min && c.c2_hat() <= g.c2_max);
  }
  EXPECT_NEAR(std::hypot(c.kp1(), c.kd1()), g.theta_bound1, 1e-9 * g.theta_bound1);  // reached the ball
}

TEST(ElectropneumaticSmc, ProjectionKeepsMovingAlongTheBoundWhenTheUpdatePointsOut) {
  auto g = smc_test::electropneumatic_gains(rt::PneumaticLaw::adaptive_smc);
  g.kp1 = 0.0;
  g.kd1 = 1.0;
  g.theta_bound1 = 1.0;  // θ̂_1 starts on the ball
  g.gamma_kp1 = 1.0;
  g.gamma_kd1 = 0.0;
  rt::ElectropneumaticSmc c;
  ASSERT_EQ(c.setup(g), rt::ElectropneumaticSmcStatus::ok);
  c.step({0.01, 0.0, 3e5, 3.4e5}, {0.0, 0.0, 0.0, 0.0, 3e5, 0.0});
  // The update (γ s², 0) is tangent at (0, 1): kp grows, the norm stays at the bound.
  EXPECT_GT(c.kp1(), 0.0);
  EXPECT_NEAR(std::hypot(c.kp1(), c.kd1()), 1.0, 1e-12);
}

TEST(ElectropneumaticSmc, NonFiniteInputGivesAHoldSampleWithoutTouchingTheState) {
  const auto g = smc_test::electropneumatic_gains(rt::PneumaticLaw::adaptive_smc);
  rt::ElectropneumaticSmc a, b;
  ASSERT_EQ(a.setup(g), rt::ElectropneumaticSmcStatus::ok);
  ASSERT_EQ(b.setup(g), rt::ElectropneumaticSmcStatus::ok);
  const rt::PneumaticReference r{0.0, 0.0, 0.0, 0.0, 3e5, 0.0};
  for (int k = 0; k < 20; ++k) {
    const rt::PneumaticMeasurement x{1e-3 * k, 0.01, 3e5 + 10.0 * k, 3.4e5};
    a.step(x, r);
    b.step(x, r);
    if (k == 10) {
      const auto u = a.step({kNaN, 0.0, 3e5, 3.4e5}, r);
      EXPECT_EQ(u.u_p, 0.0);
      EXPECT_EQ(u.u_n, 0.0);
      EXPECT_TRUE(a.fault());
      const auto v = a.step(x, {0.0, 0.0, kNaN, 0.0, 3e5, 0.0});
      EXPECT_EQ(v.u_p, 0.0);
    }
  }
  EXPECT_EQ(a.kp1(), b.kp1());
  EXPECT_EQ(a.c1_hat(), b.c1_hat());
  EXPECT_EQ(a.s1(), b.s1());
  EXPECT_TRUE(a.fault());  // sticky
  a.reset();
  EXPECT_FALSE(a.fault());
  EXPECT_EQ(a.kp1(), g.kp1);
  EXPECT_EQ(a.c1_hat(), g.c1);
}

TEST(ElectropneumaticSmcCApi, MatchesTheCppControllerAndIsNullSafe) {
  const auto g = smc_test::electropneumatic_gains(rt::PneumaticLaw::adaptive_smc);
  smc_electropneumatic_gains cg{};
  cg.law = SMC_PNEUMATIC_LAW_ADAPTIVE_SMC;
  cg.mass = g.mass;
  cg.area_p = g.area_p;
  cg.area_n = g.area_n;
  cg.dead_volume_p = g.dead_volume_p;
  cg.dead_volume_n = g.dead_volume_n;
  cg.stroke = g.stroke;
  cg.polytropic_index = g.polytropic_index;
  cg.gas_constant = g.gas_constant;
  cg.temperature = g.temperature;
  cg.viscous_friction = g.viscous_friction;
  cg.atmospheric_pressure = g.atmospheric_pressure;
  cg.pressure_center = g.pressure_center;
  cg.pressure_half_range = g.pressure_half_range;
  cg.psi_min = g.psi_min;
  double* fields[36] = {&cg.flow_p_phi_0,         &cg.flow_p_phi_1,         &cg.flow_p_phi_2,
                        &cg.flow_p_phi_3,         &cg.flow_p_phi_4,         &cg.flow_p_phi_5,
                        &cg.flow_p_psi_fill_0,    &cg.flow_p_psi_fill_1,    &cg.flow_p_psi_fill_2,
                        &cg.flow_p_psi_fill_3,    &cg.flow_p_psi_fill_4,    &cg.flow_p_psi_fill_5,
                        &cg.flow_p_psi_exhaust_0, &cg.flow_p_psi_exhaust_1, &cg.flow_p_psi_exhaust_2,
                        &cg.flow_p_psi_exhaust_3, &cg.flow_p_psi_exhaust_4, &cg.flow_p_psi_exhaust_5,
                        &cg.flow_n_phi_0,         &cg.flow_n_phi_1,         &cg.flow_n_phi_2,
                        &cg.flow_n_phi_3,         &cg.flow_n_phi_4,         &cg.flow_n_phi_5,
                        &cg.flow_n_psi_fill_0,    &cg.flow_n_psi_fill_1,    &cg.flow_n_psi_fill_2,
                        &cg.flow_n_psi_fill_3,    &cg.flow_n_psi_fill_4,    &cg.flow_n_psi_fill_5,
                        &cg.flow_n_psi_exhaust_0, &cg.flow_n_psi_exhaust_1, &cg.flow_n_psi_exhaust_2,
                        &cg.flow_n_psi_exhaust_3, &cg.flow_n_psi_exhaust_4, &cg.flow_n_psi_exhaust_5};
  for (int i = 0; i < 6; ++i) {
    *fields[i] = g.flow_p.phi[i];
    *fields[6 + i] = g.flow_p.psi_fill[i];
    *fields[12 + i] = g.flow_p.psi_exhaust[i];
    *fields[18 + i] = g.flow_n.phi[i];
    *fields[24 + i] = g.flow_n.psi_fill[i];
    *fields[30 + i] = g.flow_n.psi_exhaust[i];
  }
  cg.c1 = g.c1;
  cg.c2 = g.c2;
  cg.eta1 = g.eta1;
  cg.eta2 = g.eta2;
  cg.layer1 = g.layer1;
  cg.layer2 = g.layer2;
  cg.kp1 = g.kp1;
  cg.kd1 = g.kd1;
  cg.kp2 = g.kp2;
  cg.kd2 = g.kd2;
  cg.gamma_kp1 = g.gamma_kp1;
  cg.gamma_kd1 = g.gamma_kd1;
  cg.gamma_kp2 = g.gamma_kp2;
  cg.gamma_kd2 = g.gamma_kd2;
  cg.theta_bound1 = g.theta_bound1;
  cg.theta_bound2 = g.theta_bound2;
  cg.gamma_c1 = g.gamma_c1;
  cg.gamma_c2 = g.gamma_c2;
  cg.c1_min = g.c1_min;
  cg.c1_max = g.c1_max;
  cg.c2_min = g.c2_min;
  cg.c2_max = g.c2_max;
  cg.sdot_filter = g.sdot_filter;
  cg.ts = g.ts;
  cg.u_max = g.u_max;
  smc_electropneumatic c{};
  double u[2] = {7.0, 7.0};
  const double x0[4] = {0.0, 0.0, 3e5, 3.4e5}, r0[6] = {0.0, 0.0, 0.0, 0.0, 3e5, 0.0};
  smc_electropneumatic_step(&c, x0, r0, u);  // not set up
  EXPECT_EQ(u[0], 0.0);
  EXPECT_EQ(smc_electropneumatic_fault(&c), 1);
  ASSERT_EQ(smc_electropneumatic_setup(&c, &cg), SMC_ELECTROPNEUMATIC_OK);
  rt::ElectropneumaticSmc cpp;
  ASSERT_EQ(cpp.setup(g), rt::ElectropneumaticSmcStatus::ok);
  for (int k = 0; k < 500; ++k) {
    const double x[4] = {1e-3 * std::sin(0.01 * k), 0.01 * std::cos(0.02 * k), 3e5 + 100.0 * k, 3.4e5 - 50.0 * k};
    const double r[6] = {0.0, 0.0, 0.1, 0.0, 3.1e5, 10.0};
    smc_electropneumatic_step(&c, x, r, u);
    const auto v = cpp.step({x[0], x[1], x[2], x[3]}, {r[0], r[1], r[2], r[3], r[4], r[5]});
    ASSERT_EQ(u[0], v.u_p);
    ASSERT_EQ(u[1], v.u_n);
  }
  double adapted[6];
  smc_electropneumatic_adapted(&c, adapted);
  EXPECT_EQ(adapted[0], cpp.kp1());
  EXPECT_EQ(adapted[4], cpp.c1_hat());
  EXPECT_EQ(adapted[5], cpp.c2_hat());
  smc_electropneumatic_step(&c, nullptr, r0, u);
  EXPECT_EQ(u[0], 0.0);
  EXPECT_EQ(smc_electropneumatic_fault(&c), 1);
  smc_electropneumatic_step(&c, x0, r0, nullptr);  // no output buffer: nothing happens
  smc_electropneumatic_reset(&c);
  EXPECT_EQ(smc_electropneumatic_fault(&c), 0);
  EXPECT_EQ(smc_electropneumatic_setup(nullptr, &cg), SMC_ELECTROPNEUMATIC_NULL_ARGUMENT);
  smc_electropneumatic_step(nullptr, x0, r0, u);
  EXPECT_EQ(u[1], 0.0);
  smc_electropneumatic_adapted(nullptr, adapted);
  EXPECT_EQ(adapted[0], 0.0);
  smc_electropneumatic_gains bad = cg;
  bad.law = 5;
  EXPECT_EQ(smc_electropneumatic_setup(&c, &bad), SMC_ELECTROPNEUMATIC_INVALID_LAW);
  EXPECT_STREQ(smc_electropneumatic_status_string(SMC_ELECTROPNEUMATIC_INVALID_ADAPTATION), "invalid_adaptation");
  EXPECT_STREQ(smc_electropneumatic_status_string(SMC_ELECTROPNEUMATIC_NULL_ARGUMENT), "null_argument");
}

// The exact ZOH discretisation of the lag cascade against a fine RK4 integration, and the
// derivatives it reports against finite differences of its own output.
TEST(LagCascadeReference, ExactDiscretisationAndConsistentDerivatives) {
  const double w = 20.0, ts = 1e-3;
  for (int order = 1; order <= 4; ++order) {
    rt::LagCascadeReference ref;
    ASSERT_TRUE(ref.setup(order, w, ts));
    ref.reset(0.1);
    double x[4] = {0.1, 0.1, 0.1, 0.1};
    const auto target = [](int k) { return k < 300 ? 0.5 : -0.2 + 0.1 * std::sin(0.01 * k); };
    double prev[3] = {0, 0, 0}, prev_rate[3] = {0, 0, 0};
    for (int k = 0; k < 800; ++k) {
      const double r = target(k);
      const rt::ReferenceSample s = ref.step(r);
      EXPECT_NEAR(s.value, x[order - 1], 1e-9) << "order " << order << " sample " << k;
      if (k > 1 && k != 300 && order >= 2) {
        // A backward difference is the trapezoid of the derivative over the period (to O(Ts²)
        // of the next-but-one derivative); the scales are ω^n times the step's size.
        const double fd[3] = {(s.value - prev[0]) / ts, (s.rate - prev[1]) / ts, (s.acceleration - prev[2]) / ts};
        EXPECT_NEAR(fd[0], 0.5 * (s.rate + prev_rate[0]), 1e-3 * w);
        if (order >= 3) {
          EXPECT_NEAR(fd[1], 0.5 * (s.acceleration + prev_rate[1]), 1e-3 * w * w);
        }
        if (order >= 4) {
          EXPECT_NEAR(fd[2], 0.5 * (s.jerk + prev_rate[2]), 1e-3 * w * w * w);
        }
      }
      prev_rate[0] = s.rate;
      prev_rate[1] = s.acceleration;
      prev_rate[2] = s.jerk;
      prev[0] = s.value;
      prev[1] = s.rate;
      prev[2] = s.acceleration;
      // RK4 with 100 substeps over the period, target held.
      const int n = 100;
      const double h = ts / n;
      for (int j = 0; j < n; ++j) {
        const auto f = [&](const double* y, double* dy) {
          dy[0] = w * (r - y[0]);
          for (int i = 1; i < order; ++i) dy[i] = w * (y[i - 1] - y[i]);
        };
        double k1[4], k2[4], k3[4], k4[4], t[4];
        f(x, k1);
        for (int i = 0; i < order; ++i) t[i] = x[i] + 0.5 * h * k1[i];
        f(t, k2);
        for (int i = 0; i < order; ++i) t[i] = x[i] + 0.5 * h * k2[i];
        f(t, k3);
        for (int i = 0; i < order; ++i) t[i] = x[i] + h * k3[i];
        f(t, k4);
        for (int i = 0; i < order; ++i) x[i] += h / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
      }
    }
  }
}

TEST(LagCascadeReference, RejectsBadSetupAndHoldsANonFiniteTarget) {
  rt::LagCascadeReference ref;
  EXPECT_FALSE(ref.setup(0, 10.0, 1e-3));
  EXPECT_FALSE(ref.setup(5, 10.0, 1e-3));
  EXPECT_FALSE(ref.setup(4, kNaN, 1e-3));
  EXPECT_FALSE(ref.setup(4, 10.0, 0.0));
  EXPECT_FALSE(ref.is_set_up());
  EXPECT_EQ(ref.step(1.0).value, 0.0);
  ASSERT_TRUE(ref.setup(4, 10.0, 1e-3));
  ref.reset(0.0);
  for (int k = 0; k < 5000; ++k) ref.step(k == 2000 ? kNaN : 1.0);
  const auto s = ref.sample();
  EXPECT_NEAR(s.value, 1.0, 1e-9);  // settled on the held target
  EXPECT_NEAR(s.rate, 0.0, 1e-6);
  EXPECT_TRUE(std::isfinite(s.jerk));
}
