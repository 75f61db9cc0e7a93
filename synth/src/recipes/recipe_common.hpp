#pragma once
// Pieces every recipe shares: certificates in both forms (report and gain file), the
// provenance stamp, the verdict, the requirement checks of a design file and the time plots.
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "../design/toml_reader.hpp"
#include "smc/synth/emit/report.hpp"
#include "smc/synth/recipes/campaign.hpp"
#include "smc/synth/recipes/outcome.hpp"
#include "smc/synth/recipes/tuning.hpp"
#include "smc/verify/requirement.hpp"
#include "smc/verify/time_series.hpp"

namespace smc::synth::recipes::detail {

/// A certificate in both forms (report and gain file).
struct Cert {
  std::string name, method, unit, detail;  ///< unit: of the margin ("" = relative)
  bool holds = false;
  double margin = std::numeric_limits<double>::quiet_NaN();
};

/// Adds `c` to the report and the gain set; a failing one also to the failures.
void add_certificate(RecipeOutcome& out, const Cert& c);

/// Tool version, design file, its hash and the date on the gain set (whose gains must be
/// filled already: their hash goes into the report), and the report's header.
void stamp_provenance(RecipeOutcome& out, const std::string& design_path, const std::string& design_sha256,
                      const std::string& system, const std::string& recipe_description);

/// Gain-file certificates that do not hold become failures (a re-check never overrides them).
void reject_failing_recorded_certificates(RecipeOutcome& out, const emit::GainSet& given);

/// The recipe's failures into the report, then the verdict: pass iff the report passes and
/// there is no failure.
void conclude(RecipeOutcome& out);

/// `checks = ["metric <= value", …]` of `section` at the TOML path `path` (e.g.
/// "requirements.checks"); errors name the entry.
std::vector<verify::Requirement> read_requirement_checks(const design::TomlDocument& doc,
                                                         const design::TomlSection& section, const std::string& path);

/// The checks (verify::check_requirements) into the report's scenario (with the unit `unit_of(metric)`), each failing one
/// also into `failures` as "scenario <name>: requirement fails: …".
void record_requirement_checks(emit::Scenario& scenario, const std::vector<verify::RequirementCheck>& checks,
                               std::string (*unit_of)(const std::string&), std::vector<std::string>& failures);

/// The optional [campaign] table (docs/campaigns.md). `check_plant` is called with plant
/// overrides (the nominal point and each parameter at its bounds) and must throw
/// std::invalid_argument for an unknown key or an impossible value; `scenarios` are the
/// design's scenario names; `extra` the recipe-specific parameter names it accepts.
CampaignSpec read_campaign_section(const design::TomlSection& root,
                                   const std::function<void(const std::map<std::string, double>&)>& check_plant,
                                   const std::vector<std::string>& scenarios, const std::vector<std::string>& extra = {});

/// The campaign of `synth design` (if the design asks for samples) into the report and failures.
void run_design_campaign(const CampaignSpec& spec, const verify::SampleEvaluator& evaluator, emit::Report& report,
                         std::vector<std::string>& failures);

/// The optional [tuning] table (recipes/tuning.hpp): `tunable` lists the design values the
/// recipe can set (the gains' `initial` is left 0 for the recipe to fill).
TuningSpec read_tuning_section(const design::TomlSection& root, const std::vector<std::string>& tunable,
                               const std::vector<std::string>& scenarios);

/// A time series column (× scale) as a plot series; empty if the column does not exist.
emit::Series column_series(const verify::TimeSeries& ts, const std::string& column, const std::string& label,
                           double scale = 1.0);
/// Values on the series' time axis (× scale) as a plot series.
emit::Series values_series(const verify::TimeSeries& ts, const std::vector<double>& values, const std::string& label,
                           double scale = 1.0);
/// A plot against "time [s]".
emit::Plot time_plot(const std::string& title, const std::string& y_label, std::vector<emit::Series> series);

}  // namespace smc::synth::recipes::detail
