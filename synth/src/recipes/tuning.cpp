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

emit::Table tuning_comparison(const emit::Report& design_file, const emit::Report& tuned) {
  emit::Table t;
  t.caption = "Tuning: the design file's values against the tuned ones on the same scenarios and campaign";
  t.header = {"scenario", "metric", "design file", "tuned", "unit"};
  for (const auto& sc : tuned.scenarios) {
    const emit::Scenario* before = nullptr;
    for (const auto& b : design_file.scenarios) {
      if (b.name == sc.name) before = &b;
    }
    for (const auto& m : sc.metrics) {
      double v = std::numeric_limits<double>::quiet_NaN();
      if (before != nullptr) {
        for (const auto& b : before->metrics) {
          if (b.name == m.name) v = b.value;
        }
      }
      t.rows.push_back({sc.name, m.name, num(v), num(m.value), m.unit});
    }
  }
  // The campaign statistics table (recipes/campaign.cpp): metric, mean, std, min, p05, p50, p95, p99, max.
  const auto campaign_table = [](const emit::Report& r) -> const emit::Table* {
    for (const auto& c : r.comparisons) {
      if (c.caption.rfind("Monte Carlo campaign", 0) == 0 && c.header.size() == 9) return &c;
    }
    return nullptr;
  };
  const emit::Table* cb = campaign_table(design_file);
  const emit::Table* ct = campaign_table(tuned);
  if (cb != nullptr && ct != nullptr) {
    for (const auto& row : ct->rows) {
      const std::vector<std::string>* match = nullptr;
      for (const auto& b : cb->rows) {
        if (b.front() == row.front()) match = &b;
      }
      const char* names[] = {"p50", "p95", "max"};
      const std::size_t cols[] = {5, 6, 8};
      for (std::size_t k = 0; k < 3; ++k) {
        t.rows.push_back({"campaign", row.front() + " " + names[k], match != nullptr ? (*match)[cols[k]] : "-",
                          row[cols[k]], ""});
      }
    }
  }
  return t;
}

RecipeOutcome conclude_tuning(const TuningSpec& tuning, const tune::TuningResult& result, RecipeOutcome design_file_run,
                              RecipeOutcome tuned_run) {
  if (result.best.empty()) {
    RecipeOutcome out = std::move(design_file_run);
    add_tuning_to_report(out.report, tuning, result);
    const std::string why = "tuning: no feasible point (" + result.initial_evaluation.reason + ")";
    out.failures.push_back(why);
    out.report.failures.push_back(why);
    out.pass = false;
    return out;
  }
  RecipeOutcome out = std::move(tuned_run);
  add_tuning_to_report(out.report, tuning, result);
  out.report.comparisons.push_back(tuning_comparison(design_file_run.report, out.report));
  out.report.notes.push_back(std::string("The design file's values ") +
                             (design_file_run.pass ? "pass" : "do not pass") +
                             " the same verification (" + design_file_run.summary() + ").");
  return out;
}

}  // namespace smc::synth::recipes
