// Shared recipe pieces (recipe_common.hpp).
#include "recipe_common.hpp"

#include "smc/runtime/version.hpp"

#include <algorithm>
#include <cmath>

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

namespace smc::synth::recipes::detail {

CampaignSpec read_campaign_section(const design::TomlSection& root,
                                   const std::function<void(const std::map<std::string, double>&)>& check_plant,
                                   const std::vector<std::string>& scenarios, const std::vector<std::string>& extra) {
  CampaignSpec spec;
  const auto c = root.table("campaign");
  if (!c) return spec;
  spec.present = true;
  spec.samples = c->has("samples") ? static_cast<std::size_t>(c->in_range("samples", 0.0, 1e9, false, false)) : 0;
  if (c->has("seed")) spec.seed = static_cast<std::uint64_t>(c->in_range("seed", 0.0, 9.007199254740992e15, false, false));
  if (c->has("threads")) spec.threads = static_cast<unsigned>(c->in_range("threads", 0.0, 1024.0, false, false));
  if (c->has("keep_worst")) spec.keep_worst = static_cast<std::size_t>(c->in_range("keep_worst", 0.0, 1000.0, false, false));
  if (c->has("scenario")) {
    spec.scenario = c->choice("scenario", scenarios);
  } else if (!scenarios.empty()) {
    spec.scenario = scenarios.front();
  }
  if (c->has("max_failure_probability")) {
    spec.max_failure_probability = c->in_range("max_failure_probability", 0.0, 1.0, true, false);
  }
  spec.worst_case = c->boolean_or("worst_case", false);
  if (c->has("worst_case_evaluations")) {
    spec.worst_case_evaluations = static_cast<std::size_t>(c->in_range("worst_case_evaluations", 2.0, 1e6, false, false));
  }
  const auto params = c->tables("parameter");
  for (std::size_t i = 0; i < params.size(); ++i) {
    const auto& t = params[i];
    const std::string name = t.string("name");
    const bool known = name.rfind("plant.", 0) == 0 || name.rfind("scenario.", 0) == 0 ||
                       std::find(extra.begin(), extra.end(), name) != extra.end();
    if (!known) {
      std::string list;
      for (const auto& e : extra) list += ", " + e;
      t.fail("name", "expected plant.<override key>, scenario.<field>" + list + "; got '" + name + "'");
    }
    const std::string kind = t.choice("distribution", {"uniform", "normal", "fixed"});
    verify::UncertainParameter q;
    if (kind == "uniform") {
      q = verify::UncertainParameter::uniform(name, t.number("low"), t.number("high"));
    } else if (kind == "normal") {
      q = verify::UncertainParameter::normal(name, t.number("mean"), t.positive("std_dev"),
                                             t.number_or("low", -HUGE_VAL), t.number_or("high", HUGE_VAL));
    } else {
      q = verify::UncertainParameter::fixed(name, t.number("value"));
    }
    t.finish();
    try {
      q.validate();
    } catch (const std::invalid_argument& e) {
      t.fail(kind == "fixed" ? "value" : "high", e.what());
    }
    spec.set.parameters.push_back(q);
  }
  for (const auto& v : c->tables("vertex")) {
    spec.set.vertices.push_back(v.number_map("values"));
    v.finish();
  }
  c->finish();
  try {
    spec.set.validate();
  } catch (const std::invalid_argument& e) {
    c->fail("parameter", e.what());
  }
  if (spec.samples > 0 && spec.set.parameters.empty()) {
    c->fail("samples", "a campaign needs at least one [[campaign.parameter]]");
  }
  // Every plant parameter at its nominal value and at its bounds must configure the plant, and
  // every scenario field must be one the campaign knows.
  const auto plant_part = [](const std::map<std::string, double>& p) {
    std::map<std::string, double> o;
    for (const auto& [k, v] : p) {
      if (k.rfind("plant.", 0) == 0) o[k.substr(6)] = v;
    }
    return o;
  };
  try {
    std::map<std::string, double> nominal = spec.set.nominal();
    verify::Scenario probe;
    (void)apply_sample_parameters(probe, nominal);
    check_plant(plant_part(nominal));
    for (const auto& q : spec.set.parameters) {
      if (q.name.rfind("plant.", 0) != 0 || q.distribution != verify::UncertainParameter::Distribution::uniform) continue;
      for (double v : {q.low, q.high}) {
        auto p = nominal;
        p[q.name] = v;
        check_plant(plant_part(p));
      }
    }
  } catch (const std::invalid_argument& e) {
    c->fail("parameter", e.what());
  }
  return spec;
}

void run_design_campaign(const CampaignSpec& spec, const verify::SampleEvaluator& evaluator, emit::Report& report,
                         std::vector<std::string>& failures) {
  if (spec.samples == 0 && !spec.worst_case) return;
  CampaignSpec s = spec;
  const CampaignRun run = spec.samples > 0
                              ? run_campaign_study(s, evaluator, spec.samples, spec.threads, spec.seed, spec.worst_case, false)
                              : run_campaign_study(s, evaluator, 1, spec.threads, spec.seed, spec.worst_case, false);
  add_campaign_to_report(report, run, failures);
}

TuningSpec read_tuning_section(const design::TomlSection& root, const std::vector<std::string>& tunable,
                               const std::vector<std::string>& scenarios) {
  TuningSpec spec;
  const auto t = root.table("tuning");
  if (!t) return spec;
  spec.present = true;
  spec.scenario = t->has("scenario") ? t->choice("scenario", scenarios) : (scenarios.empty() ? "" : scenarios.front());
  const std::string robust = t->choice_or("robust", {"nominal", "vertices", "samples"}, "nominal");
  spec.robust = robust == "vertices" ? TuningSpec::Robust::vertices
                : robust == "samples" ? TuningSpec::Robust::samples
                                      : TuningSpec::Robust::nominal;
  spec.worst = t->choice_or("aggregate", {"worst", "mean"}, "worst") == "worst";
  if (t->has("samples")) spec.samples = static_cast<std::size_t>(t->in_range("samples", 1.0, 1e4, false, false));
  if (t->has("seed")) spec.seed = static_cast<std::uint64_t>(t->in_range("seed", 0.0, 9.007199254740992e15, false, false));
  if (t->has("global_evaluations")) {
    spec.options.global_evaluations = static_cast<std::size_t>(t->in_range("global_evaluations", 0.0, 1e6, false, false));
  }
  if (t->has("local_evaluations")) {
    spec.options.local_evaluations = static_cast<std::size_t>(t->in_range("local_evaluations", 0.0, 1e6, false, false));
  }
  if (t->has("max_seconds")) spec.options.max_seconds = t->in_range("max_seconds", 0.0, 1e6, true, false, "[s]");
  for (const auto& [metric, weight] : t->number_map("objective")) {
    if (!(weight > 0.0)) t->fail("objective", "weight of '" + metric + "' must be > 0");
    spec.objective.emplace_back(metric, weight);
  }
  if (spec.objective.empty()) t->fail("objective", "expected { metric = weight, ... }, e.g. { rms_error = 1.0 }");
  for (const auto& g : t->tables("gain")) {
    tune::TunableParameter p;
    p.name = g.choice("name", tunable);
    p.low = g.number("low");
    p.high = g.number("high");
    if (!(p.low < p.high)) g.fail("high", "expected low < high");
    g.finish();
    spec.gains.push_back(p);
  }
  if (spec.gains.empty()) t->fail("gain", "at least one [[tuning.gain]] (name, low, high) is required");
  t->finish();
  try {
    spec.options.validate();
  } catch (const std::invalid_argument& e) {
    t->fail("global_evaluations", e.what());
  }
  return spec;
}

}  // namespace smc::synth::recipes::detail
