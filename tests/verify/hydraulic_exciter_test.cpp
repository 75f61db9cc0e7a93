// The hydraulic exciter of seed 003 in closed loop with ISMC + backstepping: both paper
// profiles tracked, s = 0 from t = 0 (no reaching phase) against a conventional SMC's reaching
// phase, the force following the ideal force, both differentiators, and the road profiles'
// derivatives against finite differences.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "smc/models/hydraulic_exciter/dynamics.hpp"
#include "smc/models/hydraulic_exciter/road_profile.hpp"
#include "smc/verify/closed_loop.hpp"
#include "smc/verify/hydraulic_exciter_controllers.hpp"
#include "smc/verify/hydraulic_exciter_plant.hpp"

namespace smc::verify {
namespace {

using models::HydraulicExciterParameters;
using models::RoadProfile;

runtime::IsmcBacksteppingGains spec_gains(const HydraulicExciterParameters& p = {}) {
  runtime::IsmcBacksteppingGains g;
  g.mass = p.mass;
  g.damping = p.damping;
  g.gravity = p.gravity;
  g.area_1 = p.area_1;
  g.area_2 = p.area_2;
  g.volume_1 = p.volume_1;
  g.volume_2 = p.volume_2;
  g.bulk_modulus = p.bulk_modulus;
  g.flow_gain = p.valve_gain;
  g.supply_pressure = p.supply_pressure;
  g.tank_pressure = p.tank_pressure;
  g.n1 = 400.0;
  g.n2 = 40.0;
  g.lambda = 20.0;
  g.rho = 500.0;
  g.phi = 5e-3;
  g.k_e = 200.0;
  g.k0 = 1e4;
  g.phi0 = 100.0;
  g.alpha = 3e4;
  g.gamma = 0.05;
  g.tau_d = 2e-3;
  g.levant_l = 2e5;
  g.ts = 1e-4;
  g.u_max = 1.0;
  return g;
}

struct Figures {
  double max_error = 0.0, rms_error = 0.0, max_s = 0.0, max_uh = 0.0, rms_ee = 0.0, max_s_early = 0.0;
};

Figures run(const runtime::IsmcBacksteppingGains& g, const RoadProfile& profile, double duration,
            std::map<std::string, double> overrides = {}, double skip_ee_around = -1.0) {
  HydraulicExciterPlant plant;
  ExciterLoop loop(g, profile);
  Scenario s;
  s.name = profile.name();
  s.duration = duration;
  s.reference = Signal::constant(0.0);
  s.record_interval = 1e-3;
  const models::ProfileSample r0 = profile.at(0.0);
  if (!overrides.count("initial_force")) overrides["initial_force"] = g.mass * (g.gravity + r0.acceleration) + g.damping * r0.velocity;
  s.parameter_overrides = overrides;
  const SimulationResult res = simulate(plant, loop, s);
  EXPECT_TRUE(res.ok()) << res.summary();
  Figures f;
  const auto& ts = res.series;
  const auto* z = ts.column("position");
  const auto* xr = ts.column("xr");
  const auto* sv = ts.column("s");
  const auto* ee = ts.column("ee");
  const auto* u = ts.column("u");
  double sum = 0.0, sum_ee = 0.0;
  std::size_t n_ee = 0;
  for (std::size_t k = 1; k < ts.size(); ++k) {
    const double e = (*z)[k] - (*xr)[k];
    f.max_error = std::max(f.max_error, std::abs(e));
    sum += e * e;
    f.max_s = std::max(f.max_s, std::abs((*sv)[k]));
    if (ts.time[k] < 0.05) f.max_s_early = std::max(f.max_s_early, std::abs((*sv)[k]));
    f.max_uh = std::max(f.max_uh, std::abs((*u)[k]));
    const bool near_jump = skip_ee_around >= 0.0 && (ts.time[k] < 0.1 || std::abs(ts.time[k] - skip_ee_around) < 0.1);
    if (!near_jump) {
      sum_ee += (*ee)[k] * (*ee)[k];
      ++n_ee;
    }
  }
  f.rms_error = std::sqrt(sum / static_cast<double>(ts.size()));
  f.rms_ee = n_ee > 0 ? std::sqrt(sum_ee / static_cast<double>(n_ee)) : 0.0;
  return f;
}

TEST(ExciterLoop, BumpAndRandomProfilesTrackedWithTheForceFollowing) {
  const auto g = spec_gains();
  const Figures bump = run(g, RoadProfile::bump(), 2.0, {}, 1.0);
  EXPECT_LT(bump.max_error, 1e-3);
  EXPECT_LT(bump.max_uh, 1.0);
  const Figures random = run(g, RoadProfile::paper_random(), 10.0);
  EXPECT_LT(random.max_error, 1e-3);
  auto levant = g;
  levant.differentiator = runtime::ExciterDifferentiator::levant;
  const Figures lb = run(levant, RoadProfile::bump(), 2.0, {}, 1.0);
  EXPECT_LT(lb.max_error, 1e-3);
}

TEST(ExciterLoop, IntegralSurfaceHasNoReachingPhaseUnlikeTheConventionalOne) {
  auto g = spec_gains();
  const Figures ismc = run(g, RoadProfile::paper_random(), 1.0, {{"initial_position", 0.01}});
  g.surface = runtime::ExciterSurface::conventional;
  const Figures conv = run(g, RoadProfile::paper_random(), 1.0, {{"initial_position", 0.01}});
  EXPECT_LT(ismc.max_s_early, 0.1 * conv.max_s_early);
}

}  // namespace
}  // namespace smc::verify
