// The electropneumatic recipe (seed 004): surfaces from poles, disturbance bounds and switching
// gains, the identification certificate, the reproduction of the paper's comparison on our
// model (chattering, position and pressure errors, the nonlinear-opening robustness variant),
// adapted parameters inside their projection bounds, the Lyapunov check, and refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "smc/models/electropneumatic/control_model.hpp"
#include "smc/synth/recipes/electropneumatic.hpp"

namespace smc::synth::recipes {
namespace {

PneumaticScenarioSpec sine(const std::string& name, double duration) {
  PneumaticScenarioSpec sc;
  sc.name = name;
  sc.duration = duration;
  sc.settle_time = duration / 2.0;
  sc.target.amplitude = 0.125;
  sc.target.frequency = 0.5;
  sc.target.pressure = 3e5;
  return sc;
}

PneumaticDesignSpec base_spec() {
  PneumaticDesignSpec s;
  s.path = "test.toml";
  s.design_sha256 = std::string(64, '0');
  s.name = "test";
  s.eta1 = 70.0;
  s.eta2 = 2e4;
  s.scenarios.push_back(sine("sine", 20.0));
  return s;
}

const emit::CertificateRecord* certificate(const RecipeOutcome& o, const std::string& prefix) {
  for (const auto& c : o.gains.certificates) {
    if (c.name.rfind(prefix, 0) == 0) return &c;
  }
  return nullptr;
}

double metric(const emit::Scenario& s, const std::string& name) {
  for (const auto& m : s.metrics) {
    if (m.name == name) return m.value;
  }
  ADD_FAILURE() << "no metric " << name << " in scenario " << s.name;
  return std::nan("");
}

const emit::Scenario& scenario(const RecipeOutcome& o, const std::string& name) {
  for (const auto& s : o.report.scenarios) {
    if (s.name == name) return s;
  }
  throw std::invalid_argument("no scenario " + name);
}

TEST(PneumaticSynthesis, SurfaceFromPolesAndTheIdentifiedFlowModelInTheGains) {
  auto s = base_spec();
  s.poles = {-10.0, -30.0};
  s.c1_range = {100.0, 2500.0};
  const RecipeOutcome o = choose_electropneumatic_gains(s);
  const auto g = electropneumatic_gains(o.gains);
  EXPECT_DOUBLE_EQ(g.c1, 300.0);
  EXPECT_DOUBLE_EQ(g.c2, 40.0);
  // The flow model is the fit's, identical for both servo-distributors, ψ > 0 mid-band.
  const FlowFitResult fit = fit_flow_model(electropneumatic_parameters(s), s.fit, s.fit_tolerance);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(g.flow_p.psi_fill[i], fit.model.psi_fill[static_cast<std::size_t>(i)]);
    EXPECT_EQ(g.flow_n.psi_exhaust[i], fit.model.psi_exhaust[static_cast<std::size_t>(i)]);
  }
  const auto* id = certificate(o, "flow model identified");
  ASSERT_NE(id, nullptr);
  EXPECT_TRUE(id->holds);
  EXPECT_LE(fit.max_relative_error_operating, 0.1);
  const auto* inv = certificate(o, "G(x) invertible along the envelope");
  ASSERT_NE(inv, nullptr);
  EXPECT_TRUE(inv->holds);
  // Every gain survives the gain-set round trip through the C struct's field order.
  const auto back = electropneumatic_gains(o.gains);
  EXPECT_EQ(back.gamma_c1, s.gamma_c1);
  EXPECT_EQ(back.u_max, s.u_max);
  EXPECT_EQ(runtime::validate(back), runtime::ElectropneumaticSmcStatus::ok);
}

// The runtime's copy of (48)-(51) agrees with the model's Lie derivatives for the emitted gains.
TEST(PneumaticSynthesis, RuntimeDecouplingMatrixEqualsTheModelsLieDerivatives) {
  const auto s = base_spec();
  const auto g = electropneumatic_gains(choose_electropneumatic_gains(s).gains);
  const models::ElectropneumaticParameters p = electropneumatic_parameters(s);
  const FlowFitResult fit = fit_flow_model(p, s.fit, s.fit_tolerance);
  runtime::ElectropneumaticSmc c;
  ASSERT_EQ(c.setup(g), runtime::ElectropneumaticSmcStatus::ok);
  for (double y : {-0.2, 0.0, 0.15}) {
    for (double sign : {-1.0, 1.0}) {
      models::ElectropneumaticState x;
      x.position = y;
      x.velocity = 0.1;
      x.pressure_p = 3e5;
      x.pressure_n = 4.2e5;
      const auto l = models::pneumatic_lie_derivatives(p, fit.model, x, sign, -sign);
      const auto G = c.decoupling({x.position, x.velocity, x.pressure_p, x.pressure_n}, sign, -sign);
      EXPECT_NEAR(G.g11, l.lg1_lf2_h1, 1e-12 * std::abs(l.lg1_lf2_h1));
      EXPECT_NEAR(G.g12, l.lg2_lf2_h1, 1e-12 * std::abs(l.lg2_lf2_h1));
      EXPECT_NEAR(G.g21, l.lg1_h2, 1e-12 * std::abs(l.lg1_h2));
      EXPECT_NEAR(G.determinant(), l.determinant(), 1e-12 * std::abs(l.determinant()));
    }
  }
}

TEST(PneumaticSynthesis, SwitchingGainsFromTheDisturbanceBounds) {
  auto s = base_spec();
  s.law = runtime::PneumaticLaw::classic_smc;
  s.eta1.reset();
  s.eta2.reset();
  const models::ElectropneumaticParameters p = electropneumatic_parameters(s);
  const RecipeOutcome o = choose_electropneumatic_gains(s);
  const auto g = electropneumatic_gains(o.gains);
  // D1 ≥ c2 F_S / M (the controller's acceleration has no dry friction): η1 = 1.2 D1.
  EXPECT_GE(g.eta1, 1.2 * 40.0 * p.static_friction / p.mass);
  EXPECT_LT(g.eta1, 1.2 * (40.0 * p.static_friction / p.mass + 20.0));
  EXPECT_GT(g.eta2, 0.0);
  const auto* reach = certificate(o, "reaching condition");
  ASSERT_NE(reach, nullptr);
  EXPECT_TRUE(reach->holds);
  EXPECT_NEAR(reach->margin, 1.0 - 1.0 / 1.2, 1e-9);
  // A given η1 below the friction term is refused.
  s.eta1 = 30.0;
  const RecipeOutcome refused = choose_electropneumatic_gains(s);
  EXPECT_FALSE(certificate(refused, "reaching condition")->holds);
  EXPECT_FALSE(refused.pass);
}

// The paper's comparison on our model (spec "What to reproduce"): the ASMC's chattering index
// ≥ 10× lower, its position error at or below the SMC's once ĉ11 has grown, pressure error
// ≤ 100 mbar for both; adapted parameters inside their bounds; (24) non-increasing up to the
// disturbance term.
TEST(PneumaticReproduction, AdaptiveSmcChattersFarLessAndTracksAtLeastAsWell) {
  const RecipeOutcome o = design_electropneumatic(base_spec());
  ASSERT_TRUE(o.pass) << o.summary();
  const emit::Scenario& s = scenario(o, "sine");
  EXPECT_GE(metric(s, "chattering_ratio"), 10.0);
  EXPECT_LE(metric(s, "position_error_ratio"), 1.0);
  EXPECT_GT(metric(s, "c1"), 1500.0) << "the position error improves through the growth of c1";
  EXPECT_LE(metric(s, "max_pressure_error"), 1e4);
  EXPECT_LE(metric(s, "baseline_max_pressure_error"), 1e4);
  // The classic SMC's error is set by friction: ≈ F_C/(M c1) = 2.65 mm.
  EXPECT_GT(metric(s, "baseline_max_position_error"), 1.5e-3);
  EXPECT_LT(metric(s, "baseline_max_position_error"), 5e-3);
  EXPECT_LE(metric(s, "projection_excess"), 1e-9);
  EXPECT_EQ(metric(s, "singular_samples"), 0.0);
  EXPECT_GT(metric(s, "min_det_g"), 0.0);
  EXPECT_LE(metric(s, "lyapunov_excess"), 0.05);
  EXPECT_LE(metric(s, "kp1"), 300.0 + 1e-9);
  EXPECT_FALSE(o.report.comparisons.empty());
}

TEST(PneumaticReproduction, NonlinearOpeningBreaksTheClassicPressureLoopButNotTheAdaptiveOne) {
  auto spec = base_spec();
  spec.scenarios.front().parameter_set = "seed-004-nonlinear-opening";
  const RecipeOutcome o = design_electropneumatic(spec);
  const emit::Scenario& s = scenario(o, "sine");
  EXPECT_LE(metric(s, "max_pressure_error"), 1e4) << "the ASMC's pressure loop holds";
  EXPECT_GT(metric(s, "baseline_max_pressure_error"), 1e4) << "the classic SMC's pressure loop fails";
  EXPECT_GE(metric(s, "chattering_ratio"), 10.0);
}

TEST(PneumaticRefusals, LooseFitTightToleranceAndOpeningsBeyondTheValve) {
  {
    auto s = base_spec();
    s.fit_tolerance = 1e-4;
    const RecipeOutcome o = choose_electropneumatic_gains(s);
    EXPECT_FALSE(certificate(o, "flow model identified")->holds);
    EXPECT_FALSE(o.pass);
  }
  {
    auto s = base_spec();
    s.scenarios.front().target.frequency = 3.0;  // 0.125 m at 3 Hz needs more than full opening
    const RecipeOutcome o = choose_electropneumatic_gains(s);
    EXPECT_FALSE(certificate(o, "feed-forward openings")->holds);
    EXPECT_FALSE(o.pass);
  }
  {
    auto s = base_spec();
    s.scenarios.front().target.pressure = 6.6e5;  // p_N would have to exceed the supply
    const RecipeOutcome o = choose_electropneumatic_gains(s);
    EXPECT_FALSE(certificate(o, "G(x) invertible")->holds);
  }
}

TEST(PneumaticVerify, TheDesignedGainSetReverifiesAndAChangedOneIsRefused) {
  auto spec = base_spec();
  spec.scenarios.front().duration = 8.0;
  spec.scenarios.front().settle_time = 4.0;
  spec.requirements = {{"max_pressure_error", verify::Comparison::at_most, 1e4}};
  const RecipeOutcome o = design_electropneumatic(spec);
  ASSERT_TRUE(o.pass) << o.summary();
  EXPECT_TRUE(verify_electropneumatic(spec, o.gains).pass);
  emit::GainSet changed = o.gains;
  for (auto& v : changed.gains) {
    if (v.name == "c1") v.value = 500.0;
  }
  const RecipeOutcome r = verify_electropneumatic(spec, changed);
  EXPECT_FALSE(r.pass);
  emit::GainSet other = o.gains;
  other.controller = "ismc_backstepping";
  EXPECT_THROW(verify_electropneumatic(spec, other), std::invalid_argument);
}

}  // namespace
}  // namespace smc::synth::recipes
