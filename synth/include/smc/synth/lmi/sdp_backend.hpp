#pragma once
// The interface between the LMI layer and an SDP solver. A backend solves the SDPA-form
// program of verify::SdpData (min cᵀy s.t. Σ y_i F_i − F_0 ⪰ 0) and returns the raw
// primal–dual point with its own verdict; the LMI layer re-checks everything.
// Tests and fault-injection wrappers implement this interface too.
#include <Eigen/Dense>
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "smc/synth/lmi/options.hpp"
#include "smc/synth/lmi/solver_report.hpp"
#include "smc/verify/sdp_data.hpp"

namespace smc::synth::lmi {

/// What the backend verdict means for the SDPA primal (our LMI problem).
enum class SdpOutcome {
  Solved,            ///< optimal (to the requested accuracy)
  Infeasible,        ///< no y with S(y) ⪰ 0; X holds a Farkas ray (tr(F_i X)=0, tr(F_0 X)>0)
  Unbounded,         ///< cᵀy → −∞ along a feasible ray; y holds the ray
  Inaccurate,        ///< stopped with reduced accuracy (the point may still be usable)
  IterationLimit,    ///< iteration or time limit
  NumericalFailure,  ///< breakdown: singular systems, NaN/Inf, no progress
};

struct SdpSolution {
  SdpOutcome outcome = SdpOutcome::NumericalFailure;
  int code = -1;                 ///< backend return code
  std::string message;           ///< its meaning
  Eigen::VectorXd y;             ///< primal point (our decision vector incl. auxiliaries)
  /// Dual matrix, one dense block per SDP block; a diagonal block may come as the column of
  /// its diagonal (the native solver's do: an LP block of 2m + 1 rows stays O(m)).
  std::vector<Eigen::MatrixXd> X;
  double primal_objective = 0.0;   ///< cᵀy
  double dual_objective = 0.0;     ///< tr(F_0 X)
  int iterations = 0;
  double seconds = 0.0;
  std::array<double, 6> dimacs{};  ///< DIMACS errors as computed by the backend
  /// The solver that produced this answer when the backend chooses one (Backend::Auto:
  /// "native" or "csdp"); empty otherwise.
  std::string solver;
};

class SdpBackend {
 public:
  virtual ~SdpBackend() = default;
  virtual std::string name() const = 0;
  /// Solves `sdp` (already validated). Must not throw for numerical outcomes.
  virtual SdpSolution solve(const verify::SdpData& sdp, const SolverOptions& options) const = 0;
};

/// The backend selected by options.backend.
std::unique_ptr<SdpBackend> make_backend(Backend backend);

}  // namespace smc::synth::lmi
