#pragma once
// The design file's [tuning] table (docs/tuning.md), common to the recipes that support it:
// which design values are free and their bounds, the objective (a weighted sum of scenario
// metrics, e.g. ISE/ITAE-like error measures, the chattering index, the control effort), the
// robust set it is evaluated on (the nominal plant, or the vertices of the [campaign] box, or
// campaign samples; worst case or mean), and the budgets. Certificates and requirements are
// hard constraints (synth/tune/tuner.hpp).
#include <cstddef>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "smc/synth/emit/report.hpp"
#include "smc/synth/recipes/outcome.hpp"
#include "smc/synth/tune/tuner.hpp"
#include "smc/verify/campaign.hpp"
#include "smc/verify/uncertainty.hpp"

namespace smc::synth::recipes {

struct TuningSpec {
  bool present = false;
  std::string scenario;                                  ///< "" = the first
  enum class Robust { nominal, vertices, samples } robust = Robust::nominal;
  bool worst = true;                                     ///< aggregate: worst case (true) or mean
  std::size_t samples = 8;                               ///< for Robust::samples
  std::uint64_t seed = 1;
  std::vector<std::pair<std::string, double>> objective;  ///< (metric, weight > 0)
  std::vector<tune::TunableParameter> gains;              ///< initial filled by the recipe
  tune::TuningOptions options;
};

/// The robust set's points (parameter maps for the sample evaluator).
std::vector<std::map<std::string, double>> tuning_points(const TuningSpec& tuning, const verify::UncertaintySet& set);

/// Σ weight × metric of one sample (NaN if a metric is missing).
double tuning_objective(const TuningSpec& tuning, const verify::SampleOutcome& outcome);

/// The tuning tables (gains before/after, objective, trace) and a note into the report.
void add_tuning_to_report(emit::Report& report, const TuningSpec& tuning, const tune::TuningResult& result);

/// Side by side, the design file's values and the tuned ones on the same scenarios and the same
/// campaign: every scenario metric of `tuned` next to the same metric of `design_file`, and
/// the campaign's p50 / p95 / max per metric (when both reports have a campaign table).
emit::Table tuning_comparison(const emit::Report& design_file, const emit::Report& tuned);

/// The end of design_<recipe> with a [tuning] table: `design_file_run` is the full run (with
/// its scenarios and campaign) of the design file's values, `tuned_run` the same for the tuned
/// values (ignored when the search found no feasible point). Returns the tuned run with the
/// tuning tables and the comparison; or, with no feasible point, the design file's run with
/// the tuning tables and the refusal "tuning: no feasible point (…)" (so nothing is emitted).
RecipeOutcome conclude_tuning(const TuningSpec& tuning, const tune::TuningResult& result, RecipeOutcome design_file_run,
                              RecipeOutcome tuned_run);

/// design_<recipe> for a recipe with a [tuning] table: runs `design(spec)` as is when the
/// table is absent, else `search(spec)` (a pair of the TuningResult and the tuned spec, e.g.
/// tune_design's) and both full runs, concluded by conclude_tuning.
template <class Spec, class Search, class Design>
RecipeOutcome design_with_tuning(const Spec& spec, const TuningSpec& tuning, Search search, Design design) {
  if (!tuning.present) return design(spec);
  auto [result, tuned] = search(spec);
  RecipeOutcome design_file_run = design(spec);
  RecipeOutcome tuned_run = result.best.empty() ? RecipeOutcome{} : design(tuned);
  return conclude_tuning(tuning, result, std::move(design_file_run), std::move(tuned_run));
}

/// The tuning loop of a recipe: for each candidate x, the spec with x set (`set_value(spec,
/// name, value)`), its certificates (`choose(spec)` must pass: a hard constraint), then the
/// sample evaluator (`evaluator(spec, gains, scenario)`) at every point of the robust set
/// (every sample must pass its requirements: a hard constraint), aggregated worst or mean.
/// Returns the search result and the spec with the best feasible values (the input if none).
template <class Spec, class SetValue, class Choose, class Evaluator>
std::pair<tune::TuningResult, Spec> tune_design(const Spec& spec, const TuningSpec& t, const verify::UncertaintySet& set,
                                                SetValue set_value, Choose choose, Evaluator evaluator) {
  const std::vector<std::map<std::string, double>> points = tuning_points(t, set);
  const auto with = [&](const std::vector<double>& x) {
    Spec s = spec;
    for (std::size_t i = 0; i < x.size(); ++i) set_value(s, t.gains[i].name, x[i]);
    return s;
  };
  const auto objective = [&](const std::vector<double>& x) {
    tune::TuningEvaluation e;
    const Spec s = with(x);
    const auto chosen = choose(s);
    if (!chosen.pass) {
      e.reason = chosen.failures.empty() ? "a certificate fails" : chosen.failures.front();
      return e;
    }
    const verify::SampleEvaluator sample = evaluator(s, chosen.gains, t.scenario);
    double agg = t.worst ? -HUGE_VAL : 0.0;
    for (std::size_t k = 0; k < points.size(); ++k) {
      const verify::SampleOutcome o = sample(k, points[k]);
      if (!o.ok || !o.pass) {
        e.reason = o.failure;
        return e;
      }
      const double f = tuning_objective(t, o);
      agg = t.worst ? std::max(agg, f) : agg + f / static_cast<double>(points.size());
    }
    e.feasible = std::isfinite(agg);
    e.objective = agg;
    if (!e.feasible) e.reason = "an objective metric is missing or not finite";
    return e;
  };
  tune::TuningResult result = tune::tune(t.gains, objective, t.options);
  Spec tuned = result.best.empty() ? spec : with(result.best);
  return {std::move(result), std::move(tuned)};
}

}  // namespace smc::synth::recipes
