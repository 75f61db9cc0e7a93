// The electropneumatic actuator of seed 004: the ISO 6358 restriction (continuity at the
// critical ratio, choking, zero at equal pressures), the servo-distributor (sign, exact
// affinity in u for C ∝ |u|, non-affinity for the 1.3 variant), the parameter sets and their
// validation, the chamber volumes, the derivative (36)-(40) at rest and in motion, the friction
// law (38), the control model's polynomial evaluation, and the valve sizing of the spec.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "smc/models/electropneumatic/control_model.hpp"
#include "smc/models/electropneumatic/dynamics.hpp"
#include "smc/models/electropneumatic/flow_polynomial.hpp"
#include "smc/models/electropneumatic/iso6358_valve.hpp"
#include "smc/models/electropneumatic/parameters.hpp"

namespace smc::models {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

/// ISO 6358 flow with the default valve's b, ρ0, T0 at T = 293 K.
double iso(double c, double p_up, double p_down) {
  const ElectropneumaticParameters p;
  return iso6358_mass_flow(c, p_up, p_down, p.valve.critical_pressure_ratio, p.temperature,
                           p.valve.reference_density, p.valve.reference_temperature);
}

/// Expects `p.validate()` to throw std::invalid_argument whose message contains `field`.
void expect_invalid(const ElectropneumaticParameters& p, const std::string& field) {
  try {
    p.validate();
    ADD_FAILURE() << "no exception for " << field;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(Iso6358, ChokedContinuousAndZeroAtEqualPressures) {
  const double c = 1e-8, up = 6e5, b = 0.3;
  const ElectropneumaticParameters p;
  const double choked = c * p.valve.reference_density * up * std::sqrt(p.valve.reference_temperature / p.temperature);
  // Choked: independent of the downstream pressure for p_down/p_up ≤ b.
  for (const double down : {0.0, 1e5, 1.5e5, b * up}) EXPECT_DOUBLE_EQ(iso(c, up, down), choked) << down;
  // Continuous at the critical ratio (the subsonic ellipse starts at 1 there).
  const double below = iso(c, up, b * up * (1.0 - 1e-9)), above = iso(c, up, b * up * (1.0 + 1e-9));
  EXPECT_NEAR(above, below, 1e-8 * choked);
  // Subsonic: decreasing in p_down, zero at equal pressures and beyond.
  double last = choked;
  for (double down = b * up + 1e3; down < up; down += 1e4) {
    const double q = iso(c, up, down);
    EXPECT_LT(q, last) << down;
    EXPECT_GT(q, 0.0) << down;
    last = q;
  }
  EXPECT_EQ(iso(c, up, up), 0.0);
  EXPECT_EQ(iso(c, up, 1.1 * up), 0.0);
  EXPECT_EQ(iso(0.0, up, 1e5), 0.0);
  // The elliptic law at the mid ratio: √(1 − ((r − b)/(1 − b))²).
  const double r = 0.65, z = (r - b) / (1.0 - b);
  EXPECT_NEAR(iso(c, up, r * up), choked * std::sqrt(1.0 - z * z), 1e-14 * choked);
  // Linear in the conductance.
  EXPECT_NEAR(iso(3.0 * c, up, 4e5), 3.0 * iso(c, up, 4e5), 1e-14 * choked);
}

TEST(ServoDistributor, SignClampAndLeakage) {
  const ElectropneumaticParameters p;
  for (double pc = 1.2e5; pc < 6.9e5; pc += 0.5e5) {
    EXPECT_GT(servo_distributor_mass_flow(p, 0.5, pc), 0.0) << pc;   // fills
    EXPECT_LT(servo_distributor_mass_flow(p, -0.5, pc), 0.0) << pc;  // exhausts
    // Closed: only the two leaks, two orders of magnitude below full opening.
    EXPECT_LT(std::abs(servo_distributor_mass_flow(p, 0.0, pc)),
              0.02 * std::abs(servo_distributor_mass_flow(p, 1.0, pc)))
        << pc;
  }
  EXPECT_EQ(servo_distributor_mass_flow(p, 3.0, 4e5), servo_distributor_mass_flow(p, 1.0, 4e5));
  EXPECT_EQ(servo_distributor_mass_flow(p, -3.0, 4e5), servo_distributor_mass_flow(p, -1.0, 4e5));
  // Above the supply the flow reverses even with the supply edge open.
  EXPECT_LT(servo_distributor_mass_flow(p, 1.0, 7.5e5), 0.0);
  const ServoDistributorConductances c = servo_distributor_conductances(p.valve, 0.25);
  EXPECT_DOUBLE_EQ(c.supply, 0.25 * p.valve.sonic_conductance + p.valve.leakage_conductance);
  EXPECT_DOUBLE_EQ(c.exhaust, p.valve.leakage_conductance);
}

// With C ∝ |u| the characteristic is q = φ(p) + ψ(p, sign u) u exactly (paper (41)), with
// ψ_fill = C_max g(P_S, p) and ψ_exhaust = C_max g(p, P_exh); with C ∝ |u|^1.3 it is not.
TEST(ServoDistributor, ExactlyAffineInTheOpeningForExponentOne) {
  const ElectropneumaticParameters p;
  const ElectropneumaticParameters nl = ElectropneumaticParameters::named("seed-004-nonlinear-opening");
  const double full = std::abs(servo_distributor_mass_flow(p, 1.0, p.exhaust_pressure));
  double worst_nonlinear = 0.0;
  for (double pc = 1.1e5; pc < 7e5; pc += 0.37e5) {
    const double q0 = servo_distributor_mass_flow(p, 0.0, pc);
    const double psi_fill = servo_distributor_mass_flow(p, 1.0, pc) - q0;
    const double psi_exhaust = q0 - servo_distributor_mass_flow(p, -1.0, pc);
    EXPECT_NEAR(psi_fill, p.valve.sonic_conductance / p.valve.leakage_conductance *
                              iso6358_edge_mass_flow(p, p.valve.leakage_conductance, p.supply_pressure, pc),
                64 * kEps * full);
    EXPECT_GT(psi_fill, 0.0);
    EXPECT_GT(psi_exhaust, 0.0);
    for (const double u : {0.05, 0.3, 0.77}) {
      EXPECT_NEAR(servo_distributor_mass_flow(p, u, pc), q0 + psi_fill * u, 64 * kEps * full) << pc << " " << u;
      EXPECT_NEAR(servo_distributor_mass_flow(p, -u, pc), q0 - psi_exhaust * u, 64 * kEps * full) << pc << " " << u;
      const double nq0 = servo_distributor_mass_flow(nl, 0.0, pc);
      const double nfill = servo_distributor_mass_flow(nl, 1.0, pc) - nq0;
      worst_nonlinear = std::max(worst_nonlinear, std::abs(servo_distributor_mass_flow(nl, u, pc) - (nq0 + nfill * u)));
    }
  }
  // u^1.3 vs u deviates by up to ≈ 0.1 of the edge flow (at u ≈ 0.4).
  EXPECT_GT(worst_nonlinear, 0.03 * full);
}

TEST(ElectropneumaticParameters, NamedSetsAndValidation) {
  const ElectropneumaticParameters d = ElectropneumaticParameters::named("seed-004");
  EXPECT_NO_THROW(d.validate());
  EXPECT_EQ(d.mass, 17.0);
  EXPECT_EQ(d.area_p, 7.2727e-4);
  EXPECT_EQ(d.valve.opening_exponent, 1.0);
  const ElectropneumaticParameters nl = ElectropneumaticParameters::named("seed-004-nonlinear-opening");
  EXPECT_NO_THROW(nl.validate());
  EXPECT_EQ(nl.valve.opening_exponent, 1.3);
  try {
    (void)ElectropneumaticParameters::named("seed-003");
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("seed-004-nonlinear-opening"), std::string::npos) << e.what();
  }
  // F_ext (39): the atmosphere on the rod cross-section.
  EXPECT_NEAR(d.external_force(), (7.2727e-4 - 4.909e-4) * 1e5, 1e-12);

  ElectropneumaticParameters p;
  p.mass = 0.0;
  expect_invalid(p, "ElectropneumaticParameters.mass");
  p = d;
  p.area_n = -1.0;
  expect_invalid(p, "ElectropneumaticParameters.area_n");
  p = d;
  p.dead_volume_p = std::nan("");
  expect_invalid(p, "ElectropneumaticParameters.dead_volume_p");
  p = d;
  p.polytropic_index = 0.9;
  expect_invalid(p, "ElectropneumaticParameters.polytropic_index");
  p = d;
  p.supply_pressure = 0.9e5;
  expect_invalid(p, "ElectropneumaticParameters.supply_pressure");
  p = d;
  p.static_friction = 10.0;  // < F_C
  expect_invalid(p, "ElectropneumaticParameters.static_friction");
  p = d;
  p.coulomb_friction = -1.0;
  expect_invalid(p, "ElectropneumaticParameters.coulomb_friction");
  p = d;
  p.stribeck_velocity = 0.0;
  expect_invalid(p, "ElectropneumaticParameters.stribeck_velocity");
  p = d;
  p.friction_velocity_band = 0.0;
  expect_invalid(p, "ElectropneumaticParameters.friction_velocity_band");
  p = d;
  p.valve.critical_pressure_ratio = 1.0;
  expect_invalid(p, "ElectropneumaticParameters.valve.critical_pressure_ratio");
  p = d;
  p.valve.opening_exponent = 0.0;
  expect_invalid(p, "ElectropneumaticParameters.valve.opening_exponent");
  p = d;
  p.valve.leakage_conductance = -1e-12;
  expect_invalid(p, "ElectropneumaticParameters.valve.leakage_conductance");
  Iso6358ValveParameters v;
  v.sonic_conductance = 0.0;
  EXPECT_THROW(v.validate(), std::invalid_argument);
}

TEST(ElectropneumaticModel, ChamberVolumesArePositiveOverTheStroke) {
  const ElectropneumaticParameters p;
  EXPECT_NEAR(p.volume_p(-0.5 * p.stroke), p.dead_volume_p, 1e-18);
  EXPECT_NEAR(p.volume_n(0.5 * p.stroke), p.dead_volume_n, 1e-18);
  for (double y = -0.25; y <= 0.25; y += 0.01) {
    EXPECT_GT(p.volume_p(y), 0.0) << y;
    EXPECT_GT(p.volume_n(y), 0.0) << y;
    EXPECT_NEAR(p.volume_p(y) + p.volume_n(y) * p.area_p / p.area_n,
                p.dead_volume_p + p.dead_volume_n * p.area_p / p.area_n + p.area_p * p.stroke, 1e-15);
  }
}

// At rest with balanced pressures and a closed valve only the leakage moves the pressures;
// the piston stays put.
TEST(ElectropneumaticModel, AtRestWithClosedValveOnlyLeakageChangesPressures) {
  const ElectropneumaticParameters p;
  const ElectropneumaticState x = electropneumatic_equilibrium(p, 0.05, 4e5);
  EXPECT_NEAR(electropneumatic_applied_force(p, x), 0.0, 1e-9);
  const double qp = servo_distributor_mass_flow(p, 0.0, x.pressure_p);
  const double qn = servo_distributor_mass_flow(p, 0.0, x.pressure_n);
  const ElectropneumaticState d = electropneumatic_derivative(p, x, qp, qn, 0.0);
  EXPECT_EQ(d.position, 0.0);
  EXPECT_NEAR(d.velocity, 0.0, 1e-9);
  const double krt = p.polytropic_index * p.gas_constant * p.temperature;
  EXPECT_NEAR(d.pressure_p, krt / p.volume_p(x.position) * qp, 1e-12 * std::abs(d.pressure_p));
  EXPECT_NEAR(d.pressure_n, krt / p.volume_n(x.position) * qn, 1e-12 * std::abs(d.pressure_n));
  // Leakage drift: a few hundred Pa/s against ≈ 1e6 Pa/s at full opening.
  const double full = krt / p.volume_p(x.position) * servo_distributor_mass_flow(p, 1.0, x.pressure_p);
  EXPECT_LT(std::abs(d.pressure_p), 0.02 * full);
  EXPECT_GT(std::abs(d.pressure_p), 0.0);
  // With no flow at all nothing moves.
  const ElectropneumaticState z = electropneumatic_derivative(p, x, 0.0, 0.0, 0.0);
  EXPECT_EQ(z.pressure_p, 0.0);
  EXPECT_EQ(z.pressure_n, 0.0);
  EXPECT_THROW((void)electropneumatic_equilibrium(p, 0.3, 4e5), std::invalid_argument);
  EXPECT_THROW((void)electropneumatic_equilibrium(p, 0.0, -1.0), std::invalid_argument);
}

// Closed chambers and a moving piston: polytropic compression ṗ/p = −k V̇/V on both sides,
// and M v̇ = applied − friction.
TEST(ElectropneumaticModel, MovingPistonCompressesPolytropically) {
  const ElectropneumaticParameters p;
  const ElectropneumaticState x{-0.1, 0.3, 3.5e5, 4.2e5};
  const double friction = electropneumatic_dry_friction(p, x.velocity);
  const ElectropneumaticState d = electropneumatic_derivative(p, x, 0.0, 0.0, friction);
  EXPECT_EQ(d.position, x.velocity);
  EXPECT_NEAR(d.velocity * p.mass,
              p.area_p * x.pressure_p - p.area_n * x.pressure_n - p.viscous_friction * x.velocity - friction -
                  p.external_force(),
              1e-9);
  EXPECT_NEAR(d.pressure_p / x.pressure_p, -p.polytropic_index * p.area_p * x.velocity / p.volume_p(x.position),
              1e-12);
  EXPECT_NEAR(d.pressure_n / x.pressure_n, p.polytropic_index * p.area_n * x.velocity / p.volume_n(x.position),
              1e-12);
}

TEST(ElectropneumaticModel, DryFrictionLimits) {
  const ElectropneumaticParameters p;
  EXPECT_EQ(electropneumatic_dry_friction(p, 0.0), 0.0);
  EXPECT_NEAR(electropneumatic_dry_friction(p, 1e-9), p.static_friction, 1e-5);
  EXPECT_NEAR(electropneumatic_dry_friction(p, -1e-9), -p.static_friction, 1e-5);
  EXPECT_NEAR(electropneumatic_dry_friction(p, 0.5), p.coulomb_friction, 1e-12);
  EXPECT_NEAR(electropneumatic_dry_friction(p, -0.5), -p.coulomb_friction, 1e-12);
  // One Stribeck velocity: F_C + (F_S − F_C)/e.
  EXPECT_NEAR(electropneumatic_dry_friction(p, p.stribeck_velocity),
              p.coulomb_friction + (p.static_friction - p.coulomb_friction) / std::exp(1.0), 1e-12);
}

TEST(FlowPolynomial, EvaluatesAscendingCoefficientsInNormalisedPressure) {
  FlowPolynomialModel m;
  m.phi = {1e-5, 2e-5, 0, 0, 0, -1e-6};
  m.psi_fill = {5e-3, -2e-3, 1e-4, 0, 0, 0};
  m.psi_exhaust = {4e-3, 1e-3, 0, 3e-4, 0, 0};
  const double p = 5.5e5, xi = (p - 4e5) / 3e5;
  EXPECT_DOUBLE_EQ(m.normalised_pressure(p), xi);
  EXPECT_NEAR(m.phi_at(p), 1e-5 + 2e-5 * xi - 1e-6 * std::pow(xi, 5), 1e-18);
  EXPECT_NEAR(m.psi_at(p, 1.0), 5e-3 - 2e-3 * xi + 1e-4 * xi * xi, 1e-18);
  EXPECT_NEAR(m.psi_at(p, 0.0), m.psi_at(p, 1.0), 0.0);  // sign 0 selects ψ_fill
  EXPECT_NEAR(m.psi_at(p, -0.2), 4e-3 + 1e-3 * xi + 3e-4 * xi * xi * xi, 1e-18);
  EXPECT_NEAR(m.mass_flow(0.4, p), m.phi_at(p) + 0.4 * m.psi_at(p, 1.0), 1e-18);
  EXPECT_NEAR(m.mass_flow(-0.4, p), m.phi_at(p) - 0.4 * m.psi_at(p, -1.0), 1e-18);
}

// The spec's sizing: the ±0.125 m, 0.5 Hz sine at mid pressure needs a fraction (about a third
// on the exhausting side) of full-opening flow, so the valve neither saturates nor is oversized.
TEST(ElectropneumaticModel, ValveSizingForTheReferenceSine) {
  const ElectropneumaticParameters p;
  const double v_max = 0.125 * 2.0 * M_PI * 0.5;
  const double p_mid = 4e5, rt = p.gas_constant * p.temperature;
  // Flow that keeps the pressure constant while the piston moves at v_max: S p v / (r T).
  const double need_p = p.area_p * p_mid * v_max / rt, need_n = p.area_n * p_mid * v_max / rt;
  const double fill = servo_distributor_mass_flow(p, 1.0, p_mid);
  const double exhaust = -servo_distributor_mass_flow(p, -1.0, p_mid);
  const double worst = std::max({need_p / fill, need_p / exhaust, need_n / fill, need_n / exhaust});
  EXPECT_GT(worst, 0.2);
  EXPECT_LT(worst, 0.45);
  EXPECT_NEAR(need_p / exhaust, 0.29, 0.02);
}

}  // namespace
}  // namespace smc::models

// Input–output linearisation (42)-(51): the Lie derivatives reproduce the control model's
// jerk and ṗ_P computed through the dynamics (36)-(40) (friction 0, flows from the
// polynomial model), and the diffeomorphism (45) inverts exactly.
TEST(ElectropneumaticControlModel, LieDerivativesReproduceTheJerkAndThePressureRate) {
  const smc::models::ElectropneumaticParameters p;
  smc::models::FlowPolynomialModel flow;
  flow.phi = {1e-5, -2e-5, 0.0, 3e-6, 0.0, 0.0};
  flow.psi_fill = {6e-3, -2e-3, -5e-4, 1e-4, 0.0, -2e-5};
  flow.psi_exhaust = {3e-3, 2.5e-3, 0.0, 1e-4, 1e-5, 0.0};
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> y(-0.2, 0.2), v(-0.5, 0.5), pr(1.5e5, 6e5), u(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    smc::models::ElectropneumaticState x;
    x.position = y(rng);
    x.velocity = v(rng);
    x.pressure_p = pr(rng);
    x.pressure_n = pr(rng);
    const double up = u(rng), un = u(rng);
    const auto dx = smc::models::electropneumatic_derivative(p, x, flow.mass_flow(up, x.pressure_p),
                                                             flow.mass_flow(un, x.pressure_n), 0.0);
    // y''' = d/dt a = (S_P ṗ_P − S_N ṗ_N − b_v v̇)/M along the model.
    const double jerk = (p.area_p * dx.pressure_p - p.area_n * dx.pressure_n - p.viscous_friction * dx.velocity) / p.mass;
    const auto l = smc::models::pneumatic_lie_derivatives(p, flow, x, up, un);
    EXPECT_NEAR(l.lf3_h1 + l.lg1_lf2_h1 * up + l.lg2_lf2_h1 * un, jerk, 1e-9 * (1.0 + std::abs(jerk)));
    EXPECT_NEAR(l.lf_h2 + l.lg1_h2 * up + l.lg2_h2 * un, dx.pressure_p, 1e-9 * (1.0 + std::abs(dx.pressure_p)));
    EXPECT_GT(l.lg1_lf2_h1, 0.0);
    EXPECT_LT(l.lg2_lf2_h1, 0.0);
    EXPECT_GT(l.determinant(), 0.0);
    const auto z = smc::models::linearising_coordinates(p, x);
    EXPECT_NEAR(z.acceleration, dx.velocity, 1e-12 * (1.0 + std::abs(dx.velocity)));
    const auto back = smc::models::state_from_linearising_coordinates(p, z);
    EXPECT_NEAR(back.pressure_n, x.pressure_n, 1e-9 * x.pressure_n);
  }
}
