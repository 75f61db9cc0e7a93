// Shared recipe pieces (recipe_common.hpp).
#include "recipe_common.hpp"

#include "smc/runtime/version.hpp"

namespace smc::synth::recipes::detail {

void add_certificate(RecipeOutcome& out, const Cert& c) {
  emit::Certificate rc;
  rc.name = c.name;
  rc.method = c.method;
  rc.holds = c.holds;
  rc.margin = c.margin;
  rc.unit = c.unit;
  rc.detail = c.detail;
  out.report.certificates.push_back(rc);
  out.gains.certificates.push_back({c.name, c.method, c.holds, c.margin, c.detail});
  if (!c.holds) out.failures.push_back("certificate fails: " + c.name + " (" + c.detail + ")");
}

void record_requirement_checks(emit::Scenario& scenario, const std::vector<verify::RequirementCheck>& checks,
                               std::string (*unit_of)(const std::string&), std::vector<std::string>& failures) {
  for (const auto& c : checks) {
    scenario.requirements.push_back(emit::Requirement::from(c, unit_of(c.requirement.metric)));
    if (!c.holds) failures.push_back("scenario " + scenario.name + ": requirement fails: " + c.summary());
  }
}

void stamp_provenance(RecipeOutcome& out, const std::string& design_path, const std::string& design_sha256,
                      const std::string& system, const std::string& recipe_description) {
  emit::GainSet& gs = out.gains;
  gs.provenance.tool_version = smc::runtime::kVersionString;
  gs.provenance.design_file = design_path;
  gs.provenance.design_sha256 = design_sha256;
  gs.provenance.date = emit::provenance_date();
  emit::Report& rep = out.report;
  rep.title = "smcsynth design report: " + system;
  rep.system = system;
  rep.recipe = recipe_description;
  rep.provenance.tool_version = gs.provenance.tool_version;
  rep.provenance.design_file = design_path;
  rep.provenance.design_hash = "sha256:" + design_sha256;
  rep.provenance.gains_hash = "sha256:" + gs.gains_sha256();
  rep.provenance.date = gs.provenance.date;
}

void reject_failing_recorded_certificates(RecipeOutcome& out, const emit::GainSet& given) {
  for (const auto& c : given.certificates) {
    if (!c.holds) out.failures.push_back("the gain file records a failing certificate: " + c.name);
  }
}

void conclude(RecipeOutcome& out) {
  for (const auto& f : out.failures) out.report.failures.push_back(f);
  const auto verdict = emit::assess(out.report);
  out.pass = verdict.pass && out.failures.empty();
}

std::vector<verify::Requirement> read_requirement_checks(const design::TomlDocument& doc,
                                                         const design::TomlSection& section, const std::string& path) {
  std::vector<verify::Requirement> out;
  const toml::array* arr = doc.table->at_path(path).as_array();
  if (arr == nullptr) section.fail("checks", "expected an array of strings like \"settling_time <= 1.5\"");
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const auto* str = arr->get(i)->as_string();
    if (str == nullptr) section.fail("checks", "entry " + std::to_string(i) + ": expected a string");
    try {
      out.push_back(verify::Requirement::parse(str->get()));
    } catch (const std::invalid_argument& e) {
      section.fail("checks", "entry " + std::to_string(i) + ": " + e.what());
    }
  }
  return out;
}

emit::Series values_series(const verify::TimeSeries& ts, const std::vector<double>& values, const std::string& label,
                           double scale) {
  emit::Series s;
  s.label = label;
  s.x = ts.time;
  s.y.reserve(values.size());
  for (double v : values) s.y.push_back(v * scale);
  return s;
}

emit::Series column_series(const verify::TimeSeries& ts, const std::string& column, const std::string& label,
                           double scale) {
  const auto* c = ts.column(column);
  if (c == nullptr) {
    emit::Series empty;
    empty.label = label;
    return empty;
  }
  return values_series(ts, *c, label, scale);
}

emit::Plot time_plot(const std::string& title, const std::string& y_label, std::vector<emit::Series> series) {
  emit::Plot p;
  p.title = title;
  p.x_label = "time [s]";
  p.y_label = y_label;
  p.series = std::move(series);
  return p;
}

}  // namespace smc::synth::recipes::detail
