// The hydraulic-exciter recipe's synthesis (seed 003): n1, n2 from poles and from the LQ weight
// (closed form of the double integrator's CARE), ρ from the box (closed form without model
// uncertainty), K0 and the certificates that refuse a slow valve and a too-thin layer.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "smc/synth/recipes/hydraulic_exciter.hpp"

namespace smc::synth::recipes {
namespace {

ExciterDesignSpec base_spec() {
  ExciterDesignSpec s;
  s.path = "test.toml";
  s.design_sha256 = std::string(64, '0');
  s.name = "test";
  s.poles = std::make_pair(-20.0, -20.0);
  s.phi = 0.015;
  s.phi0 = 800.0;
  ExciterScenarioSpec sc;
  sc.name = "bump";
  sc.profile = "bump";
  sc.duration = 2.0;
  s.scenarios.push_back(sc);
  return s;
}

const emit::CertificateRecord* certificate(const RecipeOutcome& o, const std::string& prefix) {
  for (const auto& c : o.gains.certificates) {
    if (c.name.rfind(prefix, 0) == 0) return &c;
  }
  return nullptr;
}

TEST(ExciterSurface, PolesAndLqWeightGiveTheExpectedGains) {
  auto s = base_spec();
  auto g = hydraulic_exciter_gains(choose_hydraulic_exciter_gains(s).gains);
  EXPECT_DOUBLE_EQ(g.n1, 400.0);
  EXPECT_DOUBLE_EQ(g.n2, 40.0);
  EXPECT_DOUBLE_EQ(g.lambda, 20.0);
  // LQ of ë = v with q1 e² + q2 ė² + r v²: n1 = √(q1/r), n2 = √(q2/r + 2 n1).
  s.poles.reset();
  s.lq_weights = std::make_pair(1.6e5, 800.0);
  s.lq_r = 1.0;
  g = hydraulic_exciter_gains(choose_hydraulic_exciter_gains(s).gains);
  EXPECT_NEAR(g.n1, 400.0, 1e-6);
  EXPECT_NEAR(g.n2, std::sqrt(800.0 + 800.0), 1e-6);
}

TEST(ExciterSwitchingGains, ClosedFormWithoutModelUncertaintyAndGrowthWithTheBox) {
  auto s = base_spec();
  s.disturbance_bound = 300.0;
  const auto o = choose_hydraulic_exciter_gains(s);
  const auto g = hydraulic_exciter_gains(o.gains);
  // κ = 1, Δa2 = 0: ρ_min = D + φ0, ρ = margin × ρ_min.
  EXPECT_NEAR(g.rho, 1.2 * (300.0 + 800.0), 1e-9);
  EXPECT_TRUE(o.pass) << o.summary();
  s.mass_uncertainty = s.damping_uncertainty = s.bulk_modulus_uncertainty = s.area_uncertainty = 0.1;
  const auto boxed = choose_hydraulic_exciter_gains(s);
  const auto gb = hydraulic_exciter_gains(boxed.gains);
  EXPECT_GT(gb.rho, g.rho);
  EXPECT_GT(gb.k0, 100.0 * g.k0) << "the box's a3 |x2| mismatch dominates K0";
  const auto* k0 = certificate(boxed, "backstepping gain covers");
  ASSERT_NE(k0, nullptr);
  EXPECT_TRUE(k0->holds);
  // A given ρ below the need is refused.
  s.rho = 0.5 * gb.rho;
  const auto low = choose_hydraulic_exciter_gains(s);
  const auto* rho = certificate(low, "switching gain covers");
  ASSERT_NE(rho, nullptr);
  EXPECT_FALSE(rho->holds);
}

TEST(ExciterChecks, SlowValveThinLayerAndAnInfeasibleBoxAreRefused) {
  auto s = base_spec();
  s.plant_overrides["valve_lag"] = 3e-3;
  const auto slow = choose_hydraulic_exciter_gains(s);
  const auto* lag = certificate(slow, "valve lag negligible");
  ASSERT_NE(lag, nullptr);
  EXPECT_FALSE(lag->holds);
  s = base_spec();
  s.phi = 1e-4;
  const auto thin = choose_hydraulic_exciter_gains(s);
  EXPECT_FALSE(thin.pass);
  const auto* band = certificate(thin, "sliding-layer loop slower");
  ASSERT_NE(band, nullptr);
  EXPECT_FALSE(band->holds);
  s = base_spec();
  s.area_uncertainty = 0.45;
  s.mass_uncertainty = 0.45;  // κ up to 1.45/0.55: |κ − 1| ≥ 1, no ρ exists
  const auto wide = choose_hydraulic_exciter_gains(s);
  const auto* box = certificate(wide, "switching gain covers");
  ASSERT_NE(box, nullptr);
  EXPECT_FALSE(box->holds);
  EXPECT_NE(box->detail.find("NO rho"), std::string::npos) << box->detail;
}

}  // namespace
}  // namespace smc::synth::recipes
