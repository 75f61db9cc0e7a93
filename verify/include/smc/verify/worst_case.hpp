#pragma once
// Worst-case search (falsification) over an uncertainty set: minimise the smallest relative
// requirement margin m(p) of a closed-loop sample over the parameter box, with NLopt —
// a global, deterministic phase (DIRECT-L, Gablonsky & Kelley 2001) on the unit cube of the
// non-fixed parameters (UncertaintySet::from_unit), then local derivative-free refinements
// (BOBYQA, Powell 2009) from the best point found and from given starts (e.g. a Monte Carlo
// campaign's worst samples). A sample that fails (a requirement violated or the simulation
// failed) is a counterexample: the search stops at the first one found by the local phase
// when `stop_at_counterexample`, and reports the worst point either way.
// The objective: min_margin, −1e3 for a failed simulation, +1e3 for an undefined (NaN)
// margin of a passing sample (no information). Deterministic for a given set and options.
//
// Shared among K cooperating processes (options.exchange, verify/sample_exchange.hpp), every
// process calls find_worst_case collectively and rank 0's options rule (they are broadcast):
//   global phase: rank r runs DIRECT-L on slab r of the unit cube cut into K equal slabs along
//     its first coordinate, with its share of the global budget (⌊G/K⌋, one more for r < G mod K);
//   rank 0 merges the slabs' best points (a failing point first, then the lowest margin, ties
//     to the lower rank) and broadcasts the local starts: the merged best, then options.starts;
//   local phase: start j runs on rank j mod K with the full local budget; rank 0 merges again.
// The result on rank 0 is deterministic for a given K (not equal to K = 1's: the slabs change
// what DIRECT-L samples); K = 1 is exactly the single-process search. Evaluation numbers and
// the trace count the evaluations of phase 1 rank 0, 1, …, then of phase 2 rank 0, 1, … .
// An evaluator's exception on any rank ends the search on every rank at the end of the phase:
// rank 0 rethrows it, the others throw StoppedByRoot.
#include "smc/verify/campaign.hpp"
#include "smc/verify/sample_exchange.hpp"
#include "smc/verify/uncertainty.hpp"

#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace smc::verify {

struct WorstCaseOptions {
  std::size_t global_evaluations = 200;  ///< DIRECT-L budget (0: skip the global phase)
  std::size_t local_evaluations = 100;   ///< BOBYQA budget per start (0: skip)
  double max_seconds = 120.0;            ///< wall-clock budget of the whole search
  bool stop_at_counterexample = false;   ///< stop as soon as a failing sample is found
  /// Extra local starts (parameter maps, completed with nominal values).
  std::vector<std::map<std::string, double>> starts;
  /// Share the search among cooperating processes (null: this process alone). See above.
  SampleExchange* exchange = nullptr;
  /// Throws std::invalid_argument "WorstCaseOptions.<field>: …".
  void validate() const;
};

enum class WorstCaseStatus {
  not_run = 0,
  counterexample_found,  ///< some sample failed: the set is not robustly satisfied
  no_counterexample,     ///< the budget ran out without a failing sample (evidence, not proof)
  no_dimension,          ///< every parameter is fixed: nothing to search (nominal evaluated)
};
const char* to_string(WorstCaseStatus status) noexcept;

struct WorstCaseResult {
  WorstCaseStatus status = WorstCaseStatus::not_run;
  std::map<std::string, double> parameters;  ///< the worst point found
  double min_margin = 0.0;                   ///< its margin (the objective's value)
  bool pass = true;                          ///< whether the worst point passes
  std::string failure;                       ///< its first failure's text
  std::size_t evaluations = 0;
  std::size_t global_evaluations = 0;
  double seconds = 0.0;
  /// (evaluation number, best margin so far) whenever the best improved: the convergence trace.
  std::vector<std::pair<std::size_t, double>> trace;
  unsigned processes = 1;  ///< processes that shared the search
  /// Whether this is the whole search's result: false on ranks other than 0 of a shared search
  /// (their own share; rank 0 holds the merged result).
  bool reduced = true;
  std::string summary() const;
};

/// Runs the search; `evaluator` is called sequentially (index = evaluation number on this
/// process).
/// Throws std::invalid_argument for an invalid set or options.
WorstCaseResult find_worst_case(const UncertaintySet& set, const SampleEvaluator& evaluator,
                                const WorstCaseOptions& options = {});

}  // namespace smc::verify
