// The hydraulic exciter of seed 003: the control model's a3, a4 against the evaluation model's
// own force rate, a4 > 0 on both sides, the preload, the orifice gain, the parameter sets, and
// the road profiles' derivatives and ISO 8608 spectrum.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "smc/models/hydraulic_exciter/dynamics.hpp"
#include "smc/models/hydraulic_exciter/road_profile.hpp"

namespace smc::models {
namespace {

// Ḟ_h = A1 Ṗ1 − A2 Ṗ2 of the evaluation model equals −a3 ż + a4(sign uh) uh of (9) when the
// valve is ideal and there is no leakage — for both flow laws, both spool directions and an
// asymmetric cylinder.
TEST(ExciterModel, ControlModelMatchesTheForceRateOfTheEvaluationModel) {
  for (const ValveFlowLaw law : {ValveFlowLaw::paper_linear, ValveFlowLaw::orifice}) {
    HydraulicExciterParameters p;
    p.flow_law = law;
    p.valve_lag = 0.0;
    p.internal_leakage = 0.0;
    p.area_2 = 0.8 * p.area_1;
    for (const double uh : {0.3, -0.2}) {
      const ExciterState x{0.05, 0.2, 6.1e6, 3.3e6, 0.0};
      const ExciterState r = exciter_derivative(p, x, uh, 0.0);
      const double force_rate = p.area_1 * r.pressure_1 - p.area_2 * r.pressure_2;
      const ExciterForceGains g = exciter_force_gains(p, x.position, x.pressure_1, x.pressure_2, uh);
      EXPECT_NEAR(force_rate, -g.a3 * x.velocity + g.a4 * uh, 1e-9 * std::abs(force_rate)) << to_string(law) << " uh " << uh;
      EXPECT_GT(g.a4, 0.0);
      // The mass equation (1).
      EXPECT_NEAR(r.velocity, (exciter_force(p, x.pressure_1, x.pressure_2) - p.mass * p.gravity - p.damping * x.velocity) / p.mass,
                  1e-12);
    }
  }
}

TEST(ExciterModel, PreloadOrificeGainAndParameterSets) {
  HydraulicExciterParameters p;
  p.area_2 = 0.7 * p.area_1;
  const ExciterPreload pre = exciter_preload(p, 3990.0);
  EXPECT_NEAR(p.area_1 * pre.pressure_1 - p.area_2 * pre.pressure_2, 3990.0, 1e-6);
  EXPECT_NEAR(pre.pressure_1 + pre.pressure_2, p.supply_pressure, 1e-6);
  // The orifice law carries the linear law's flow at ΔP = Ps/2 (the spec's kv_o ≈ 2.3e-6).
  const HydraulicExciterParameters q;
  EXPECT_NEAR(q.orifice_gain() * std::sqrt(q.supply_pressure / 2.0), q.valve_gain * q.supply_pressure / 2.0, 1e-15);
  EXPECT_NEAR(q.orifice_gain(), 2.27e-6, 0.01e-6);
  EXPECT_NEAR(HydraulicExciterParameters::named("seed-003-printed-volume").volume_1, 0.01311, 1e-12);
  // The printed volume gives the implausible 5.7 Hz of the spec; the default 36 Hz.
  EXPECT_NEAR(HydraulicExciterParameters::named("seed-003-printed-volume").hydraulic_frequency() / (2 * M_PI), 5.7, 0.1);
  EXPECT_EQ(HydraulicExciterParameters::named("seed-003-orifice").flow_law, ValveFlowLaw::orifice);
  EXPECT_THROW(HydraulicExciterParameters::named("seed-004"), std::invalid_argument);
  HydraulicExciterParameters bad;
  bad.supply_pressure = -1.0;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

/// Central differences of each derivative against the next one.
void expect_consistent_derivatives(const RoadProfile& r, double t0, double t1) {
  const double h = 1e-5;
  for (double t = t0; t < t1; t += (t1 - t0) / 37.0) {
    const ProfileSample a = r.at(t - h), b = r.at(t + h), c = r.at(t);
    const double d[4] = {(b.position - a.position) / (2 * h), (b.velocity - a.velocity) / (2 * h),
                         (b.acceleration - a.acceleration) / (2 * h), (b.jerk - a.jerk) / (2 * h)};
    const double e[4] = {c.velocity, c.acceleration, c.jerk, c.snap};
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(d[k], e[k], 1e-5 * (1.0 + std::abs(e[k]))) << r.name() << " t " << t << " order " << k + 1;
  }
}

TEST(RoadProfiles, DerivativesAreConsistent) {
  expect_consistent_derivatives(RoadProfile::bump(), 0.01, 0.99);
  expect_consistent_derivatives(RoadProfile::paper_random(), 0.0, 10.0);
  expect_consistent_derivatives(RoadProfile::iso8608('B', 20.0, 3), 0.2, 3.0);  // through the fade-in
  const RoadProfile bump = RoadProfile::bump();
  EXPECT_NEAR(bump.at(0.5).position, 0.2, 1e-12);
  EXPECT_EQ(bump.at(1.5).position, 0.0);
  EXPECT_NEAR(bump.at(0.0).acceleration, 0.1 * 4 * M_PI * M_PI, 1e-12);  // the jump at t = 0
  EXPECT_EQ(RoadProfile::iso8608('B', 20.0, 3).at(0.0).position, 0.0);  // starts at rest
}

// ISO 8608: the variance of the realised road equals the integral of Gd(n) over the band.
TEST(RoadProfiles, Iso8608VarianceMatchesTheClassSpectrum) {
  const double v = 20.0, f0 = 0.5, f1 = 10.0;
  for (const char cls : {'A', 'C'}) {
    const RoadProfile r = RoadProfile::iso8608(cls, v, 11, f0, f1, 200, 1.0);
    double sum = 0.0;
    int n = 0;
    for (double t = 1.0; t < 101.0; t += 0.01, ++n) sum += r.at(t).position * r.at(t).position;
    const double gd0 = 16e-6 * std::pow(4.0, cls - 'A');
    // ∫ Gd0 (n0/n)² dn over [f0/V, f1/V], n0 = 0.1.
    const double expected = gd0 * 0.01 * (v / f0 - v / f1);
    EXPECT_NEAR(sum / n, expected, 0.1 * expected) << cls;
  }
  EXPECT_THROW(RoadProfile::iso8608('Z', 20.0, 1), std::invalid_argument);
  EXPECT_THROW(RoadProfile::iso8608('B', -1.0, 1), std::invalid_argument);
}

}  // namespace
}  // namespace smc::models
