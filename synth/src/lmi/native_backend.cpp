// NativeBackend: dense HKM primal–dual interior point with Mehrotra predictor–corrector
// (see native_backend.hpp), and the Auto backend that chooses between it and CSDP.
#include "smc/synth/lmi/native_backend.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "../format_number.hpp"
#include "../riccati/blas_lapack.hpp"
#include "smc/synth/lmi/csdp_backend.hpp"

namespace smc::synth::lmi {
namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;
using verify::SdpBlockKind;
using verify::SdpData;

struct Entry {
  int row = 0;
  int col = 0;
  double value = 0.0;
};

/// One block of the program: the entries of every F_i in it, F_0 dense.
struct Block {
  bool diagonal = false;
  int n = 0;
  std::vector<int> vars;                   ///< variables with entries here, ascending
  std::vector<std::vector<Entry>> entries;  ///< entries of F_vars[k] (upper triangle)
  std::vector<char> dense;                 ///< whether G = S⁻¹F X is formed by a product
  /// Matrix blocks: the distinct upper-triangle positions of all F_i (the support), and per
  /// entry its position there.
  std::vector<std::pair<int, int>> support;
  std::vector<std::vector<int>> support_of;
  MatrixXd f0;                             ///< F_0 block (n×n, or n×1 for a diagonal block)
  /// Diagonal blocks: per row, the (position in vars, value) pairs.
  std::vector<std::vector<std::pair<int, double>>> rows;
};

std::vector<Block> blocks_of(const SdpData& sdp) {
  std::vector<Block> out(sdp.blocks.size());
  for (std::size_t b = 0; b < sdp.blocks.size(); ++b) {
    out[b].diagonal = sdp.blocks[b].kind == SdpBlockKind::Diagonal;
    out[b].n = sdp.blocks[b].size;
    out[b].f0 = out[b].diagonal ? MatrixXd::Zero(out[b].n, 1) : MatrixXd::Zero(out[b].n, out[b].n);
  }
  for (const auto& e : sdp.f0) {
    Block& B = out[static_cast<std::size_t>(e.block)];
    if (B.diagonal) {
      B.f0(e.row, 0) += e.value;
    } else {
      B.f0(e.row, e.col) += e.value;
      if (e.row != e.col) B.f0(e.col, e.row) += e.value;
    }
  }
  for (int i = 0; i < sdp.num_variables(); ++i) {
    for (const auto& e : sdp.f[static_cast<std::size_t>(i)]) {
      Block& B = out[static_cast<std::size_t>(e.block)];
      if (B.vars.empty() || B.vars.back() != i) {
        B.vars.push_back(i);
        B.entries.emplace_back();
      }
      B.entries.back().push_back({e.row, e.col, e.value});
    }
  }
  for (Block& B : out) {
    B.dense.resize(B.vars.size());
    // G = S⁻¹ (F X): F X costs n per entry, the product n³; rank-two updates S⁻¹_{:,r} X_{c,:}
    // cost 2n² per entry, so the product pays beyond n/2 entries.
    for (std::size_t k = 0; k < B.vars.size(); ++k) B.dense[k] = 2 * B.entries[k].size() > static_cast<std::size_t>(B.n) ? 1 : 0;
    if (!B.diagonal) {
      std::vector<int> slot(static_cast<std::size_t>(B.n) * static_cast<std::size_t>(B.n), -1);
      B.support_of.resize(B.vars.size());
      for (std::size_t k = 0; k < B.vars.size(); ++k) {
        for (const auto& e : B.entries[k]) {
          int& s = slot[static_cast<std::size_t>(e.row) + static_cast<std::size_t>(e.col) * static_cast<std::size_t>(B.n)];
          if (s < 0) {
            s = static_cast<int>(B.support.size());
            B.support.emplace_back(e.row, e.col);
          }
          B.support_of[k].push_back(s);
        }
      }
    }
    if (B.diagonal) {
      B.rows.resize(static_cast<std::size_t>(B.n));
      for (std::size_t k = 0; k < B.vars.size(); ++k) {
        for (const auto& e : B.entries[k]) B.rows[static_cast<std::size_t>(e.row)].emplace_back(static_cast<int>(k), e.value);
      }
    }
  }
  return out;
}

/// The iterate: one matrix (or vector, for diagonal blocks) per block.
using Blocks = std::vector<MatrixXd>;

Blocks zeros_like(const std::vector<Block>& blocks) {
  Blocks z;
  for (const Block& B : blocks) z.push_back(B.diagonal ? MatrixXd::Zero(B.n, 1) : MatrixXd::Zero(B.n, B.n));
  return z;
}

/// Σ_i y_i F_i per block (symmetric, both triangles).
void adjoint(const std::vector<Block>& blocks, const VectorXd& y, Blocks& out) {
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    const Block& B = blocks[b];
    MatrixXd& O = out[b];
    O.setZero();
    for (std::size_t k = 0; k < B.vars.size(); ++k) {
      const double yi = y(B.vars[k]);
      if (yi == 0.0) continue;
      for (const auto& e : B.entries[k]) {
        if (B.diagonal) {
          O(e.row, 0) += yi * e.value;
        } else {
          O(e.row, e.col) += yi * e.value;
          if (e.row != e.col) O(e.col, e.row) += yi * e.value;
        }
      }
    }
  }
}

/// tr(F_i W) for every i (W per block, any matrix: only its symmetric part counts).
void apply(const std::vector<Block>& blocks, const Blocks& W, VectorXd& out) {
  out.setZero();
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    const Block& B = blocks[b];
    const MatrixXd& w = W[b];
    for (std::size_t k = 0; k < B.vars.size(); ++k) {
      double s = 0.0;
      for (const auto& e : B.entries[k]) {
        if (B.diagonal) {
          s += e.value * w(e.row, 0);
        } else {
          s += e.row == e.col ? e.value * w(e.row, e.row) : e.value * (w(e.row, e.col) + w(e.col, e.row));
        }
      }
      out(B.vars[k]) += s;
    }
  }
}

double inner(const std::vector<Block>& blocks, const Blocks& A, const Blocks& B) {
  double s = 0.0;
  for (std::size_t b = 0; b < blocks.size(); ++b) s += A[b].cwiseProduct(B[b]).sum();
  return s;
}

double frobenius(const Blocks& A) {
  double s = 0.0;
  for (const auto& a : A) s += a.squaredNorm();
  return std::sqrt(s);
}

/// Largest α ≤ limit with V + α dV ⪰ 0 for a diagonal block.
double max_step_diagonal(const MatrixXd& V, const MatrixXd& dV, double limit) {
  double a = limit;
  for (Index k = 0; k < V.rows(); ++k) {
    if (dV(k, 0) < 0.0) a = std::min(a, -V(k, 0) / dV(k, 0));
  }
  return a;
}

/// Number of eigenvalues below x of the symmetric tridiagonal matrix (diagonal a, off-diagonal
/// b): the sign changes of its Sturm sequence (LDLᵀ of T − xI; Golub & Van Loan §8.4.1).
int eigenvalues_below(const Eigen::VectorXd& a, const Eigen::VectorXd& b, double x) {
  int count = 0;
  double d = 1.0;
  for (Index k = 0; k < a.size(); ++k) {
    const double off = k > 0 ? b(k - 1) * b(k - 1) : 0.0;
    d = (a(k) - x) - (k > 0 ? off / d : 0.0);
    if (d == 0.0) d = -1e-300;  // x is an eigenvalue: count it as below (the safe side)
    if (d < 0.0) ++count;
  }
  return count;
}

/// Largest α ≤ limit with V + α dV ⪰ 0 for a matrix block V = L Lᵀ ≻ 0, i.e. with
/// I + α T ⪰ 0 for T = L⁻¹ dV L⁻ᵀ: α = −1/λ_min(T) when λ_min(T) < −1/limit. λ_min is
/// bracketed by Sturm bisection on T's tridiagonal form to 1e-4 relative and its lower
/// end used, so the step never overshoots.
double max_step_matrix(const Eigen::LLT<MatrixXd>& llt, const MatrixXd& dV, double limit, MatrixXd& T,
                       Eigen::Tridiagonalization<MatrixXd>& tri, Eigen::VectorXd& a, Eigen::VectorXd& b) {
  T = llt.matrixL().solve(dV);
  llt.matrixL().solveInPlace(T.transpose());
  if (!T.allFinite()) return 0.0;
  const Index n = T.rows();
  if (n == 1) {
    const double lmin = T(0, 0);
    return lmin >= -1.0 / limit ? limit : std::min(limit, -1.0 / lmin);
  }
  tri.compute(T);
  a = tri.diagonal();
  b = tri.subDiagonal();
  const double threshold = -1.0 / limit;
  if (eigenvalues_below(a, b, threshold) == 0) return limit;
  // Gershgorin lower bound of the spectrum.
  double lo = 0.0;
  for (Index k = 0; k < n; ++k) {
    const double r = (k > 0 ? std::fabs(b(k - 1)) : 0.0) + (k + 1 < n ? std::fabs(b(k)) : 0.0);
    lo = std::min(lo, a(k) - r);
  }
  double hi = threshold;  // λ_min ∈ [lo, hi)
  for (int it = 0; it < 200 && hi - lo > 1e-4 * std::fabs(lo); ++it) {
    const double mid = 0.5 * (lo + hi);
    if (eigenvalues_below(a, b, mid) > 0) {
      hi = mid;
    } else {
      lo = mid;
    }
  }
  return lo < 0.0 ? std::min(limit, -1.0 / lo) : limit;
}

/// The solver's state and workspaces.
class Ipm {
 public:
  Ipm(const SdpData& sdp, const SolverOptions& options)
      : sdp_(sdp), options_(options), blocks_(blocks_of(sdp)), m_(sdp.num_variables()) {
    for (const Block& B : blocks_) order_ += B.n;
    for (Blocks* v : {&X_, &S_, &Sinv_, &Rd_, &dX_, &dS_, &dXa_, &dSa_, &K_, &work_, &XRdSi_, &corr_}) {
      *v = zeros_like(blocks_);
    }
    llt_x_.resize(blocks_.size());
    llt_s_.resize(blocks_.size());
    y_ = VectorXd::Zero(m_);
    M_.resize(m_, m_);
  }

  SdpSolution run();

 private:
  void start();
  bool invert_s();
  bool factor_x();
  /// Largest common step ≤ limit for X + α dX (primal) or S + α dS (dual).
  double step(const Blocks& V, const Blocks& dV, bool primal, double limit);
  void residuals();
  bool schur();
  void direction(double sigma_mu, bool corrector, Blocks& dX, Blocks& dS, VectorXd& dy);
  void fill(SdpSolution& sol, SdpOutcome outcome, const std::string& message, int iterations) const;

  const SdpData& sdp_;
  const SolverOptions& options_;
  std::vector<Block> blocks_;
  Index m_ = 0;
  int order_ = 0;  ///< Σ block orders: μ = tr(XS) / order
  Blocks X_, S_, Sinv_, Rd_, dX_, dS_, dXa_, dSa_, K_, work_;
  Blocks XRdSi_;  ///< X Rd S⁻¹ (matrix blocks), shared by predictor and corrector
  Blocks corr_;   ///< Mehrotra's second-order term dXa dSa S⁻¹
  std::vector<Eigen::LLT<MatrixXd>> llt_x_, llt_s_;
  MatrixXd T_;
  Eigen::Tridiagonalization<MatrixXd> tri_;
  VectorXd tri_a_, tri_b_;
  VectorXd y_, rp_, dy_, dya_, h_, tmp_;
  MatrixXd M_;
  Eigen::LLT<MatrixXd> chol_;
  bool lapack_ = false;  ///< large Schur systems: LAPACK's dpotrf/dpotrs on M_ itself
  MatrixXd G_, FX_, H_;  ///< G_ = S⁻¹ F X or its transpose, FX_ = X F, H_ = the chunk's G + Gᵀ
  VectorXd acc_;
  double norm_c_ = 0.0, norm_f0_ = 0.0;
};

void Ipm::start() {
  // An infeasible starting point of SDPT3's form, X = ξI, S = ηI, y = 0, with ξ and η from the
  // norms of c and the F_i over all blocks (SDPT3 takes them block by block).
  std::vector<double> norm_f(static_cast<std::size_t>(m_), 0.0);
  for (Index i = 0; i < m_; ++i) {
    double s = 0.0;
    for (const auto& e : sdp_.f[static_cast<std::size_t>(i)]) s += (e.row == e.col ? 1.0 : 2.0) * e.value * e.value;
    norm_f[static_cast<std::size_t>(i)] = std::sqrt(s);
  }
  double f0 = 0.0;
  for (const Block& B : blocks_) f0 += B.f0.squaredNorm();
  norm_f0_ = std::sqrt(f0);
  norm_c_ = sdp_.c.norm();
  const double n = static_cast<double>(order_);
  double xi = std::max(10.0, std::sqrt(n));
  double eta = std::max(10.0, std::sqrt(n));
  double fmax = norm_f0_;
  for (Index i = 0; i < m_; ++i) {
    const double fi = norm_f[static_cast<std::size_t>(i)];
    xi = std::max(xi, n * (1.0 + std::fabs(sdp_.c(i))) / (1.0 + fi));
    fmax = std::max(fmax, fi);
  }
  eta = std::max(eta, (1.0 + fmax) / std::sqrt(n));
  for (std::size_t b = 0; b < blocks_.size(); ++b) {
    if (blocks_[b].diagonal) {
      X_[b].setConstant(xi);
      S_[b].setConstant(eta);
    } else {
      X_[b] = xi * MatrixXd::Identity(blocks_[b].n, blocks_[b].n);
      S_[b] = eta * MatrixXd::Identity(blocks_[b].n, blocks_[b].n);
    }
  }
  y_.setZero();
}

bool Ipm::invert_s() {
  for (std::size_t b = 0; b < blocks_.size(); ++b) {
    if (blocks_[b].diagonal) {
      if ((S_[b].array() <= 0.0).any()) return false;
      Sinv_[b] = S_[b].cwiseInverse();
    } else {
      llt_s_[b].compute(S_[b]);
      if (llt_s_[b].info() != Eigen::Success) return false;
      Sinv_[b].setIdentity();
      llt_s_[b].solveInPlace(Sinv_[b]);
      Sinv_[b] = 0.5 * (Sinv_[b] + Sinv_[b].transpose()).eval();
    }
  }
  return true;
}

bool Ipm::factor_x() {
  for (std::size_t b = 0; b < blocks_.size(); ++b) {
    if (blocks_[b].diagonal) {
      if ((X_[b].array() <= 0.0).any()) return false;
    } else {
      llt_x_[b].compute(X_[b]);
      if (llt_x_[b].info() != Eigen::Success) return false;
    }
  }
  return true;
}

double Ipm::step(const Blocks& V, const Blocks& dV, bool primal, double limit) {
  double a = limit;
  for (std::size_t b = 0; b < blocks_.size(); ++b) {
    a = blocks_[b].diagonal ? max_step_diagonal(V[b], dV[b], a)
                            : max_step_matrix(primal ? llt_x_[b] : llt_s_[b], dV[b], a, T_, tri_, tri_a_, tri_b_);
  }
  return a;
}

void Ipm::residuals() {
  // rp = c − 𝒜(X);  Rd = 𝒜*(y) − F_0 − S.
  rp_.resize(m_);
  apply(blocks_, X_, rp_);
  rp_ = sdp_.c - rp_;
  adjoint(blocks_, y_, Rd_);
  for (std::size_t b = 0; b < blocks_.size(); ++b) Rd_[b] -= blocks_[b].f0 + S_[b];
}

/// C ← A B (column-major, square n): Eigen's coefficient-wise product (columns of C as
/// sums of columns of A) to order 16, its blocked product to 23, the system BLAS from 24 on.
void product(const MatrixXd& A, const MatrixXd& B, MatrixXd& C) {
  const int n = static_cast<int>(A.rows());
  if (n <= 16) {
    C.noalias() = A.lazyProduct(B);
    return;
  }
  if (n < 24) {
    C.noalias() = A * B;
    return;
  }
  const double one = 1.0, zero = 0.0;
  dgemm_("N", "N", &n, &n, &n, &one, A.data(), &n, B.data(), &n, &zero, C.data(), &n, 1, 1);
}

bool Ipm::schur() {
  // M_ij = Σ_b tr(F_j G_i), G_i = S⁻¹ F_i X (HKM); the upper triangle is what counts. Only
  // G_i + G_iᵀ enters, and X, F_i, S⁻¹ are symmetric: rows are read as columns.
  // Matrix blocks go in chunks of variables: the symmetrised G_i of a chunk on the block's
  // support, one row per variable (H_), then M(chunk, j) = Σ_{entries of F_j} v · H_(:, s).
  constexpr Index kChunk = 32;
  M_.setZero();
  for (std::size_t b = 0; b < blocks_.size(); ++b) {
    const Block& B = blocks_[b];
    const MatrixXd& X = X_[b];
    const MatrixXd& Si = Sinv_[b];
    const std::size_t nv = B.vars.size();
    if (B.diagonal) {
      for (Index r = 0; r < B.n; ++r) {
        const double d = X(r, 0) * Si(r, 0);
        const auto& row = B.rows[static_cast<std::size_t>(r)];
        for (std::size_t p = 0; p < row.size(); ++p) {
          for (std::size_t q = 0; q < row.size(); ++q) {
            const int i = B.vars[static_cast<std::size_t>(row[p].first)], j = B.vars[static_cast<std::size_t>(row[q].first)];
            if (i <= j) M_(i, j) += row[p].second * row[q].second * d;
          }
        }
      }
      continue;
    }
    const Index ns = static_cast<Index>(B.support.size());
    G_.resize(B.n, B.n);
    FX_.resize(B.n, B.n);
    for (std::size_t first = 0; first < nv; first += static_cast<std::size_t>(kChunk)) {
      const Index rows = std::min<Index>(kChunk, static_cast<Index>(nv - first));
      H_.resize(rows, ns);
      for (Index j = 0; j < rows; ++j) {
        const std::size_t k = first + static_cast<std::size_t>(j);
        if (B.dense[k] != 0) {
          // X F by columns, then Gᵀ = (X F) S⁻¹ (only G + Gᵀ enters).
          FX_.setZero();
          for (const auto& e : B.entries[k]) {
            FX_.col(e.col) += e.value * X.col(e.row);
            if (e.row != e.col) FX_.col(e.row) += e.value * X.col(e.col);
          }
          product(FX_, Si, G_);
        } else {
          // G = Σ_entries v (S⁻¹_{:,r} X_{c,:} + S⁻¹_{:,c} X_{r,:}), rows of X = its columns.
          G_.setZero();
          for (const auto& e : B.entries[k]) {
            G_.noalias() += e.value * Si.col(e.row) * X.row(e.col);
            if (e.row != e.col) G_.noalias() += e.value * Si.col(e.col) * X.row(e.row);
          }
        }
        for (Index s = 0; s < ns; ++s) {
          const auto [r, c] = B.support[static_cast<std::size_t>(s)];
          H_(j, s) = r == c ? G_(r, r) : G_(r, c) + G_(c, r);
        }
      }
      // The chunk's variables are usually consecutive: then M(chunk, j) is a column segment.
      const int v0 = B.vars[first];
      const bool consecutive = B.vars[first + static_cast<std::size_t>(rows) - 1] == v0 + static_cast<int>(rows) - 1;
      for (std::size_t l = first; l < nv; ++l) {
        const auto& slots = B.support_of[l];
        const auto& entries = B.entries[l];
        const int jvar = B.vars[l];
        if (consecutive) {
          auto target = M_.col(jvar).segment(v0, rows);
          for (std::size_t e = 0; e < slots.size(); ++e) target += entries[e].value * H_.col(slots[e]);
        } else {
          acc_.setZero(rows);
          for (std::size_t e = 0; e < slots.size(); ++e) acc_ += entries[e].value * H_.col(slots[e]);
          for (Index j = 0; j < rows; ++j) M_(B.vars[first + static_cast<std::size_t>(j)], jvar) += acc_(j);
        }
      }
    }
  }
  lapack_ = m_ >= 96;
  if (lapack_) {
    const int n = static_cast<int>(m_);
    int info = 0;
    dpotrf_("U", &n, M_.data(), &n, &info, 1);
    return info == 0;
  }
  chol_.compute(M_.selfadjointView<Eigen::Upper>());
  return chol_.info() == Eigen::Success;
}

void Ipm::direction(double sigma_mu, bool corrector, Blocks& dX, Blocks& dS, VectorXd& dy) {
  // K = σμS⁻¹ − X − X Rd S⁻¹ − [dXa dSa S⁻¹];  M dy = 𝒜(K) − rp;  dS = 𝒜*(dy) + Rd;
  // dX = sym(σμS⁻¹ − X − X dS S⁻¹ − [dXa dSa S⁻¹]).
  for (std::size_t b = 0; b < blocks_.size(); ++b) {
    const MatrixXd& Si = Sinv_[b];
    if (corrector) {
      if (blocks_[b].diagonal) {
        corr_[b] = dXa_[b].cwiseProduct(dSa_[b]).cwiseProduct(Si);
      } else {
        work_[b].noalias() = dSa_[b] * Si;
        corr_[b].noalias() = dXa_[b] * work_[b];
      }
    }
    if (blocks_[b].diagonal) {
      K_[b] = sigma_mu * Si - X_[b] - X_[b].cwiseProduct(Rd_[b]).cwiseProduct(Si);
    } else {
      K_[b] = sigma_mu * Si - X_[b] - XRdSi_[b];
    }
    if (corrector) K_[b] -= corr_[b];
  }
  h_.resize(m_);
  apply(blocks_, K_, h_);
  h_ -= rp_;
  if (lapack_) {
    dy = h_;
    const int n = static_cast<int>(m_), one = 1;
    int info = 0;
    dpotrs_("U", &n, &one, M_.data(), &n, dy.data(), &n, &info, 1);
  } else {
    dy = chol_.solve(h_);
  }
  adjoint(blocks_, dy, dS);
  for (std::size_t b = 0; b < blocks_.size(); ++b) {
    dS[b] += Rd_[b];
    const MatrixXd& Si = Sinv_[b];
    if (blocks_[b].diagonal) {
      dX[b] = sigma_mu * Si - X_[b] - X_[b].cwiseProduct(dS[b]).cwiseProduct(Si);
      if (corrector) dX[b] -= corr_[b];
    } else {
      T_.noalias() = dS[b] * Si;
      work_[b] = sigma_mu * Si - X_[b];
      work_[b].noalias() -= X_[b] * T_;
      if (corrector) work_[b] -= corr_[b];
      dX[b] = 0.5 * (work_[b] + work_[b].transpose());
    }
  }
}

void Ipm::fill(SdpSolution& sol, SdpOutcome outcome, const std::string& message, int iterations) const {
  sol.outcome = outcome;
  sol.message = message;
  sol.iterations = iterations;
  sol.y = y_;
  sol.X.clear();
  for (std::size_t b = 0; b < blocks_.size(); ++b) sol.X.push_back(X_[b]);  // diagonal blocks as columns
  const double pobj = sdp_.c.dot(y_);
  double dobj = 0.0;
  for (std::size_t b = 0; b < blocks_.size(); ++b) dobj += blocks_[b].f0.cwiseProduct(X_[b]).sum();
  sol.primal_objective = pobj;
  sol.dual_objective = dobj;
  const double denom = 1.0 + std::fabs(pobj) + std::fabs(dobj);
  // DIMACS errors 1, 3, 5, 6 (2 and 4 are 0 for interior iterates).
  VectorXd ax(m_);
  apply(blocks_, X_, ax);
  sol.dimacs[0] = (ax - sdp_.c).norm() / (1.0 + sdp_.c.lpNorm<Eigen::Infinity>());
  sol.dimacs[1] = 0.0;
  sol.dimacs[2] = frobenius(Rd_) / (1.0 + norm_f0_);
  sol.dimacs[3] = 0.0;
  sol.dimacs[4] = (pobj - dobj) / denom;
  sol.dimacs[5] = inner(blocks_, X_, S_) / denom;
}

SdpSolution Ipm::run() {
  SdpSolution sol;
  sol.code = 0;
  const auto t0 = std::chrono::steady_clock::now();
  if (m_ == 0) {
    fill(sol, SdpOutcome::NumericalFailure, "native IPM: no decision variable", 0);
    return sol;
  }
  start();
  dy_.resize(m_);
  dya_.resize(m_);
  const double gap_tol = options_.gap_tolerance, feas_tol = options_.feasibility_tolerance;
  int it = 0;
  for (;; ++it) {
    if (!invert_s()) {
      residuals();
      fill(sol, SdpOutcome::NumericalFailure, "native IPM: S lost definiteness at iteration " + std::to_string(it), it);
      break;
    }
    residuals();
    const double pobj = sdp_.c.dot(y_);
    double dobj = 0.0;
    for (std::size_t b = 0; b < blocks_.size(); ++b) dobj += blocks_[b].f0.cwiseProduct(X_[b]).sum();
    const double xs = inner(blocks_, X_, S_);
    const double mu = xs / order_;
    const double pinf = rp_.norm() / (1.0 + norm_c_);
    const double dinf = frobenius(Rd_) / (1.0 + norm_f0_);
    const double gap = std::max(std::fabs(pobj - dobj), xs) / (1.0 + std::fabs(pobj) + std::fabs(dobj));
    if (!std::isfinite(pobj) || !std::isfinite(dobj) || !std::isfinite(mu)) {
      fill(sol, SdpOutcome::NumericalFailure, "native IPM: a non-finite iterate at iteration " + std::to_string(it), it);
      break;
    }
    if (pinf <= feas_tol && dinf <= feas_tol && gap <= gap_tol) {
      fill(sol, SdpOutcome::Solved, "native IPM: solved (relative gap " + smc::synth::detail::format_number(gap, 3) + ")", it);
      break;
    }
    // No interior: the iterates grow without bound (an infeasible or unbounded program).
    const double size = std::max(y_.lpNorm<Eigen::Infinity>(), frobenius(X_));
    if (size > 1e12) {
      fill(sol, SdpOutcome::NumericalFailure,
           "native IPM: the iterates diverge (max(‖y‖∞, ‖X‖) = " + smc::synth::detail::format_number(size, 3) +
               "): the program seems to have no interior",
           it);
      break;
    }
    if (it >= options_.max_iterations) {
      fill(sol, SdpOutcome::IterationLimit, "native IPM: iteration limit " + std::to_string(options_.max_iterations), it);
      break;
    }
    if (options_.time_limit > 0.0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > options_.time_limit) {
      fill(sol, SdpOutcome::IterationLimit, "native IPM: time limit", it);
      break;
    }
    if (!factor_x()) {
      fill(sol, SdpOutcome::NumericalFailure, "native IPM: X lost definiteness at iteration " + std::to_string(it), it);
      break;
    }
    for (std::size_t b = 0; b < blocks_.size(); ++b) {
      if (blocks_[b].diagonal) continue;
      T_.noalias() = Rd_[b] * Sinv_[b];
      XRdSi_[b].noalias() = X_[b] * T_;
    }
    if (!schur()) {
      fill(sol, SdpOutcome::NumericalFailure, "native IPM: the Schur complement is not positive definite at iteration " +
                                                  std::to_string(it), it);
      break;
    }
    // Predictor (affine scaling), then Mehrotra's corrector with σ = (μ_aff/μ)³.
    direction(0.0, false, dXa_, dSa_, dya_);
    double ap = step(X_, dXa_, true, 1.0);
    double ad = step(S_, dSa_, false, 1.0);
    double xs_aff = 0.0;
    for (std::size_t b = 0; b < blocks_.size(); ++b) {
      xs_aff += (X_[b] + ap * dXa_[b]).cwiseProduct(S_[b] + ad * dSa_[b]).sum();
    }
    const double ratio = std::max(0.0, xs_aff / xs);
    const double sigma = std::min(1.0, ratio * ratio * ratio);
    direction(sigma * mu, true, dX_, dS_, dy_);
    const double tau = 0.995;
    ap = std::min(1.0, tau * step(X_, dX_, true, 1.0 / tau));
    ad = std::min(1.0, tau * step(S_, dS_, false, 1.0 / tau));
    if (ap < 1e-10 && ad < 1e-10) {
      fill(sol, SdpOutcome::NumericalFailure, "native IPM: no progress (step lengths below 1e-10) at iteration " +
                                                  std::to_string(it), it);
      break;
    }
    for (std::size_t b = 0; b < blocks_.size(); ++b) {
      X_[b] += ap * dX_[b];
      S_[b] += ad * dS_[b];
    }
    y_ += ad * dy_;
  }
  sol.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return sol;
}

}  // namespace

SdpSolution NativeBackend::solve(const SdpData& sdp, const SolverOptions& options) const {
  Ipm ipm(sdp, options);
  return ipm.run();
}

bool AutoBackend::native_applies(const SdpData& sdp) {
  if (sdp.num_variables() > kNativeMaxVariables) return false;
  return std::all_of(sdp.blocks.begin(), sdp.blocks.end(), [](const verify::SdpBlock& b) {
    return b.kind == SdpBlockKind::Diagonal || b.size <= kNativeMaxBlock;
  });
}

SdpSolution AutoBackend::solve(const SdpData& sdp, const SolverOptions& options) const {
  std::string native_note;
  if (native_applies(sdp)) {
    SdpSolution s = NativeBackend().solve(sdp, options);
    if (s.outcome == SdpOutcome::Solved) {
      s.solver = "native";
      return s;
    }
    native_note = " (after " + s.message + ", " + std::to_string(s.iterations) + " iterations)";
  }
  SdpSolution s = CsdpBackend().solve(sdp, options);
  s.solver = "csdp";
  s.message += native_note;
  return s;
}

}  // namespace smc::synth::lmi
