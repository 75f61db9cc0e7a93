// The Ipopt backend for smooth tuning problems (synth/tune/smooth_nlp.hpp): known optima with
// constraints, infeasibility and budgets reported as such, usage errors named precisely.
#include "smc/synth/tune/smooth_nlp.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace smc::synth::tune {
namespace {

double rosenbrock(const std::vector<double>& x) {
  return (1.0 - x[0]) * (1.0 - x[0]) + 100.0 * (x[1] - x[0] * x[0]) * (x[1] - x[0] * x[0]);
}

void rosenbrock_gradient(const std::vector<double>& x, std::vector<double>& g) {
  g[0] = -2.0 * (1.0 - x[0]) - 400.0 * x[0] * (x[1] - x[0] * x[0]);
  g[1] = 200.0 * (x[1] - x[0] * x[0]);
}

SmoothProblem rosenbrock_in_box() {
  SmoothProblem p;
  p.lower = {-2.0, -2.0};
  p.upper = {2.0, 2.0};
  p.objective = &rosenbrock;
  return p;
}

std::string thrown_message(const SmoothProblem& p, const std::vector<double>& x0, const SmoothOptions& o = {}) {
  try {
    (void)minimize_smooth(p, x0, o);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(nothing thrown)";
}

TEST(SmoothNlp, RosenbrockWithALinearCutHasItsExactOptimum) {
  // g = x − 1/2 ≤ 0: y = x² then (1 − x)² decreasing up to the cut: (1/2, 1/4), f = 1/4.
  SmoothProblem p = rosenbrock_in_box();
  p.gradient = &rosenbrock_gradient;
  p.constraints = 1;
  p.constraint_values = [](const std::vector<double>& x, std::vector<double>& g) { g[0] = x[0] - 0.5; };
  p.constraint_jacobian = [](const std::vector<double>&, std::vector<double>& j) {
    j[0] = 1.0;
    j[1] = 0.0;
  };
  testing::internal::CaptureStdout();
  const SmoothResult r = minimize_smooth(p, {-1.2, 1.0});
  const std::string printed = testing::internal::GetCapturedStdout();
  EXPECT_EQ(printed, "");
  ASSERT_TRUE(r.success()) << r.summary();
  EXPECT_NEAR(r.x[0], 0.5, 1e-6);
  EXPECT_NEAR(r.x[1], 0.25, 1e-6);
  EXPECT_NEAR(r.objective, 0.25, 1e-8);
  EXPECT_LE(r.max_violation, 1e-8);
  EXPECT_GT(r.iterations, 0);
}

TEST(SmoothNlp, RosenbrockInTheUnitDiscByFiniteDifferences) {
  // x² + y² ≤ 1: the optimum lies on the circle; stationarity of the Lagrangian there means
  // ∇f ∥ −x with a multiplier λ ≥ 0: ∇f + 2 λ x = 0.
  SmoothProblem p = rosenbrock_in_box();
  p.constraints = 1;
  p.constraint_values = [](const std::vector<double>& x, std::vector<double>& g) { g[0] = x[0] * x[0] + x[1] * x[1] - 1.0; };
  const SmoothResult r = minimize_smooth(p, {0.0, 0.0});
  ASSERT_TRUE(r.success()) << r.summary();
  EXPECT_NEAR(r.x[0] * r.x[0] + r.x[1] * r.x[1], 1.0, 1e-6);
  std::vector<double> g(2);
  rosenbrock_gradient(r.x, g);
  const double lambda = -g[0] / (2.0 * r.x[0]);
  EXPECT_GT(lambda, 0.0);
  EXPECT_NEAR(g[1] + 2.0 * lambda * r.x[1], 0.0, 1e-4);
  EXPECT_NEAR(r.x[0], 0.7864, 1e-3);  // the well-known optimum (0.7864, 0.6177)
  EXPECT_NEAR(r.x[1], 0.6177, 1e-3);
  EXPECT_LT(r.objective, rosenbrock({0.0, 0.0}));
}

TEST(SmoothNlp, ContradictoryConstraintsAreReportedInfeasible) {
  SmoothProblem p = rosenbrock_in_box();
  p.constraints = 2;
  p.constraint_values = [](const std::vector<double>& x, std::vector<double>& g) {
    g[0] = x[0] * x[0] + x[1] * x[1] - 1.0;  // the unit disc
    g[1] = 3.0 - x[0] - x[1];                // x + y ≥ 3: misses the disc
  };
  const SmoothResult r = minimize_smooth(p, {0.0, 0.0});
  EXPECT_FALSE(r.success());
  EXPECT_EQ(r.status, SmoothStatus::infeasible) << r.summary();
  EXPECT_GT(r.max_violation, 0.5);  // the distance the disc leaves: 3 − √2
}

TEST(SmoothNlp, IterationBudgetIsReportedAsSuch) {
  SmoothProblem p = rosenbrock_in_box();
  SmoothOptions o;
  o.max_iterations = 3;
  const SmoothResult r = minimize_smooth(p, {-1.2, 1.0}, o);
  EXPECT_EQ(r.status, SmoothStatus::iteration_limit) << r.summary();
  EXPECT_FALSE(r.success());
  EXPECT_EQ(r.iterations, 3);
  EXPECT_GT(r.objective, 1e-6);  // not at (1, 1)
}

TEST(SmoothNlp, ObjectiveUndefinedEverywhereIsNeverASuccess) {
  SmoothProblem p = rosenbrock_in_box();
  p.objective = [](const std::vector<double>&) { return std::nan(""); };
  const SmoothResult r = minimize_smooth(p, {0.0, 0.0});
  EXPECT_FALSE(r.success()) << r.summary();
}

TEST(SmoothNlp, ExceptionsOfTheUserFunctionsPropagate) {
  SmoothProblem p = rosenbrock_in_box();
  p.objective = [](const std::vector<double>& x) -> double {
    if (x[0] > 0.5) throw std::runtime_error("model evaluation failed");
    return rosenbrock(x);
  };
  EXPECT_THROW((void)minimize_smooth(p, {-1.2, 1.0}), std::runtime_error);
}

TEST(SmoothNlp, BadInputThrowsWithThePreciseField) {
  const SmoothProblem p = rosenbrock_in_box();
  EXPECT_EQ(thrown_message(p, {3.0, 0.0}), "minimize_smooth: x0[0] = 3 lies outside [-2, 2]");
  EXPECT_EQ(thrown_message(p, {0.0, 0.0, 0.0}),
            "minimize_smooth: x0 has 3 entries but SmoothProblem.lower has 2 and SmoothProblem.upper 2");
  SmoothProblem swapped = p;
  swapped.lower[1] = 3.0;
  EXPECT_EQ(thrown_message(swapped, {0.0, 0.0}), "SmoothProblem.lower[1] = 3 must be <= upper[1] = 2");
  SmoothProblem no_g = p;
  no_g.constraints = 1;
  EXPECT_EQ(thrown_message(no_g, {0.0, 0.0}), "SmoothProblem.constraint_values: constraints = 1 but no constraint function given");
  SmoothProblem no_f = p;
  no_f.objective = nullptr;
  EXPECT_EQ(thrown_message(no_f, {0.0, 0.0}), "SmoothProblem.objective: no objective function given");
  SmoothOptions o;
  o.max_iterations = -1;
  EXPECT_EQ(thrown_message(p, {0.0, 0.0}, o), "SmoothOptions.max_iterations: expected >= 0");
}

}  // namespace
}  // namespace smc::synth::tune
