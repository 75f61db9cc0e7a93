#pragma once
// smcsynth's own SDP solver (up to a few thousand variables): a dense primal–dual interior point
// with the HKM search direction (Helmberg, Rendl, Vanderbei & Wolkowicz 1996; Kojima,
// Shindoh & Hara 1997; Monteiro 1997) and Mehrotra's predictor–corrector, from an
// infeasible starting point of SDPT3's form (Toh, Todd & Tütüncü 1999, §3). It solves the pair
//
//   (P) min cᵀy  s.t.  S = Σ y_i F_i − F_0 ⪰ 0        (D) max tr(F_0 X)  s.t.  tr(F_i X) = c_i, X ⪰ 0
//
// of verify::SdpData. Every iteration solves the Schur complement system M Δy = h with
// M_ij = Σ_blocks tr(F_i X F_j S⁻¹), built from the sparse F_i (F_i X by entries, one product
// with S⁻¹, the system BLAS from order 24), by Cholesky (Eigen, or LAPACK from 96 variables).
// On the Lyapunov ladder n = 2 … 60 it is 2–6× faster than CSDP (fewer iterations, no
// per-iteration overhead); docs/performance.md has the figures.
//
// It reports Solved only at the requested accuracy (primal and dual infeasibility below
// feasibility_tolerance, relative gap below gap_tolerance); a program without an interior
// (infeasible or unbounded) makes it diverge, which it reports as NumericalFailure with the
// evidence (it returns no Farkas certificates: the Auto backend hands those cases to CSDP).
#include <string>

#include "smc/synth/lmi/sdp_backend.hpp"

namespace smc::synth::lmi {

class NativeBackend final : public SdpBackend {
 public:
  std::string name() const override { return "native"; }
  SdpSolution solve(const verify::SdpData& sdp, const SolverOptions& options) const override;
};

/// Backend::Auto: NativeBackend for programs within its size limits (at most
/// kNativeMaxVariables decision variables and matrix blocks of order ≤ kNativeMaxBlock), and
/// CSDP for the rest and for every program the native solver does not report Solved (so
/// infeasible and unbounded programs get CSDP's certificates). SdpSolution::solver names the
/// solver that answered.
class AutoBackend final : public SdpBackend {
 public:
  static constexpr int kNativeMaxVariables = 2000;
  static constexpr int kNativeMaxBlock = 100;
  std::string name() const override { return "auto"; }
  SdpSolution solve(const verify::SdpData& sdp, const SolverOptions& options) const override;
  /// Whether `sdp` is within the native solver's size limits.
  static bool native_applies(const verify::SdpData& sdp);
};

}  // namespace smc::synth::lmi
