// Robustness campaigns common to every recipe (recipes/campaign.hpp).
#include "smc/synth/recipes/campaign.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "../format_number.hpp"

namespace smc::synth::recipes {
namespace {

std::string num(double v) { return std::isnan(v) ? std::string("-") : synth::detail::format_number(v); }

std::string parameters_text(const std::map<std::string, double>& p) {
  std::string s;
  for (const auto& [k, v] : p) s += (s.empty() ? "" : ", ") + k + " = " + num(v);
  return s;
}

nlohmann::ordered_json finite_or_null(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

}  // namespace

std::map<std::string, double> apply_sample_parameters(verify::Scenario& s, const std::map<std::string, double>& p) {
  std::map<std::string, double> rest;
  for (const auto& [name, value] : p) {
    if (name.rfind("plant.", 0) == 0) {
      s.parameter_overrides[name.substr(6)] = value;
    } else if (name == "scenario.noise_std") {
      s.noise_std = value;
    } else if (name == "scenario.quantization_step") {
      s.quantization_step = value;
    } else if (name == "scenario.input_delay") {
      s.input_delay = value;
    } else if (name == "scenario.sensor_delay") {
      s.sensor_delay = value;
    } else if (name == "scenario.disturbance") {
      s.disturbance = verify::Signal::constant(value);
    } else if (name.rfind("scenario.", 0) == 0) {
      throw std::invalid_argument("campaign parameter '" + name +
                                  "': unknown scenario field (known: scenario.noise_std, scenario.quantization_step, "
                                  "scenario.input_delay, scenario.sensor_delay, scenario.disturbance)");
    } else {
      rest[name] = value;
    }
  }
  return rest;
}

verify::SampleOutcome sample_outcome(bool simulation_ok, const std::string& simulation_message,
                                     const verify::MetricTable& table,
                                     const std::vector<verify::RequirementCheck>& checks) {
  verify::SampleOutcome o;
  o.ok = simulation_ok;
  if (!simulation_ok) {
    o.pass = false;
    o.failure = "simulation failed: " + simulation_message;
    return o;
  }
  o.metrics = table.entries;
  double worst = HUGE_VAL;
  for (const auto& c : checks) {
    // Relative margins where they exist; a check against a zero limit (e.g. layer_exits <= 0)
    // has none: it counts only when it fails (below every relative margin), so that the
    // worst-case search sees an informative objective.
    double m = c.relative_margin;
    if (!std::isfinite(m)) {
      if (c.holds) continue;
      m = std::isnan(c.margin) ? -HUGE_VAL : -1.0 - std::abs(c.margin);
    }
    worst = std::min(worst, m);
    if (!c.holds && o.pass) {
      o.pass = false;
      o.failure = c.summary();
    }
  }
  o.min_margin = std::isinf(worst) && worst > 0.0 ? std::numeric_limits<double>::quiet_NaN() : worst;
  return o;
}

CampaignRun run_campaign_study(const CampaignSpec& spec, const verify::SampleEvaluator& evaluator, std::size_t samples,
                               unsigned threads, std::uint64_t seed, bool worst_case, bool progress) {
  CampaignRun run;
  run.scenario = spec.scenario;
  verify::CampaignOptions o;
  o.samples = samples;
  o.threads = threads;
  o.seed = seed;
  o.keep_worst = spec.keep_worst;
  o.progress = progress;
  run.campaign = verify::run_campaign(spec.set, evaluator, o);
  if (spec.max_failure_probability && run.campaign.failure_upper_bound > *spec.max_failure_probability) {
    run.failures.push_back("campaign: failure probability <= " + num(run.campaign.failure_upper_bound) +
                           " (95 % Clopper-Pearson, " + std::to_string(run.campaign.failed) + " of " +
                           std::to_string(run.campaign.samples) + " samples failed) exceeds max_failure_probability = " +
                           num(*spec.max_failure_probability));
  }
  if (worst_case) {
    verify::WorstCaseOptions w;
    // The budget is the total: half global, the rest shared by the local starts (the global
    // best and up to three of the campaign's worst samples).
    for (const auto& s : run.campaign.worst) w.starts.push_back(s.parameters);
    if (w.starts.size() > 3) w.starts.resize(3);
    w.global_evaluations = spec.worst_case_evaluations / 2;
    w.local_evaluations = std::max<std::size_t>(1, (spec.worst_case_evaluations - w.global_evaluations) / (1 + w.starts.size()));
    run.worst_case = verify::find_worst_case(spec.set, evaluator, w);
    if (run.worst_case->status == verify::WorstCaseStatus::counterexample_found) {
      run.failures.push_back("worst-case search: counterexample at " + parameters_text(run.worst_case->parameters) +
                             " (margin " + num(run.worst_case->min_margin) + ": " + run.worst_case->failure + ")");
    }
  }
  return run;
}

void add_campaign_to_report(emit::Report& report, const CampaignRun& run, std::vector<std::string>& failures) {
  const verify::CampaignResult& c = run.campaign;
  report.notes.push_back("Campaign on scenario " + run.scenario + ": " + c.summary() + ".");
  emit::Table stats;
  stats.caption = "Monte Carlo campaign (scenario " + run.scenario + "): " + std::to_string(c.samples) + " samples, " +
                  std::to_string(c.passed) + " pass; failure probability <= " + num(c.failure_upper_bound) +
                  " (95 % Clopper-Pearson)";
  stats.header = {"metric", "mean", "std", "min", "p05", "p50", "p95", "p99", "max"};
  for (const auto& m : c.metrics) {
    stats.rows.push_back({m.name, num(m.mean), num(m.std_dev), num(m.min), num(m.p05), num(m.p50), num(m.p95),
                          num(m.p99), num(m.max)});
  }
  report.comparisons.push_back(stats);
  emit::Table worst;
  worst.caption = "Campaign: the worst samples (smallest requirement margin)";
  worst.header = {"sample", "margin", "verdict", "parameters"};
  for (const auto& w : c.worst) {
    worst.rows.push_back({std::to_string(w.index), num(w.min_margin),
                          !w.ok ? "simulation failed" : (w.pass ? "pass" : "FAIL: " + w.failure),
                          parameters_text(w.parameters)});
  }
  report.comparisons.push_back(worst);
  if (run.worst_case) {
    const verify::WorstCaseResult& w = *run.worst_case;
    report.notes.push_back("Worst-case search (DIRECT-L then BOBYQA from the campaign's worst samples): " + w.summary() +
                           "; worst point " + parameters_text(w.parameters) + ".");
    emit::Table trace;
    trace.caption = "Worst-case search: convergence trace";
    trace.header = {"evaluation", "best margin"};
    for (const auto& [k, m] : w.trace) trace.rows.push_back({std::to_string(k), num(m)});
    report.comparisons.push_back(trace);
  }
  for (const auto& f : run.failures) failures.push_back(f);
}

std::string campaign_json(const CampaignRun& run) {
  const verify::CampaignResult& c = run.campaign;
  nlohmann::ordered_json j;
  j["schema"] = "smcsynth.campaign/1";
  j["scenario"] = run.scenario;
  j["samples"] = c.samples;
  j["passed"] = c.passed;
  j["failed"] = c.failed;
  j["simulation_failures"] = c.simulation_failures;
  j["pass_rate"] = c.pass_rate;
  j["failure_upper_bound"] = c.failure_upper_bound;
  j["failure_lower_bound"] = c.failure_lower_bound;
  j["confidence"] = c.confidence;
  j["threads"] = c.threads_used;
  j["seconds"] = c.seconds;
  auto& metrics = j["metrics"] = nlohmann::ordered_json::array();
  for (const auto& m : c.metrics) {
    metrics.push_back({{"name", m.name}, {"count", m.count}, {"non_finite", m.non_finite}, {"mean", finite_or_null(m.mean)},
                       {"std_dev", finite_or_null(m.std_dev)}, {"min", finite_or_null(m.min)}, {"p05", finite_or_null(m.p05)},
                       {"p50", finite_or_null(m.p50)}, {"p95", finite_or_null(m.p95)}, {"p99", finite_or_null(m.p99)},
                       {"max", finite_or_null(m.max)}});
  }
  auto& worst = j["worst"] = nlohmann::ordered_json::array();
  for (const auto& w : c.worst) {
    nlohmann::ordered_json s = {{"index", w.index}, {"ok", w.ok}, {"pass", w.pass},
                                {"min_margin", finite_or_null(w.min_margin)}, {"failure", w.failure}};
    for (const auto& [k, v] : w.parameters) s["parameters"][k] = v;
    worst.push_back(s);
  }
  if (run.worst_case) {
    const auto& w = *run.worst_case;
    nlohmann::ordered_json s = {{"status", verify::to_string(w.status)}, {"min_margin", finite_or_null(w.min_margin)},
                                {"pass", w.pass}, {"failure", w.failure}, {"evaluations", w.evaluations}};
    for (const auto& [k, v] : w.parameters) s["parameters"][k] = v;
    j["worst_case"] = s;
  }
  return j.dump(2) + "\n";
}

std::string campaign_markdown(const CampaignRun& run) {
  emit::Report report;
  std::vector<std::string> failures;
  add_campaign_to_report(report, run, failures);
  std::ostringstream md;
  md << "# Campaign (scenario " << run.scenario << ")\n\n";
  for (const auto& n : report.notes) md << "- " << n << "\n";
  for (const auto& f : failures) md << "- **" << f << "**\n";
  for (const auto& t : report.comparisons) {
    md << "\n" << t.caption << "\n\n|";
    for (const auto& h : t.header) md << " " << h << " |";
    md << "\n|";
    for (std::size_t i = 0; i < t.header.size(); ++i) md << "---|";
    md << "\n";
    for (const auto& r : t.rows) {
      md << "|";
      for (const auto& cell : r) md << " " << cell << " |";
      md << "\n";
    }
  }
  return md.str();
}

std::string worst_parameters_json(const CampaignRun& run) {
  nlohmann::ordered_json j;
  j["schema"] = "smcsynth.parameters/1";
  j["scenario"] = run.scenario;
  const bool search = run.worst_case.has_value();
  const std::map<std::string, double>* p = search ? &run.worst_case->parameters
                                                  : (run.campaign.worst.empty() ? nullptr : &run.campaign.worst.front().parameters);
  j["source"] = search ? "worst-case search" : "campaign's worst sample";
  j["min_margin"] = finite_or_null(search ? run.worst_case->min_margin
                                          : (run.campaign.worst.empty() ? std::numeric_limits<double>::quiet_NaN() : run.campaign.worst.front().min_margin));
  j["parameters"] = nlohmann::ordered_json::object();
  if (p != nullptr) {
    for (const auto& [k, v] : *p) j["parameters"][k] = v;
  }
  return j.dump(2) + "\n";
}

std::map<std::string, double> load_parameters_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path + ": cannot read the parameter file");
  std::stringstream ss;
  ss << in.rdbuf();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(ss.str());
  } catch (const nlohmann::json::parse_error&) {
    throw std::invalid_argument(path + ": not valid JSON (expected {\"parameters\": {name: number}})");
  }
  if (!j.is_object() || !j.contains("parameters") || !j["parameters"].is_object()) {
    throw std::invalid_argument(path + ": expected an object with \"parameters\": {name: number}");
  }
  std::map<std::string, double> out;
  for (auto it = j["parameters"].begin(); it != j["parameters"].end(); ++it) {
    if (!it.value().is_number()) throw std::invalid_argument(path + ": parameters." + it.key() + ": expected a number");
    const double v = it.value().get<double>();
    if (!std::isfinite(v)) throw std::invalid_argument(path + ": parameters." + it.key() + ": expected a finite number");
    out[it.key()] = v;
  }
  return out;
}

}  // namespace smc::synth::recipes
