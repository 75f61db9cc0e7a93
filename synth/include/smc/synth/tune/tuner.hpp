#pragma once
// Gain tuning with the certificates as hard constraints: minimise an objective f(x) over a box
// of free gains x, where a point whose certificates (or requirements) fail is infeasible —
// an extreme barrier: it is never accepted as the best point, whatever its objective, instead
// of a penalty that trades violation against performance. NLopt: DIRECT-L (Gablonsky & Kelley
// 2001; global, deterministic) on the normalised box, then BOBYQA (Powell 2009) from the best
// feasible point (derivative-free local refinement). Deterministic for given options; budgets
// in evaluations and seconds; the convergence trace is recorded.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace smc::synth::tune {

struct TunableParameter {
  std::string name;
  double low = 0.0, high = 0.0;  ///< the box, low < high, finite
  double initial = 0.0;          ///< the design's value (the comparison point), in [low, high]
};

struct TuningOptions {
  std::size_t global_evaluations = 60;  ///< DIRECT-L budget (0: skip)
  std::size_t local_evaluations = 40;   ///< BOBYQA budget (0: skip)
  double max_seconds = 300.0;           ///< wall-clock budget
  /// Throws std::invalid_argument "TuningOptions.<field>: …".
  void validate() const;
};

/// One evaluation: feasible iff every certificate (and requirement) holds.
struct TuningEvaluation {
  bool feasible = false;
  double objective = 0.0;  ///< lower is better (finite when feasible)
  std::string reason;      ///< why it is infeasible
};
using TuningObjective = std::function<TuningEvaluation(const std::vector<double>& x)>;

enum class TuningStatus {
  not_run = 0,
  improved,           ///< a feasible point better than the initial one
  no_improvement,     ///< the initial point is feasible and nothing better was found
  infeasible_start,   ///< the initial point is infeasible; `best` is the best feasible one found
  no_feasible_point,  ///< nothing feasible within the budget
};
const char* to_string(TuningStatus status) noexcept;

struct TuningResult {
  TuningStatus status = TuningStatus::not_run;
  std::vector<double> initial, best;
  TuningEvaluation initial_evaluation, best_evaluation;
  std::size_t evaluations = 0, infeasible_evaluations = 0;
  double seconds = 0.0;
  /// (evaluation number, best feasible objective so far) at every improvement.
  std::vector<std::pair<std::size_t, double>> trace;
  std::string summary() const;
};

/// Evaluates the initial point, then searches. Throws std::invalid_argument for an empty or
/// invalid box or invalid options.
TuningResult tune(const std::vector<TunableParameter>& parameters, const TuningObjective& objective,
                  const TuningOptions& options = {});

}  // namespace smc::synth::tune
