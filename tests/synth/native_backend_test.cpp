// The native interior-point SDP solver (lmi/native_backend.hpp) against closed-form optima,
// against CSDP on random LMIs (same objective, both dual points valid), on LP blocks, and its
// behaviour on programs without an interior; the Auto backend's choice and fallback.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <random>

#include "smc/synth/lmi/csdp_backend.hpp"
#include "smc/synth/lmi/native_backend.hpp"
#include "smc/synth/lmi/problem.hpp"
#include "smc/synth/lmi/status.hpp"

namespace lmi = smc::synth::lmi;
using smc::verify::SdpBlock;
using smc::verify::SdpBlockKind;
using smc::verify::SdpData;
using smc::verify::SdpEntry;

namespace {

/// min t  s.t.  t·I − A ⪰ 0: t* = λ_max(A); the dual X* = v vᵀ for its eigenvector.
SdpData largest_eigenvalue(const Eigen::MatrixXd& A) {
  SdpData d;
  const int n = static_cast<int>(A.rows());
  d.blocks = {SdpBlock{SdpBlockKind::Matrix, n, "tI - A"}};
  for (int r = 0; r < n; ++r) {
    for (int c = r; c < n; ++c) {
      if (A(r, c) != 0.0) d.f0.push_back({0, r, c, A(r, c)});
    }
  }
  d.f.emplace_back();
  for (int r = 0; r < n; ++r) d.f[0].push_back({0, r, r, 1.0});
  d.c = Eigen::VectorXd::Ones(1);
  return d;
}

Eigen::MatrixXd random_symmetric(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  Eigen::MatrixXd M(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) M(i, j) = g(rng);
  }
  return 0.5 * (M + M.transpose());
}

Eigen::MatrixXd random_hurwitz(int n, unsigned seed) {
  Eigen::MatrixXd M = random_symmetric(n, seed) + 0.3 * random_symmetric(n, seed + 1000).triangularView<Eigen::StrictlyUpper>().toDenseMatrix();
  const double shift = M.eigenvalues().real().maxCoeff();
  return M - (shift + 0.5) * Eigen::MatrixXd::Identity(n, n);
}

TEST(NativeBackend, LargestEigenvalueIsTheOptimumAndTheDualIsItsEigenvector) {
  for (const int n : {1, 2, 5, 12}) {
    const Eigen::MatrixXd A = random_symmetric(n, 7U + static_cast<unsigned>(n));
    const double lmax = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(A).eigenvalues().maxCoeff();
    const lmi::SdpSolution s = lmi::NativeBackend().solve(largest_eigenvalue(A), lmi::SolverOptions{});
    ASSERT_EQ(s.outcome, lmi::SdpOutcome::Solved) << s.message;
    EXPECT_NEAR(s.y(0), lmax, 1e-7 * (1.0 + std::fabs(lmax))) << "n = " << n;
    EXPECT_NEAR(s.primal_objective, s.dual_objective, 1e-7 * (1.0 + std::fabs(lmax)));
    ASSERT_EQ(s.X.size(), 1U);
    EXPECT_NEAR(s.X[0].trace(), 1.0, 1e-8);  // tr(F_1 X) = c_1
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(s.X[0]).eigenvalues().minCoeff(), -1e-9);
    EXPECT_LT(s.iterations, 30);
  }
}

TEST(NativeBackend, SolvesALinearProgramInADiagonalBlock) {
  // min y1 + y2  s.t.  y1 + 2 y2 ≥ 2,  3 y1 + y2 ≥ 3,  y ≥ 0:  y* = (0.8, 0.6), 1.4.
  SdpData d;
  d.blocks = {SdpBlock{SdpBlockKind::Diagonal, 4, "lp"}};
  d.f0 = {{0, 0, 0, 2.0}, {0, 1, 1, 3.0}};
  d.f = {{{0, 0, 0, 1.0}, {0, 1, 1, 3.0}, {0, 2, 2, 1.0}}, {{0, 0, 0, 2.0}, {0, 1, 1, 1.0}, {0, 3, 3, 1.0}}};
  d.c = Eigen::Vector2d(1.0, 1.0);
  const lmi::SdpSolution s = lmi::NativeBackend().solve(d, lmi::SolverOptions{});
  ASSERT_EQ(s.outcome, lmi::SdpOutcome::Solved) << s.message;
  EXPECT_NEAR(s.y(0), 0.8, 1e-7);
  EXPECT_NEAR(s.y(1), 0.6, 1e-7);
  EXPECT_NEAR(s.primal_objective, 1.4, 1e-7);
}

TEST(NativeBackend, AgreesWithCsdpOnRandomLyapunovAndMarginProblems) {
  for (const int n : {2, 4, 7}) {
    for (unsigned seed = 1; seed <= 3; ++seed) {
      const Eigen::MatrixXd A = random_hurwitz(n, seed * 31U + static_cast<unsigned>(n));
      // min tr(P) s.t. A'P + PA ⪯ −I, P ⪰ 0 (a mincx problem with a unique optimum).
      lmi::Problem p;
      const auto P = p.symmetric(n, "P");
      p.add(P >= 0.0, "P >= 0");
      p.add(A.transpose() * P + P * A + Eigen::MatrixXd::Identity(n, n) <= 0.0, "A'P + PA <= -I");
      const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
      lmi::Expr trace = Eigen::MatrixXd::Zero(1, 1);
      for (int i = 0; i < n; ++i) trace = trace + Eigen::MatrixXd(I.col(i).transpose()) * P * Eigen::MatrixXd(I.col(i));
      p.minimize(trace);
      lmi::SolverOptions native;
      native.backend = lmi::Backend::Native;
      lmi::SolverOptions csdp;
      csdp.backend = lmi::Backend::Csdp;
      const lmi::Result a = p.solve(native), b = p.solve(csdp);
      SCOPED_TRACE("n = " + std::to_string(n) + ", seed " + std::to_string(seed));
      ASSERT_EQ(a.status, lmi::Status::Feasible) << a.summary();
      ASSERT_EQ(b.status, lmi::Status::Feasible) << b.summary();
      EXPECT_TRUE(a.certified);
      EXPECT_NEAR(*a.objective, *b.objective, 1e-6 * (1.0 + std::fabs(*b.objective)));
      EXPECT_EQ(a.solver.backend, "native");
      // The Lyapunov equation's solution is the optimum: A'P + PA = −I.
      const Eigen::MatrixXd Pn = a.value(P);
      EXPECT_LT((A.transpose() * Pn + Pn * A + Eigen::MatrixXd::Identity(n, n)).norm(), 1e-5 * (1.0 + Pn.norm()));
    }
  }
}

TEST(NativeBackend, AProgramWithoutInteriorIsNeverSolvedAndAutoHandsItToCsdp) {
  // S(y) = diag(y, −y − 1) ⪰ 0 has no solution.
  SdpData d;
  d.blocks = {SdpBlock{SdpBlockKind::Diagonal, 2, "both"}};
  d.f0 = {{0, 1, 1, 1.0}};
  d.f = {{{0, 0, 0, 1.0}, {0, 1, 1, -1.0}}};
  d.c = Eigen::VectorXd::Ones(1);
  const lmi::SdpSolution s = lmi::NativeBackend().solve(d, lmi::SolverOptions{});
  EXPECT_NE(s.outcome, lmi::SdpOutcome::Solved) << s.message;
  const lmi::SdpSolution a = lmi::AutoBackend().solve(d, lmi::SolverOptions{});
  EXPECT_EQ(a.solver, "csdp");
  EXPECT_EQ(a.outcome, lmi::SdpOutcome::Infeasible) << a.message;
  EXPECT_NE(a.message.find("after native IPM"), std::string::npos) << a.message;
}

TEST(NativeBackend, StopsAtItsIterationLimit) {
  lmi::SolverOptions o;
  o.max_iterations = 2;
  const lmi::SdpSolution s = lmi::NativeBackend().solve(largest_eigenvalue(random_symmetric(6, 3U)), o);
  EXPECT_EQ(s.outcome, lmi::SdpOutcome::IterationLimit) << s.message;
  EXPECT_EQ(s.iterations, 2);
}

TEST(AutoBackend, UsesTheNativeSolverForSmallProgramsAndCsdpBeyondItsLimits) {
  const SdpData small = largest_eigenvalue(random_symmetric(4, 5U));
  EXPECT_TRUE(lmi::AutoBackend::native_applies(small));
  const lmi::SdpSolution s = lmi::AutoBackend().solve(small, lmi::SolverOptions{});
  EXPECT_EQ(s.solver, "native");
  const SdpData big = largest_eigenvalue(random_symmetric(lmi::AutoBackend::kNativeMaxBlock + 1, 5U));
  EXPECT_FALSE(lmi::AutoBackend::native_applies(big));
  const lmi::SdpSolution t = lmi::AutoBackend().solve(big, lmi::SolverOptions{});
  EXPECT_EQ(t.solver, "csdp");
  EXPECT_EQ(t.outcome, lmi::SdpOutcome::Solved) << t.message;
  // The Problem-level report names both.
  Eigen::MatrixXd A(2, 2);
  A << -1, 4, 0, -2;
  lmi::Problem p;
  const auto P = p.symmetric(2, "P");
  p.add(P > 0.0, "P > 0");
  p.add(A.transpose() * P + P * A < 0.0, "A'P + PA < 0");
  const lmi::Result r = p.solve();
  EXPECT_EQ(r.status, lmi::Status::Feasible) << r.summary();
  EXPECT_EQ(r.solver.backend, "auto:native");
}

}  // namespace
