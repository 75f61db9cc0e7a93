#pragma once
// Robustness campaigns of a designed gain set, common to every recipe: the design file's
// [campaign] table (an uncertainty set over plant overrides and scenario fields, the sample
// count, the seed), the Monte Carlo run (verify/campaign.hpp), the worst-case search
// (verify/worst_case.hpp) started from the campaign's worst samples, and their report.
//
// Parameter names (docs/campaigns.md):
//   plant.<key>          a plant override of the recipe's adapter (e.g. plant.mass)
//   scenario.noise_std, scenario.quantization_step, scenario.input_delay, scenario.sensor_delay
//                        the verify::Scenario fields of the same name
//   scenario.disturbance a constant disturbance replacing the scenario's (the plant's units)
//   scenario.disturbance_scale          multiplies the scenario's disturbance (all its values)
//   scenario.disturbance_step, scenario.disturbance_step_time
//                        a step of that size added at that time [s] (time default 0)
//   scenario.disturbance_sine_amplitude, scenario.disturbance_sine_frequency [Hz],
//   scenario.disturbance_sine_phase [rad], scenario.disturbance_sine_start [s]
//                        a sinusoid added to the disturbance (frequency required with an
//                        amplitude; phase and start default 0)
// They compose in that order: replace, scale, then add the step and the sinusoid.
// A recipe may accept more (its header says which).
//
// Envelopes: every recipe's evaluator reports the tracking error e = reference − output of
// its run on kEnvelopePoints points evenly spread over the run (a fraction of the duration,
// scaled back to seconds by the run's end time); the campaign keeps its pointwise min, max
// and mean (verify::Envelope) and the report draws them.
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "smc/synth/emit/report.hpp"
#include "smc/verify/campaign.hpp"
#include "smc/verify/scenario.hpp"
#include "smc/verify/time_series.hpp"
#include "smc/verify/uncertainty.hpp"
#include "smc/verify/worst_case.hpp"

namespace smc::synth::recipes {

/// Points of the campaign envelope's grid (fractions 0, 1/200, …, 1 of the run).
inline constexpr std::size_t kEnvelopePoints = 201;
/// The grid itself: k / (kEnvelopePoints − 1).
std::vector<double> envelope_grid();

struct CampaignSpec {
  bool present = false;              ///< a [campaign] table was given
  std::size_t samples = 0;           ///< samples run by `synth design` (0: none; `synth campaign` has its own)
  std::uint64_t seed = 1;
  unsigned threads = 0;              ///< 0: every core
  std::size_t keep_worst = 5;
  std::string scenario;              ///< the scenario sampled ("" = the first)
  verify::UncertaintySet set;
  std::optional<double> max_failure_probability;  ///< refuse if the Clopper–Pearson bound exceeds it
  bool worst_case = false;           ///< run the worst-case search too (design refuses on a counterexample)
  std::size_t worst_case_evaluations = 200;       ///< global + local budget
};

/// What a campaign (and optionally the worst-case search) found.
struct CampaignRun {
  verify::CampaignResult campaign;
  std::optional<verify::WorstCaseResult> worst_case;
  std::string scenario;
  std::vector<std::string> failures;  ///< reasons to refuse the gains (bound exceeded, counterexample)
};

/// Runs `samples` samples (and the worst-case search if `worst_case`) of `evaluator`. With an
/// `exchange` (several processes, verify/sample_exchange.hpp) the samples and the worst-case
/// search are shared, and only rank 0's run holds the statistics and the merged worst case
/// (campaign.reduced, worst_case->reduced).
CampaignRun run_campaign_study(const CampaignSpec& spec, const verify::SampleEvaluator& evaluator,
                               std::size_t samples, unsigned threads, std::uint64_t seed, bool worst_case,
                               bool progress, verify::SampleExchange* exchange = nullptr);

/// Tables (statistics, worst samples, worst case) and notes in the report; failures appended.
void add_campaign_to_report(emit::Report& report, const CampaignRun& run, std::vector<std::string>& failures);

/// campaign.json: the statistics, the worst samples and the worst case (machine-readable).
std::string campaign_json(const CampaignRun& run);
/// campaign.md: the summary, the statistics and the worst samples as Markdown tables.
std::string campaign_markdown(const CampaignRun& run);
/// worst.json: the worst parameter vector found ({"parameters": {...}, "min_margin": …}),
/// what `synth simulate FILE --params worst.json` reads back.
std::string worst_parameters_json(const CampaignRun& run);
/// Reads a worst.json (or any {"parameters": {name: number}} file). Throws
/// std::invalid_argument "<path>: …".
std::map<std::string, double> load_parameters_json(const std::string& path);

/// Applies a sample's "plant.*" and "scenario.*" parameters to a scenario; returns the others
/// (recipe-specific). Throws std::invalid_argument for an unknown "scenario.*" field.
std::map<std::string, double> apply_sample_parameters(verify::Scenario& scenario,
                                                      const std::map<std::string, double>& parameters);

/// A run's outcome as a campaign sample: ok = the simulation succeeded, pass = every check
/// holds, min_margin = the smallest relative margin, metrics = the table.
verify::SampleOutcome sample_outcome(bool simulation_ok, const std::string& simulation_message,
                                     const verify::MetricTable& table,
                                     const std::vector<verify::RequirementCheck>& checks);
/// The same, plus the envelope signal: the tracking error reference − output of `series`
/// linearly interpolated at u · t_end for u on envelope_grid() (t_end = the last sample's
/// time, the time scale). A series without samples, with a non-finite or non-positive end
/// time, or whose reference/output columns are not filled adds no envelope. Also adds the
/// metrics "ise" and "itae" (tracking_error_integrals) unless the table has them, so that
/// every recipe's tuning objective and campaign statistics can use them.
verify::SampleOutcome sample_outcome(bool simulation_ok, const std::string& simulation_message,
                                     const verify::MetricTable& table,
                                     const std::vector<verify::RequirementCheck>& checks,
                                     const verify::TimeSeries& series);
/// ISE = ∫ e² dt and ITAE = ∫ t |e| dt of the tracking error e = reference − output over the
/// run (trapezoidal rule on the series' samples); NaN for fewer than two samples or
/// inconsistent columns.
std::pair<double, double> tracking_error_integrals(const verify::TimeSeries& series);
/// The tracking-error envelope of a series on envelope_grid() (empty if it has none, see above).
std::vector<double> tracking_error_envelope(const verify::TimeSeries& series);

}  // namespace smc::synth::recipes
