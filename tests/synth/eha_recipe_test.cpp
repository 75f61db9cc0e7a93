// Pieces of the EHA recipe (synth/recipes/eha.hpp): the Σ estimate's parts against their
// formulas and scaling, the input-gain range of a box against the analytic A Dp βe / M
// scaling, and the paper's full box needing β > √3.
#include <gtest/gtest.h>

#include <cmath>

#include "../../synth/src/recipes/eha_internal.hpp"
#include "smc/models/eha/continuous_model.hpp"
#include "smc/synth/recipes/eha.hpp"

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
