#pragma once
// Fault injection for the SDP backend: a wrapper that makes a real backend fail in a
// chosen way, so that tests (and, through SMCSYNTH_INJECT_SOLVER_FAILURE, whole `synth`
// runs) can show that every failure is reported with its evidence and is never turned
// into a certified answer by Problem::solve's independent re-check.
//
// Kinds (each answer's message starts with "injected fault '<kind>'"):
//   infeasible_fake_certificate  verdict Infeasible, X = identity blocks (not a Farkas ray:
//                                tr(F_i X) = tr(F_i) ≠ 0 in general); no backend call
//   infeasible_no_certificate    verdict Infeasible, no X; no backend call
//   inaccurate                   the real backend stopped after 2 iterations, relabelled
//                                Inaccurate ("partial success") with that early iterate
//   iteration_limit              the real backend run with max_iterations = 2 (its own
//                                iteration-limit verdict and early iterate)
//   numerical_failure            verdict NumericalFailure, no point; no backend call
//   nan_y                        the real answer with verdict Solved and y(0) = NaN
//   nan_x                        the real answer with verdict Solved and X_0(0,0) = NaN
//   lying_solver                 verdict Solved, the real dual X, and the point −y* (the
//                                real optimum negated: it violates the LMIs of any
//                                homogeneous problem, e.g. P ≻ 0)
//
// Process-wide hook: when the environment variable SMCSYNTH_INJECT_SOLVER_FAILURE is set
// to one of the kinds, make_backend() returns the CSDP backend wrapped in this injector
// (the variable is read once per process; an unknown value throws std::invalid_argument
// naming the variable and the accepted kinds). Unset or empty: no injection.
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "smc/synth/lmi/sdp_backend.hpp"

namespace smc::synth::lmi {

enum class SolverFault {
  InfeasibleFakeCertificate,
  InfeasibleNoCertificate,
  Inaccurate,
  IterationLimit,
  NumericalFailure,
  NanInY,
  NanInX,
  LyingSolver,
};

/// Name used by SMCSYNTH_INJECT_SOLVER_FAILURE ("nan_y", "lying_solver", ...).
std::string_view to_string(SolverFault f);
/// Every kind, in declaration order.
const std::vector<SolverFault>& all_solver_faults();
/// Inverse of to_string. Throws std::invalid_argument naming `what` and the accepted kinds.
SolverFault parse_solver_fault(std::string_view text, const std::string& what);

/// Name of the environment variable of the process-wide hook.
inline constexpr const char* kInjectSolverFailureVariable = "SMCSYNTH_INJECT_SOLVER_FAILURE";
/// The fault requested by SMCSYNTH_INJECT_SOLVER_FAILURE, read on the first call and
/// remembered (nullopt when unset or empty). Throws std::invalid_argument for an unknown value.
std::optional<SolverFault> solver_fault_from_environment();

class FaultInjectionBackend final : public SdpBackend {
 public:
  /// Throws std::invalid_argument if `inner` is null.
  FaultInjectionBackend(std::unique_ptr<SdpBackend> inner, SolverFault fault);
  /// "<inner>+inject:<kind>", e.g. "csdp+inject:nan_y".
  std::string name() const override;
  SdpSolution solve(const verify::SdpData& sdp, const SolverOptions& options) const override;
  SolverFault fault() const { return fault_; }

 private:
  std::unique_ptr<SdpBackend> inner_;
  SolverFault fault_;
};

}  // namespace smc::synth::lmi
