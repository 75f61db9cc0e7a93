// Pieces of the EHA recipe (synth/recipes/eha.hpp): the Σ estimate's parts against their
// formulas and scaling, the input-gain range of a box against the analytic A Dp βe / M
// scaling, the paper's full box needing β > √3, and gain tuning within the certificates.
#include <gtest/gtest.h>

#include "test_files.hpp"

#include <cmath>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include "../../synth/src/recipes/eha_internal.hpp"
#include "smc/models/eha/continuous_model.hpp"
#include "smc/synth/recipes/eha.hpp"
#include "smc/synth/tune/tuner.hpp"

namespace {

using smc::synth::recipes::EhaDesignSpec;

EhaDesignSpec base_spec(double ts) {
  EhaDesignSpec s;
  s.sample_period = ts;
  s.max_velocity = 0.05;
  s.max_acceleration = 5.0;
  return s;
}

TEST(EhaSigma, PartsFollowTheirFormulasAndScaleWithTs) {
  EhaDesignSpec s = base_spec(1e-3);
  s.uncertainty.set.disturbance_bound = Eigen::Vector3d(0.1, 1.0, 10.0);
  const double c1 = 1016.1, c2 = 324.5;
  const auto e = smc::synth::recipes::estimate_eha_sigma(s, c1, c2);
  EXPECT_NEAR(e.disturbance, 1e-3 * (c1 * 0.1 + c2 * 1.0 + 10.0), 1e-12);
  const smc::models::EhaParameters p = smc::synth::recipes::eha_plant_parameters(s);
  EXPECT_NEAR(e.coulomb_jump,
              2e-3 * p.bulk_modulus * p.leakage_coefficient * p.friction.coulomb_level / (p.mass * p.initial_volume), 1e-15);
  EXPECT_EQ(e.drift, 0.0) << "no box: the nominal drift is exact";
  EXPECT_GT(e.discretization, 0.0);
  // The forward-difference error is second order in Ts.
  const auto e2 = smc::synth::recipes::estimate_eha_sigma(base_spec(5e-4), c1, c2);
  EXPECT_NEAR(e2.discretization / e.discretization, 0.25, 0.02);
  // A box on the friction coefficients adds drift uncertainty, growing with the box.
  EhaDesignSpec b = s;
  b.uncertainty.set.relative_bounds.quadratic_friction = 0.1;
  b.uncertainty.set.relative_bounds.coulomb_friction = 0.1;
  const double d1 = smc::synth::recipes::estimate_eha_sigma(b, c1, c2).drift;
  b.uncertainty.set.relative_bounds.quadratic_friction = 0.2;
  b.uncertainty.set.relative_bounds.coulomb_friction = 0.2;
  const double d2 = smc::synth::recipes::estimate_eha_sigma(b, c1, c2).drift;
  EXPECT_GT(d1, 0.0);
  EXPECT_NEAR(d2 / d1, 2.0, 1e-6) << "the friction terms are linear in a1, a3";
}

TEST(EhaInputGain, BoxRangeFollowsTheInputGainScalingAndThePapersBoxNeedsBetaAboveSqrt3) {
  EhaDesignSpec s = base_spec(1e-4);
  const double c1 = 16181.0, c2 = 1618.0;
  const auto nominal = smc::synth::recipes::detail::input_gain_range(s, c1, c2);
  EXPECT_NEAR(nominal.min, nominal.max, 1e-15);
  EXPECT_NEAR(nominal.nominal_ratio, 1.0, 0.01) << "at 0.1 ms the one-sample gain is close to g";
  auto& r = s.uncertainty.set.relative_bounds;
  r.mass = r.piston_area = r.pump_displacement = r.bulk_modulus = 0.2;
  const auto paper = smc::synth::recipes::detail::input_gain_range(s, c1, c2);
  // Against the models layer's analytic range of b3 ∝ A Dp βe / M (uncertainty.hpp).
  const Eigen::Vector2d analytic = s.uncertainty.set.input_gain_ratio_range();
  EXPECT_NEAR(paper.max / nominal.nominal_ratio, analytic(1), 0.02 * analytic(1));
  EXPECT_NEAR(paper.min / nominal.nominal_ratio, analytic(0), 0.02 * analytic(0));
  EXPECT_NEAR(analytic(1), 1.2 * 1.2 * 1.2 / 0.8, 1e-12);
  EXPECT_GT(paper.covering_beta, std::sqrt(3.0)) << "no admissible beta covers the paper's box";
  EXPECT_EQ(smc::synth::recipes::detail::box_vertices(smc::synth::recipes::eha_plant_parameters(s), s.uncertainty).size(),
            16U);
}

}  // namespace

// Gain tuning ([tuning], recipes/tuning.hpp): the tuned surface weights and reaching margin
// improve the objective over the design file's while every certificate still holds, the
// search is deterministic, the layer-invariance certificate refuses every shrunk layer, and a
// bad [tuning] table is refused naming the problem.
namespace {

namespace recipes = smc::synth::recipes;
namespace tune = smc::synth::tune;

const std::string kExamples = std::string(SMCSYNTH_TEST_DATA_DIR) + "/../../examples/";

using smc_test::text_of;
using smc_test::write;

const std::string kHead =
    "\n[tuning]\nscenario = \"case-I-step-P1\"\nobjective = { settling_time = 1.0, rms_error = 1000.0 }\n"
    "global_evaluations = 20\nlocal_evaluations = 15\n";

TEST(EhaTuning, SurfaceWeightsImproveOnTheDesignFileWithEveryCertificateHoldingAndAreDeterministic) {
  const std::string text = text_of(kExamples + "eha.toml") + kHead +
                           "[[tuning.gain]]\nname = \"surface.Q11\"\nlow = 5e6\nhigh = 5e9\n"
                           "[[tuning.gain]]\nname = \"surface.Q22\"\nlow = 1e3\nhigh = 1e6\n"
                           "[[tuning.gain]]\nname = \"controller.epsilon\"\nlow = 0.01\nhigh = 1.0\n";
  const auto spec = recipes::read_eha_design(write("eha_tune.toml", text));
  ASSERT_TRUE(spec.tuning.present);
  EXPECT_EQ(spec.tuning.gains[0].initial, spec.Q(0, 0));
  const auto t = recipes::tune_eha(spec);
  EXPECT_EQ(t.result.status, tune::TuningStatus::improved) << t.result.summary();
  ASSERT_TRUE(t.result.initial_evaluation.feasible) << t.result.initial_evaluation.reason;
  EXPECT_LT(t.result.best_evaluation.objective, t.result.initial_evaluation.objective);
  EXPECT_GT(t.result.infeasible_evaluations, 0U) << "the box reaches candidates that a certificate or requirement refuses";
  EXPECT_EQ(t.tuned.Q(0, 0), t.result.best[0]);
  EXPECT_EQ(t.tuned.Q(1, 1), t.result.best[1]);
  EXPECT_EQ(t.tuned.epsilon, t.result.best[2]);
  // The tuned design keeps every certificate (Riccati/Schur surface, beta, Sigma, layer).
  const auto chosen = recipes::choose_eha_gains(t.tuned);
  EXPECT_TRUE(chosen.pass) << chosen.summary();
  ASSERT_FALSE(chosen.gains.certificates.empty());
  for (const auto& c : chosen.gains.certificates) EXPECT_TRUE(c.holds) << c.name << ": " << c.detail;
  EXPECT_LT(chosen.gains.value("beta"), std::sqrt(3.0));
  const auto sample = recipes::eha_sample_evaluator(t.tuned, chosen.gains, "case-I-step-P1")(0, {});
  EXPECT_TRUE(sample.ok && sample.pass) << sample.failure;
  EXPECT_DOUBLE_EQ(recipes::tuning_objective(spec.tuning, sample), t.result.best_evaluation.objective);
  EXPECT_EQ(recipes::tune_eha(spec).result.best, t.result.best);
}

TEST(EhaTuning, TheLayerInvarianceCertificateRefusesEveryShrunkLayer) {
  // With beta ~ 1.07 the second term of (39) cannot cover a layer factor below 1.
  const std::string text = text_of(kExamples + "eha.toml") + kHead +
                           "[[tuning.gain]]\nname = \"controller.gamma\"\nlow = 0.3\nhigh = 1.0\n";
  const auto spec = recipes::read_eha_design(write("eha_tune_gamma.toml", text));
  const auto t = recipes::tune_eha(spec);
  ASSERT_FALSE(t.result.best.empty()) << t.result.summary();
  EXPECT_EQ(t.result.best[0], 1.0);
  EXPECT_EQ(t.result.status, tune::TuningStatus::no_improvement) << t.result.summary();
  EXPECT_GT(t.result.infeasible_evaluations, t.result.evaluations / 2) << t.result.summary();
}

TEST(EhaTuning, ABadTuningTableIsRefusedNamingTheProblem) {
  const std::string base = text_of(kExamples + "eha.toml");
  const auto fails = [&](const std::string& text, const std::string& what) {
    try {
      (void)recipes::read_eha_design(write("eha_tune_bad.toml", text));
      ADD_FAILURE() << "expected " << what;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  const std::string head = "\n[tuning]\nobjective = { rms_error = 1.0 }\n[[tuning.gain]]\n";
  fails(base + head + "name = \"surface.Q12\"\nlow = 1\nhigh = 2\n", "tuning.gain[0].name");
  fails(base + head + "name = \"surface.Q11\"\nlow = 1e8\nhigh = 1e9\n",
        "surface.Q11: the design value 29400000.000000 lies outside [low, high]");
  fails(base + head + "name = \"controller.gamma\"\nlow = 0.5\nhigh = 1.5\n", "controller.gamma: [low, high] must lie in (0, 1]");
  fails(base + head + "name = \"controller.beta_margin\"\nlow = 0.9\nhigh = 1.2\n",
        "controller.beta_margin: [low, high] must lie in [1, 1.5]");
  fails(base + head + "name = \"controller.epsilon\"\nlow = 0\nhigh = 1\n", "controller.epsilon: [low, high] must lie in (0, inf)");
  fails(base + head + "name = \"controller.beta\"\nlow = 1.0\nhigh = 1.5\n", "controller.beta must be given in [controller]");
  std::string fixed = base;
  fixed.replace(fixed.find("beta_margin = 1.05"), 18, "beta = 1.2");
  fails(fixed + head + "name = \"controller.beta_margin\"\nlow = 1.0\nhigh = 1.5\n",
        "controller.beta_margin has no effect with a fixed controller.beta");
  fails(fixed + head + "name = \"controller.beta\"\nlow = 1.1\nhigh = 1.8\n", "controller.beta: [low, high] must lie in [1, sqrt(3))");
}

TEST(EhaTuning, DesignValuesByName) {
  EhaDesignSpec s;
  for (const auto& name : recipes::eha_tunable()) {
    const double v = name == "controller.gamma" ? 0.75 : 1.25;
    recipes::set_eha_design_value(s, name, v);
    EXPECT_EQ(recipes::eha_design_value(s, name), v) << name;
  }
  EXPECT_EQ(s.Q(0, 1), 0.0) << "only the diagonal is tunable";
  EXPECT_THROW(recipes::set_eha_design_value(s, "controller.gamma", 1.5), std::invalid_argument);
  EXPECT_THROW(recipes::set_eha_design_value(s, "controller.beta", 2.0), std::invalid_argument);
  EXPECT_THROW(recipes::set_eha_design_value(s, "surface.Q11", 0.0), std::invalid_argument);
  EXPECT_THROW(recipes::set_eha_design_value(s, "controller.sigma", 1.0), std::invalid_argument);
  EXPECT_THROW((void)recipes::eha_design_value(s, "surface.variant"), std::invalid_argument);
}

}  // namespace
