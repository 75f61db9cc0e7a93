// The [tuning] table's shared pieces (recipes/tuning.hpp).
#include "smc/synth/recipes/tuning.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "../format_number.hpp"

namespace smc::synth::recipes {
namespace {
std::string num(double v) { return std::isnan(v) ? std::string("-") : synth::detail::format_number(v); }
}  // namespace

std::vector<std::map<std::string, double>> tuning_points(const TuningSpec& tuning, const verify::UncertaintySet& set) {
  if (set.parameters.empty() || tuning.robust == TuningSpec::Robust::nominal) return {set.nominal()};
  if (tuning.robust == TuningSpec::Robust::vertices) {
    auto points = set.box_vertices();
    points.insert(points.begin(), set.nominal());
    return points;
  }
  std::vector<std::map<std::string, double>> points{set.nominal()};
  for (std::size_t i = 0; i < tuning.samples; ++i) points.push_back(verify::sample(set, tuning.seed, i));
  return points;
}

double tuning_objective(const TuningSpec& tuning, const verify::SampleOutcome& outcome) {
  double f = 0.0;
  for (const auto& [metric, weight] : tuning.objective) {
    double v = std::numeric_limits<double>::quiet_NaN();
    for (const auto& [name, value] : outcome.metrics) {
      if (name == metric) v = value;
    }
    f += weight * v;
  }
  return f;
}

void add_tuning_to_report(emit::Report& report, const TuningSpec& tuning, const tune::TuningResult& result) {
  std::string objective;
  for (const auto& [m, w] : tuning.objective) objective += (objective.empty() ? "" : " + ") + num(w) + " " + m;
  const char* robust = tuning.robust == TuningSpec::Robust::nominal ? "the nominal plant"
                       : tuning.robust == TuningSpec::Robust::vertices ? "the campaign box's vertices"
                                                                        : "campaign samples";
  report.notes.push_back("Tuning (DIRECT-L then BOBYQA; certificates and requirements as hard constraints): objective " +
                         objective + ", " + (tuning.worst ? "worst case" : "mean") + " over " + robust + " on scenario " +
                         tuning.scenario + "; " + result.summary() + ".");
  emit::Table t;
  t.caption = "Tuning: the design file's values against the tuned ones (objective " + objective + ")";
  t.header = {"quantity", "design file", "tuned", "bounds"};
  for (std::size_t i = 0; i < tuning.gains.size(); ++i) {
    const auto& g = tuning.gains[i];
    t.rows.push_back({g.name, num(result.initial.size() > i ? result.initial[i] : g.initial),
                      num(result.best.size() > i ? result.best[i] : std::numeric_limits<double>::quiet_NaN()),
                      "[" + num(g.low) + ", " + num(g.high) + "]"});
  }
  t.rows.push_back({"objective", result.initial_evaluation.feasible ? num(result.initial_evaluation.objective)
                                                                     : "infeasible: " + result.initial_evaluation.reason,
                    result.best.empty() ? "-" : num(result.best_evaluation.objective), ""});
  report.comparisons.push_back(t);
  emit::Table trace;
  trace.caption = "Tuning: convergence trace (best feasible objective)";
  trace.header = {"evaluation", "objective"};
  for (const auto& [k, f] : result.trace) trace.rows.push_back({std::to_string(k), num(f)});
  report.comparisons.push_back(trace);
}

}  // namespace smc::synth::recipes
