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
// A recipe may accept more (its header says which).
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "smc/synth/emit/report.hpp"
#include "smc/verify/campaign.hpp"
#include "smc/verify/scenario.hpp"
#include "smc/verify/uncertainty.hpp"
#include "smc/verify/worst_case.hpp"

namespace smc::synth::recipes {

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

/// Runs `samples` samples (and the worst-case search if `worst_case`) of `evaluator`.
CampaignRun run_campaign_study(const CampaignSpec& spec, const verify::SampleEvaluator& evaluator,
                               std::size_t samples, unsigned threads, std::uint64_t seed, bool worst_case,
                               bool progress);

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

}  // namespace smc::synth::recipes
