#pragma once
// Internal: the structure-preserving doubling algorithm (SDA) for the DARE in the form
//   X = AᵀX(I + GX)⁻¹A + H,   G = BR⁻¹Bᵀ, H = Q − SR⁻¹Sᵀ, A ← A − BR⁻¹Sᵀ,
// which is the DARE of riccati.hpp with the cross term eliminated (R invertible).
// Iteration (Chu, Fan, Lin & Wang, Int. J. Control 77, 2004, eq. (2.4); Lin & Xu,
// SIAM J. Matrix Anal. Appl. 28, 2006): A₀ = A, G₀ = G, H₀ = H,
//   W_k = I + G_k H_k,
//   A_{k+1} = A_k W_k⁻¹ A_k,
//   G_{k+1} = G_k + A_k W_k⁻¹ G_k A_kᵀ,
//   H_{k+1} = H_k + A_kᵀ H_k W_k⁻¹ A_k.
// With G, H ⪰ 0 and (A, B) stabilisable, (A, H) detectable, H_k → X (the stabilising
// solution) quadratically: ‖H_k − X‖ = O(ρ^(2^k)), ρ the spectral radius of the closed
// loop squared. Each step costs one n×n LU and five n×n products, against the QZ of a
// 2n×2n pencil for the Schur method. The caller checks every answer (residual, closed
// loop) and falls back to SB02OD when the iteration does not deliver.
#include <Eigen/Dense>

#include <string>

namespace smc::synth::riccati::detail {

struct DoublingSolution {
  bool converged = false;
  int iterations = 0;
  Eigen::MatrixXd X;        ///< H_k at convergence, symmetrised
  double asymmetry = 0.0;   ///< ‖H_k − H_kᵀ‖_F / ‖H_k‖_F of the last iterate before symmetrising
  std::string reason;       ///< why it did not converge (empty when converged)
};

/// A n×n, G and H n×n symmetric. Converged when ‖H_{k+1} − H_k‖_F ≤ tolerance·‖H_{k+1}‖_F.
DoublingSolution solve_dare_by_doubling(const Eigen::MatrixXd& A, const Eigen::MatrixXd& G,
                                        const Eigen::MatrixXd& H, int max_iterations, double tolerance);

/// The Stein equation Acᵀ Δ Ac − Δ = C by the squared Smith iteration (Smith, SIAM J. Appl.
/// Math. 16, 1968): Δ = −Σ_j (Acᵀ)^j C Ac^j, summed by doubling, Δ_{k+1} = Δ_k + M_kᵀ Δ_k M_k,
/// M_{k+1} = M_k², M_0 = Ac, Δ_0 = −C. Needs ρ(Ac) < 1; converges in ≈ log₂(ln eps / ln ρ²)
/// steps of three products; stops when the last term is below `tolerance` relative to the
/// sum. Returns false (Delta untouched) when it does not converge in max_iterations steps
/// or the iterates blow up: the caller then uses a Schur-based solver.
bool solve_stein_by_squared_smith(const Eigen::MatrixXd& Ac, const Eigen::MatrixXd& C, Eigen::MatrixXd& Delta,
                                  int max_iterations, double tolerance);

}  // namespace smc::synth::riccati::detail
