#pragma once
// Fault injection for the Riccati solvers (solve_dare, solve_care and everything built on
// them, e.g. design_lq_surface): the real answer is computed, then spoiled in a chosen way
// and passed through the solver's own checks, so that tests and whole `synth` runs can show
// that a failed Riccati solve is reported with its evidence and never used.
//
// Kinds (the result's message names "injected fault '<kind>'"):
//   nan              X(1,1) = NaN: NumericalFailure ("X is not finite"), X and K cleared
//   no_stabilizing   NoStabilizingSolution, as if the pencil had an eigenvalue on the unit
//                    circle / imaginary axis; X and K cleared
//   inaccurate       X perturbed by 1e-3·max(1, ‖X‖_F) in entry (1,1) and re-checked without
//                    Newton refinement: the residual check reports Inaccurate (with the
//                    measured residual), or the closed-loop check NoStabilizingSolution
// A result without X (the real solve already failed) is left as it is.
//
// Selection: RiccatiOptions::inject_fault, or else the environment variable
// SMCSYNTH_INJECT_RICCATI_FAILURE (read once per process; unset or empty: none; an unknown
// value throws std::invalid_argument naming the variable and the accepted kinds).
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace smc::synth::riccati {

enum class RiccatiFault { Nan, NoStabilizing, Inaccurate };

/// "nan", "no_stabilizing", "inaccurate".
std::string_view to_string(RiccatiFault f);
const std::vector<RiccatiFault>& all_riccati_faults();
/// Inverse of to_string. Throws std::invalid_argument naming `what` and the accepted kinds.
RiccatiFault parse_riccati_fault(std::string_view text, const std::string& what);

inline constexpr const char* kInjectRiccatiFailureVariable = "SMCSYNTH_INJECT_RICCATI_FAILURE";
/// The fault requested by SMCSYNTH_INJECT_RICCATI_FAILURE, read on the first call and
/// remembered. Throws std::invalid_argument for an unknown value.
std::optional<RiccatiFault> riccati_fault_from_environment();

}  // namespace smc::synth::riccati
