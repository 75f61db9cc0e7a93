// Tests of certify_point, check_dual_bound and check_infeasibility_ray on handmade SDPs.
#include "smc/verify/certificate.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace smc::verify {
namespace {

// m = 2. Block 0 "lyap" (matrix 2x2): S_0 = [[y1, y2], [y2, y1]]   (eigenvalues y1 ± y2)
//        Block 1 "bounds" (diagonal 2): S_1 = diag(y1 − 1, 3 − y1)
// Feasible set: 1 ≤ y1 ≤ 3, |y2| ≤ y1. With c = (1, 0) the optimum is 1 (y1 = 1).
// Dual: max tr(F0 X) = a − 3b s.t. tr(X0) + a − b = 1, 2·X0_12 = 0, X ⪰ 0 with
// X1 = diag(a, b); optimum X0 = 0, a = 1, b = 0, value 1 (no duality gap).
SdpData make_feasible() {
  SdpData d;
  d.blocks = {{SdpBlockKind::Matrix, 2, "lyap"}, {SdpBlockKind::Diagonal, 2, "bounds"}};
  d.f0 = {{1, 0, 0, 1.0}, {1, 1, 1, -3.0}};
  d.f = {{{0, 0, 0, 1.0}, {0, 1, 1, 1.0}, {1, 0, 0, 1.0}, {1, 1, 1, -1.0}},
         {{0, 0, 1, 1.0}}};
  d.c = Eigen::Vector2d(1.0, 0.0);
  return d;
}

std::vector<Eigen::MatrixXd> dual_point(const Eigen::Matrix2d& X0, double a, double b) {
  return {X0, Eigen::Vector2d(a, b).asDiagonal().toDenseMatrix()};
}

TEST(CertifyPoint, InteriorPointIsCertified) {
  const SdpData d = make_feasible();
  const PointCertificate pc = certify_point(d, Eigen::Vector2d(2.0, 0.5), {1.0, 0.5}, 0.0);
  EXPECT_TRUE(pc.certified) << pc.summary();
  ASSERT_EQ(pc.blocks.size(), 2U);
  EXPECT_EQ(pc.blocks[0].name, "lyap");
  EXPECT_EQ(pc.blocks[1].kind, SdpBlockKind::Diagonal);
  EXPECT_NEAR(pc.blocks[0].psd.min_eigenvalue, 1.5, 1e-14);
  EXPECT_NEAR(pc.blocks[0].psd.max_abs_eigenvalue, 2.5, 1e-14);
  EXPECT_DOUBLE_EQ(pc.blocks[1].psd.min_eigenvalue, 1.0);
  EXPECT_NEAR(pc.min_relative_margin, 0.6, 1e-14);  // block 0: 1.5/2.5; block 1: 1/1
  EXPECT_EQ(pc.worst_block, 0);
  EXPECT_NE(pc.summary().find("certified"), std::string::npos);
  // Empty margins mean zero margins.
  EXPECT_TRUE(certify_point(d, Eigen::Vector2d(2.0, 0.5), {}, 0.0).certified);
}

TEST(CertifyPoint, FailingBlockIsNamed) {
  const SdpData d = make_feasible();
  PointCertificate pc = certify_point(d, Eigen::Vector2d(2.0, 0.5), {1.6, 0.0}, 0.0);
  EXPECT_FALSE(pc.certified);
  EXPECT_EQ(pc.worst_block, 0);
  EXPECT_NE(pc.summary().find("'lyap'"), std::string::npos) << pc.summary();

  pc = certify_point(d, Eigen::Vector2d(0.5, 0.0), {0.0, 0.0}, 0.0);
  EXPECT_FALSE(pc.certified);
  EXPECT_TRUE(pc.blocks[0].psd.holds);
  EXPECT_FALSE(pc.blocks[1].psd.holds);
  EXPECT_DOUBLE_EQ(pc.blocks[1].psd.min_eigenvalue, -0.5);
  EXPECT_EQ(pc.worst_block, 1);
  EXPECT_NE(pc.summary().find("'bounds'"), std::string::npos) << pc.summary();
  EXPECT_NE(pc.summary().find("NOT certified"), std::string::npos);
}

TEST(CertifyPoint, BoundaryPointNeedsTolerance) {
  const SdpData d = make_feasible();
  // y1 = 1: S_1(0,0) = 0 exactly, which cannot be told apart from a tiny negative
  // value within the evaluation error bound: conservatively not certified ...
  PointCertificate pc = certify_point(d, Eigen::Vector2d(1.0, 0.0), {}, 0.0);
  EXPECT_FALSE(pc.certified) << pc.summary();
  EXPECT_TRUE(pc.blocks[1].psd.used_long_double);
  EXPECT_GT(pc.blocks[1].evaluation_error, 0.0);
  // ... but with a tolerance above the rounding level it is.
  pc = certify_point(d, Eigen::Vector2d(1.0, 0.0), {}, 1e-12);
  EXPECT_TRUE(pc.certified) << pc.summary();
  // Matrix block at its boundary (y1 = |y2|) behaves the same way.
  pc = certify_point(d, Eigen::Vector2d(2.0, 2.0), {}, 0.0);
  EXPECT_FALSE(pc.blocks[0].psd.holds);
  EXPECT_TRUE(certify_point(d, Eigen::Vector2d(2.0, 2.0), {}, 1e-12).certified);
}

TEST(CertifyPoint, NonFiniteYFailsAndUsageErrorsThrow) {
  const SdpData d = make_feasible();
  const PointCertificate pc =
      certify_point(d, Eigen::Vector2d(std::numeric_limits<double>::quiet_NaN(), 0.0), {}, 0.0);
  EXPECT_FALSE(pc.certified);
  EXPECT_TRUE(std::isnan(pc.min_relative_margin));
  EXPECT_THROW(static_cast<void>(certify_point(d, Eigen::Vector3d::Zero(), {}, 0.0)),
               std::invalid_argument);
  EXPECT_THROW(static_cast<void>(certify_point(d, Eigen::Vector2d::Zero(), {0.0}, 0.0)),
               std::invalid_argument);
  EXPECT_THROW(static_cast<void>(certify_point(d, Eigen::Vector2d::Zero(), {}, -1.0)),
               std::invalid_argument);
  SdpData bad = d;
  bad.f0.push_back({0, 1, 0, 1.0});
  EXPECT_THROW(static_cast<void>(certify_point(bad, Eigen::Vector2d::Zero(), {}, 0.0)),
               std::invalid_argument);
}

TEST(DualBound, OptimalDualGivesTheOptimum) {
  const SdpData d = make_feasible();
  const DualCheck dc = check_dual_bound(d, dual_point(Eigen::Matrix2d::Zero(), 1.0, 0.0), 1e-12);
  EXPECT_TRUE(dc.valid) << dc.summary();
  EXPECT_EQ(dc.kind, DualCheckKind::LowerBound);
  EXPECT_DOUBLE_EQ(dc.value, 1.0);
  EXPECT_DOUBLE_EQ(dc.residual, 0.0);
  EXPECT_DOUBLE_EQ(dc.lower_bound(100.0), 1.0);
  // Weak duality against the primal optimum cᵀy* = 1 and an interior point cᵀy = 2.
  EXPECT_LE(dc.value, 1.0);
}

TEST(DualBound, SuboptimalAndNegativeParts) {
  const SdpData d = make_feasible();
  // Suboptimal but feasible dual: tr(X0) + a − b = 0.5 + 0.5 = 1, value a = 0.5.
  DualCheck dc = check_dual_bound(d, dual_point(0.25 * Eigen::Matrix2d::Identity(), 0.5, 0.0),
                                  1e-12);
  EXPECT_TRUE(dc.valid) << dc.summary();
  EXPECT_NEAR(dc.value, 0.5, 1e-15);
  // A slightly indefinite X0 is projected to 0 before use; λ_min is reported.
  dc = check_dual_bound(d, dual_point(-0.01 * Eigen::Matrix2d::Identity(), 1.0, 0.0), 1e-12);
  EXPECT_TRUE(dc.valid) << dc.summary();
  EXPECT_DOUBLE_EQ(dc.min_eigenvalue, -0.01);
  EXPECT_DOUBLE_EQ(dc.value, 1.0);
  // Diagonal block as a column vector.
  dc = check_dual_bound(d, {Eigen::Matrix2d::Zero(), Eigen::Vector2d(1.0, 0.0)}, 1e-12);
  EXPECT_TRUE(dc.valid);
  // The column and the diagonal matrix are the same dual point, a negative entry included
  // (projected to 0 either way): same value, residuals, trace, norm and λ_min.
  const Eigen::Vector2d diag(0.75, -0.2);
  const DualCheck as_column = check_dual_bound(d, {0.1 * Eigen::Matrix2d::Identity(), diag}, 1e-12);
  const DualCheck as_matrix =
      check_dual_bound(d, {0.1 * Eigen::Matrix2d::Identity(), Eigen::Matrix2d(diag.asDiagonal())}, 1e-12);
  EXPECT_EQ(as_column.value, as_matrix.value);
  EXPECT_EQ(as_column.residual, as_matrix.residual);
  EXPECT_EQ(as_column.trace_x, as_matrix.trace_x);
  EXPECT_EQ(as_column.x_norm, as_matrix.x_norm);
  EXPECT_EQ(as_column.min_eigenvalue, -0.2);
  EXPECT_EQ(as_matrix.min_eigenvalue, -0.2);
  EXPECT_DOUBLE_EQ(as_column.trace_x, 0.2 + 0.75);
}

TEST(DualBound, ResidualInvalidatesButStillBoundsWithinABall) {
  const SdpData d = make_feasible();
  const DualCheck dc =
      check_dual_bound(d, dual_point(Eigen::Matrix2d::Zero(), 2.0, 0.0), 1e-8);
  EXPECT_FALSE(dc.valid);
  EXPECT_DOUBLE_EQ(dc.value, 2.0);  // not a bound by itself (optimum is 1) ...
  EXPECT_DOUBLE_EQ(dc.residual_vector(0), 1.0);
  EXPECT_DOUBLE_EQ(dc.residual, 0.5);  // ‖r‖/(1 + ‖c‖∞)
  // ... but tr(F0 X) − ‖y‖‖r‖ is: at y* = (1, 0), cᵀy* = 1 ≥ 2 − 1·1.
  EXPECT_LE(dc.lower_bound(1.0), 1.0);
  EXPECT_FALSE(dc.message.empty());
}

TEST(DualBound, UsageErrorsAndNaN) {
  const SdpData d = make_feasible();
  EXPECT_THROW(static_cast<void>(check_dual_bound(d, {Eigen::Matrix2d::Zero()}, 0.0)),
               std::invalid_argument);
  EXPECT_THROW(static_cast<void>(check_dual_bound(
                   d, {Eigen::Matrix3d::Zero(), Eigen::Matrix2d::Zero()}, 0.0)),
               std::invalid_argument);
  EXPECT_THROW(static_cast<void>(check_dual_bound(
                   d, dual_point(Eigen::Matrix2d::Zero(), 1.0, 0.0), -1.0)),
               std::invalid_argument);
  Eigen::Matrix2d X0 = Eigen::Matrix2d::Zero();
  X0(0, 0) = std::numeric_limits<double>::quiet_NaN();
  const DualCheck dc = check_dual_bound(d, dual_point(X0, 1.0, 0.0), 1e-8);
  EXPECT_FALSE(dc.valid);
  EXPECT_TRUE(std::isnan(dc.min_eigenvalue));
}

// S(y) = [[y, 1], [1, −y]] has det = −y² − 1 < 0: never PSD.
// F_1 = diag(1, −1), F_0 = [[0, −1], [−1, 0]]. Farkas: X ⪰ 0 with tr(F_1 X) = X11 − X22 = 0
// and tr(F_0 X) = −2 X12 > 0, e.g. X = [[1, −1], [−1, 1]] (tr(F_0 X) = 2, ‖X‖_F = 2).
SdpData make_infeasible_matrix() {
  SdpData d;
  d.blocks = {{SdpBlockKind::Matrix, 2, "never_psd"}};
  d.f0 = {{0, 0, 1, -1.0}};
  d.f = {{{0, 0, 0, 1.0}, {0, 1, 1, -1.0}}};
  d.c = Eigen::VectorXd::Zero(1);
  return d;
}

TEST(InfeasibilityRay, HandDerivedRayOnMatrixBlock) {
  const SdpData d = make_infeasible_matrix();
  Eigen::Matrix2d X;
  X << 1.0, -1.0, -1.0, 1.0;
  const DualCheck dc = check_infeasibility_ray(d, {X}, 1e-10);
  EXPECT_TRUE(dc.valid) << dc.summary();
  EXPECT_EQ(dc.kind, DualCheckKind::InfeasibilityRay);
  EXPECT_NEAR(dc.value, 1.0, 1e-15);
  EXPECT_LE(dc.residual, 1e-15);
  EXPECT_GT(dc.infeasible_radius, 1e10);
  EXPECT_NE(dc.summary().find("infeasibility ray valid"), std::string::npos);
  // Consequence checked directly: for any y, tr(S(y) X) = −2 < 0.
  for (double y : {-10.0, 0.0, 3.0}) {
    EXPECT_NEAR((d.slack_block(0, Eigen::VectorXd::Constant(1, y)) * X).trace(), -2.0, 1e-12);
  }
  // Noisy ray: still valid, finite radius.
  Eigen::Matrix2d Xn = X;
  Xn(0, 0) += 1e-12;
  const DualCheck noisy = check_infeasibility_ray(d, {Xn}, 1e-9);
  EXPECT_TRUE(noisy.valid) << noisy.summary();
  EXPECT_GT(noisy.infeasible_radius, 1e11);
  EXPECT_TRUE(std::isfinite(noisy.infeasible_radius));
  // Wrong sign of the off-diagonal: tr(F_0 X) < 0 → no certificate.
  Eigen::Matrix2d Xw;
  Xw << 1.0, 1.0, 1.0, 1.0;
  EXPECT_FALSE(check_infeasibility_ray(d, {Xw}, 1e-9).valid);
}

TEST(InfeasibilityRay, DiagonalBlock) {
  // S(y) = diag(y − 1, −y): needs y ≥ 1 and y ≤ 0. X = diag(1, 1): tr(F1 X) = 0, tr(F0 X) = 1.
  SdpData d;
  d.blocks = {{SdpBlockKind::Diagonal, 2, "lp"}};
  d.f0 = {{0, 0, 0, 1.0}};
  d.f = {{{0, 0, 0, 1.0}, {0, 1, 1, -1.0}}};
  d.c = Eigen::VectorXd::Zero(1);
  const DualCheck dc = check_infeasibility_ray(d, {Eigen::Matrix2d::Identity()}, 1e-12);
  EXPECT_TRUE(dc.valid) << dc.summary();
  EXPECT_NEAR(dc.value, 1.0 / std::sqrt(2.0), 1e-15);
}

TEST(InfeasibilityRay, RejectsFeasibleProblemZeroAndNaN) {
  const SdpData d = make_feasible();
  DualCheck dc = check_infeasibility_ray(d, dual_point(Eigen::Matrix2d::Zero(), 1.0, 0.0), 1e-9);
  EXPECT_FALSE(dc.valid);  // tr(F1 X) = 1 ≠ 0
  EXPECT_FALSE(dc.message.empty());
  dc = check_infeasibility_ray(d, dual_point(Eigen::Matrix2d::Zero(), 0.0, 0.0), 1e-9);
  EXPECT_FALSE(dc.valid);
  EXPECT_NE(dc.message.find("zero"), std::string::npos);
  Eigen::Matrix2d X0 = Eigen::Matrix2d::Identity();
  X0(1, 1) = std::numeric_limits<double>::infinity();
  dc = check_infeasibility_ray(d, dual_point(X0, 0.0, 0.0), 1e-9);
  EXPECT_FALSE(dc.valid);
  EXPECT_TRUE(std::isnan(dc.value));
}

}  // namespace
}  // namespace smc::verify
