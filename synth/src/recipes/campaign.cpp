// Robustness campaigns common to every recipe (recipes/campaign.hpp).
#include "smc/synth/recipes/campaign.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <optional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <utility>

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

namespace {

/// The disturbance-shape parameters of a sample (recipes/campaign.hpp), composed in order.
struct DisturbanceShape {
  std::optional<double> replace, scale, step, step_time, sine_amplitude, sine_frequency, sine_phase, sine_start;
  bool any() const { return replace || scale || step || step_time || sine_amplitude || sine_frequency || sine_phase || sine_start; }
};

std::optional<double>* shape_field(DisturbanceShape& d, const std::string& name) {
  if (name == "scenario.disturbance") return &d.replace;
  if (name == "scenario.disturbance_scale") return &d.scale;
  if (name == "scenario.disturbance_step") return &d.step;
  if (name == "scenario.disturbance_step_time") return &d.step_time;
  if (name == "scenario.disturbance_sine_amplitude") return &d.sine_amplitude;
  if (name == "scenario.disturbance_sine_frequency") return &d.sine_frequency;
  if (name == "scenario.disturbance_sine_phase") return &d.sine_phase;
  if (name == "scenario.disturbance_sine_start") return &d.sine_start;
  return nullptr;
}

/// Adds a step of `size` at `time` to the piecewise-linear base: a new move to
/// base(time) + size, and every later move's target raised by `size`.
void add_step(verify::Signal& d, double time, double size) {
  for (const auto& m : d.moves) {
    if (time > m.time && time < m.time + m.duration) {
      throw std::invalid_argument("campaign parameter 'scenario.disturbance_step_time': " + num(time) +
                                  " s falls inside a ramp of the scenario's disturbance");
    }
  }
  const double before = d.base_value(time);
  std::vector<verify::SignalMove> moves;
  bool inserted = false;
  for (auto m : d.moves) {
    if (!inserted && m.time >= time) {
      moves.push_back({time, before + size, 0.0});
      inserted = true;
    }
    if (m.time >= time) m.target += size;
    moves.push_back(m);
  }
  if (!inserted) moves.push_back({time, before + size, 0.0});
  d.moves = std::move(moves);
}

void apply_disturbance_shape(verify::Scenario& s, const DisturbanceShape& d) {
  if (d.replace) s.disturbance = verify::Signal::constant(*d.replace);
  if (d.scale) {
    s.disturbance.initial_value *= *d.scale;
    for (auto& m : s.disturbance.moves) m.target *= *d.scale;
    for (auto& w : s.disturbance.sines) w.amplitude *= *d.scale;
  }
  if (d.step_time && !d.step) {
    throw std::invalid_argument("campaign parameter 'scenario.disturbance_step_time' needs scenario.disturbance_step");
  }
  if (d.step) add_step(s.disturbance, d.step_time.value_or(0.0), *d.step);
  if ((d.sine_frequency || d.sine_phase || d.sine_start) && !d.sine_amplitude) {
    throw std::invalid_argument("campaign parameters 'scenario.disturbance_sine_*' need scenario.disturbance_sine_amplitude");
  }
  if (d.sine_amplitude) {
    if (!d.sine_frequency || !(*d.sine_frequency > 0.0)) {
      throw std::invalid_argument("campaign parameter 'scenario.disturbance_sine_frequency': expected a frequency > 0 [Hz] "
                                  "with scenario.disturbance_sine_amplitude");
    }
    s.disturbance.sines.push_back({*d.sine_amplitude, *d.sine_frequency, d.sine_phase.value_or(0.0),
                                   d.sine_start.value_or(0.0), std::numeric_limits<double>::infinity()});
  }
  s.disturbance.validate("campaign disturbance");
}

}  // namespace

std::vector<double> envelope_grid() {
  std::vector<double> g(kEnvelopePoints);
  for (std::size_t k = 0; k < kEnvelopePoints; ++k) g[k] = static_cast<double>(k) / static_cast<double>(kEnvelopePoints - 1);
  return g;
}

std::map<std::string, double> apply_sample_parameters(verify::Scenario& s, const std::map<std::string, double>& p) {
  std::map<std::string, double> rest;
  DisturbanceShape shape;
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
    } else if (std::optional<double>* f = shape_field(shape, name)) {
      *f = value;
    } else if (name.rfind("scenario.", 0) == 0) {
      throw std::invalid_argument("campaign parameter '" + name +
                                  "': unknown scenario field (known: scenario.noise_std, scenario.quantization_step, "
                                  "scenario.input_delay, scenario.sensor_delay, scenario.disturbance, "
                                  "scenario.disturbance_scale, scenario.disturbance_step, scenario.disturbance_step_time, "
                                  "scenario.disturbance_sine_amplitude, scenario.disturbance_sine_frequency, "
                                  "scenario.disturbance_sine_phase, scenario.disturbance_sine_start)");
    } else {
      rest[name] = value;
    }
  }
  if (shape.any()) apply_disturbance_shape(s, shape);
  return rest;
}

std::pair<double, double> tracking_error_integrals(const verify::TimeSeries& series) {
  const std::size_t n = series.size();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (n < 2 || series.reference.size() != n || series.output.size() != n) return {nan, nan};
  double ise = 0.0, itae = 0.0;
  for (std::size_t k = 1; k < n; ++k) {
    const double h = series.time[k] - series.time[k - 1];
    const double e0 = series.reference[k - 1] - series.output[k - 1], e1 = series.reference[k] - series.output[k];
    ise += 0.5 * h * (e0 * e0 + e1 * e1);
    itae += 0.5 * h * (series.time[k - 1] * std::abs(e0) + series.time[k] * std::abs(e1));
  }
  return {ise, itae};
}

std::vector<double> tracking_error_envelope(const verify::TimeSeries& series) {
  const std::size_t n = series.size();
  if (n == 0 || series.reference.size() != n || series.output.size() != n) return {};
  const double t_end = series.time.back();
  if (!std::isfinite(t_end) || !(t_end > 0.0)) return {};
  std::vector<double> e;
  e.reserve(kEnvelopePoints);
  std::size_t i = 0;
  for (const double u : envelope_grid()) {
    const double t = u * t_end;
    while (i + 1 < n && series.time[i + 1] < t) ++i;
    const auto err = [&](std::size_t k) { return series.reference[k] - series.output[k]; };
    if (i + 1 >= n || series.time[i] >= t) {
      e.push_back(err(i));
    } else {
      const double t0 = series.time[i], t1 = series.time[i + 1];
      const double w = t1 > t0 ? (t - t0) / (t1 - t0) : 1.0;
      e.push_back(err(i) + w * (err(i + 1) - err(i)));
    }
  }
  return e;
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

verify::SampleOutcome sample_outcome(bool simulation_ok, const std::string& simulation_message,
                                     const verify::MetricTable& table,
                                     const std::vector<verify::RequirementCheck>& checks,
                                     const verify::TimeSeries& series) {
  verify::SampleOutcome o = sample_outcome(simulation_ok, simulation_message, table, checks);
  o.envelope_values = tracking_error_envelope(series);
  if (!o.envelope_values.empty()) o.envelope_time_scale = series.time.back();
  if (simulation_ok) {
    const auto [ise, itae] = tracking_error_integrals(series);
    const auto missing = [&](const char* name) {
      return std::none_of(o.metrics.begin(), o.metrics.end(), [&](const auto& m) { return m.first == name; });
    };
    if (missing("ise")) o.metrics.emplace_back("ise", ise);
    if (missing("itae")) o.metrics.emplace_back("itae", itae);
  }
  return o;
}

CampaignRun run_campaign_study(const CampaignSpec& spec, const verify::SampleEvaluator& evaluator, std::size_t samples,
                               unsigned threads, std::uint64_t seed, bool worst_case, bool progress,
                               verify::SampleExchange* exchange) {
  CampaignRun run;
  run.scenario = spec.scenario;
  verify::CampaignOptions o;
  o.samples = samples;
  o.threads = threads;
  o.seed = seed;
  o.keep_worst = spec.keep_worst;
  o.progress = progress;
  o.exchange = exchange;
  run.campaign = verify::run_campaign(spec.set, evaluator, o, envelope_grid());
  // With several processes only rank 0 holds the statistics (the others' shares are in them);
  // every process takes part in the worst-case search, whose plan rank 0 decides.
  const bool reduced = run.campaign.reduced;
  if (reduced && spec.max_failure_probability && run.campaign.failure_upper_bound > *spec.max_failure_probability) {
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
    w.exchange = exchange;
    run.worst_case = verify::find_worst_case(spec.set, evaluator, w);
    if (reduced && run.worst_case->status == verify::WorstCaseStatus::counterexample_found) {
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
  const verify::Envelope& env = c.envelope;
  if (env.count > 0) {
    emit::Plot plot;
    plot.title = "Campaign envelope of the tracking error reference - output (scenario " + run.scenario + ", " +
                 std::to_string(env.count) + " samples)";
    const bool timed = std::isfinite(env.time_scale);
    plot.x_label = timed ? "time [s]" : "fraction of the run";
    plot.y_label = "reference - output";
    std::vector<double> x(env.grid);
    if (timed) {
      for (double& v : x) v *= env.time_scale;
    }
    plot.series.push_back({"min over the samples", x, env.min, emit::SeriesStyle::Line});
    plot.series.push_back({"mean", x, env.mean, emit::SeriesStyle::Line});
    plot.series.push_back({"max over the samples", x, env.max, emit::SeriesStyle::Line});
    report.plots.push_back(std::move(plot));
  }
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
  j["processes"] = c.processes;
  j["seconds"] = c.seconds;
  auto& metrics = j["metrics"] = nlohmann::ordered_json::array();
  for (const auto& m : c.metrics) {
    metrics.push_back({{"name", m.name}, {"count", m.count}, {"non_finite", m.non_finite}, {"mean", finite_or_null(m.mean)},
                       {"std_dev", finite_or_null(m.std_dev)}, {"min", finite_or_null(m.min)}, {"p05", finite_or_null(m.p05)},
                       {"p50", finite_or_null(m.p50)}, {"p95", finite_or_null(m.p95)}, {"p99", finite_or_null(m.p99)},
                       {"max", finite_or_null(m.max)}});
  }
  if (c.envelope.count > 0) {
    // Built as values, then moved in: references into an ordered_json object are invalidated
    // when a later key is inserted (its storage is a vector).
    nlohmann::ordered_json e = nlohmann::ordered_json::object();
    e["signal"] = "reference - output";
    e["samples"] = c.envelope.count;
    const bool timed = std::isfinite(c.envelope.time_scale);
    e["time_unit"] = timed ? "s" : "fraction of the run";
    nlohmann::ordered_json t = nlohmann::ordered_json::array(), lo = t, mean = t, hi = t;
    for (std::size_t g = 0; g < c.envelope.grid.size(); ++g) {
      t.push_back(timed ? c.envelope.grid[g] * c.envelope.time_scale : c.envelope.grid[g]);
      lo.push_back(finite_or_null(c.envelope.min[g]));
      mean.push_back(finite_or_null(c.envelope.mean[g]));
      hi.push_back(finite_or_null(c.envelope.max[g]));
    }
    e["time"] = std::move(t);
    e["min"] = std::move(lo);
    e["mean"] = std::move(mean);
    e["max"] = std::move(hi);
    j["envelope"] = std::move(e);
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
                                {"pass", w.pass}, {"failure", w.failure}, {"evaluations", w.evaluations},
                                {"processes", w.processes}, {"seconds", w.seconds}};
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
  } catch (const nlohmann::json::exception&) {  // syntax (parse_error), number overflow (out_of_range)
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
