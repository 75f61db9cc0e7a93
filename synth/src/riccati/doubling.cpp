// Structure-preserving doubling for the DARE: see doubling.hpp for the iteration and sources.
// The level-3 work (one LU, five products per step) goes to the system BLAS / LAPACK.
#include "doubling.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "../format_number.hpp"
#include "blas_lapack.hpp"

namespace smc::synth::riccati::detail {
namespace {

using Eigen::MatrixXd;

/// Below this order the call overhead of the system BLAS outweighs its faster kernels:
/// Eigen's own products are used instead (measured on the bench machine: n = 10, 7 steps,
/// 70 µs with Eigen against 105 µs through OpenBLAS).
constexpr int kBlasMinOrder = 32;  // (LU likewise)

/// C ← α op(A) B + β C, op(A) and C n×n, B the n×n block starting at `b` (leading dimension n).
void gemm(bool transpose_a, double alpha, const MatrixXd& A, const double* b, double beta, MatrixXd& C) {
  const int n = static_cast<int>(C.rows());
  if (n < kBlasMinOrder) {
    const Eigen::Map<const MatrixXd> B(b, n, n);
    if (beta == 0.0) C.setZero();
    if (transpose_a) C.noalias() += alpha * A.transpose() * B;
    else C.noalias() += alpha * A * B;
    return;
  }
  const char ta = transpose_a ? 'T' : 'N', tb = 'N';
  dgemm_(&ta, &tb, &n, &n, &n, &alpha, A.data(), &n, b, &n, &beta, C.data(), &n, 1, 1);
}

/// C ← α A Bᵀ + β C, all n×n.
void gemm_bt(double alpha, const MatrixXd& A, const MatrixXd& B, double beta, MatrixXd& C) {
  const int n = static_cast<int>(C.rows());
  if (n < kBlasMinOrder) {
    if (beta == 0.0) C.setZero();
    C.noalias() += alpha * A * B.transpose();
    return;
  }
  const char ta = 'N', tb = 'T';
  dgemm_(&ta, &tb, &n, &n, &n, &alpha, A.data(), &n, B.data(), &n, &beta, C.data(), &n, 1, 1);
}

}  // namespace

DoublingSolution solve_dare_by_doubling(const MatrixXd& A, const MatrixXd& G, const MatrixXd& H, int max_iterations,
                                        double tolerance) {
  const int n = static_cast<int>(A.rows());
  const int n2 = 2 * n;
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  DoublingSolution out;
  MatrixXd Ak = A, Gk = G, Hk = H;
  MatrixXd W(n, n), Y(n, n2), HY(n, n), dH(n, n), AY2(n, n), Anext(n, n);
  std::vector<int> ipiv(static_cast<std::size_t>(n)), iwork(static_cast<std::size_t>(n));
  std::vector<double> work(static_cast<std::size_t>(4 * n));
  double previous_change = std::numeric_limits<double>::infinity();
  Eigen::PartialPivLU<MatrixXd> small_lu(n < kBlasMinOrder ? n : 0);
  for (int k = 1; k <= max_iterations; ++k) {
    // W = I + G_k H_k, LU-factorised, with its reciprocal condition; Y = W⁻¹ [A_k, G_k].
    W.setIdentity();
    gemm(false, 1.0, Gk, Hk.data(), 1.0, W);
    Y.leftCols(n) = Ak;
    Y.rightCols(n) = Gk;
    double rc = 0.0;
    int info = 0;
    if (n < kBlasMinOrder) {
      small_lu.compute(W);
      rc = small_lu.rcond();
      if (rc > kEps) Y = MatrixXd(small_lu.solve(Y));  // (a temporary: no aliasing)
    } else {
      const double wnorm = W.cwiseAbs().colwise().sum().maxCoeff();
      dgetrf_(&n, &n, W.data(), &n, ipiv.data(), &info);
      if (info == 0) {
        const char one = '1';
        dgecon_(&one, &n, W.data(), &n, &wnorm, &rc, work.data(), iwork.data(), &info, 1);
      }
      if (info == 0 && rc > kEps) {
        const char no = 'N';
        dgetrs_(&no, &n, &n2, W.data(), &n, ipiv.data(), Y.data(), &n, &info, 1);
      }
    }
    if (info != 0 || !(rc > kEps)) {
      out.reason = "I + G_k H_k is singular at doubling step " + std::to_string(k) + " (rcond " +
                   smc::synth::detail::format_number(rc, 3) + ")";
      return out;
    }
    const double* Y1 = Y.data();
    const double* Y2 = Y.data() + static_cast<std::ptrdiff_t>(n) * n;
    gemm(false, 1.0, Hk, Y1, 0.0, HY);           // H_k W⁻¹ A_k
    gemm(true, 1.0, Ak, HY.data(), 0.0, dH);     // A_kᵀ H_k W⁻¹ A_k
    gemm(false, 1.0, Ak, Y2, 0.0, AY2);          // A_k W⁻¹ G_k
    gemm_bt(1.0, AY2, Ak, 1.0, Gk);              // G_k + A_k W⁻¹ G_k A_kᵀ
    gemm(false, 1.0, Ak, Y1, 0.0, Anext);        // A_k W⁻¹ A_k
    std::swap(Ak, Anext);
    Hk += dH;
    out.asymmetry = (Hk - Hk.transpose()).norm() / std::max(Hk.norm(), std::numeric_limits<double>::min());
    // (evaluated into temporaries: X = f(X, Xᵀ) in place would alias)
    Hk = MatrixXd(0.5 * (Hk + Hk.transpose()));
    Gk = MatrixXd(0.5 * (Gk + Gk.transpose()));
    out.iterations = k;
    if (!Hk.allFinite() || !Gk.allFinite() || !Ak.allFinite()) {
      out.reason = "the doubling iterates are not finite at step " + std::to_string(k);
      return out;
    }
    const double change = dH.norm();
    // Converged, or stalled at the rounding floor once the change is already tiny (the
    // caller's residual check judges the accuracy either way).
    if (change <= tolerance * Hk.norm() || (change <= 1e-8 * Hk.norm() && change >= previous_change)) {
      out.converged = true;
      out.X = std::move(Hk);
      return out;
    }
    previous_change = change;
  }
  out.reason = "no convergence in " + std::to_string(max_iterations) + " doubling steps";
  return out;
}

bool solve_stein_by_squared_smith(const MatrixXd& Ac, const MatrixXd& C, MatrixXd& Delta, int max_iterations,
                                  double tolerance) {
  const int n = static_cast<int>(Ac.rows());
  MatrixXd D = -C, M = Ac, MD(n, n), T(n, n), M2(n, n);
  for (int k = 0; k < max_iterations; ++k) {
    gemm(true, 1.0, M, D.data(), 0.0, MD);  // M_kᵀ Δ_k
    gemm(false, 1.0, MD, M.data(), 0.0, T);  // M_kᵀ Δ_k M_k
    D += T;
    if (!D.allFinite()) return false;
    if (T.norm() <= tolerance * D.norm()) {
      Delta = MatrixXd(0.5 * (D + D.transpose()));
      return true;
    }
    gemm(false, 1.0, M, M.data(), 0.0, M2);  // M_{k+1} = M_k²
    std::swap(M, M2);
    if (!M.allFinite() || M.norm() > 1e100) return false;
  }
  return false;
}

}  // namespace smc::synth::riccati::detail
