// Closed-loop verification of a spray-boom gain set on the evaluation model
// (verify/spray_boom_plant.hpp, verify/spray_boom_controllers.hpp).
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include "../format_number.hpp"
#include "smc/verify/metrics.hpp"
#include "smc/verify/spray_boom_controllers.hpp"
#include "smc/verify/spray_boom_plant.hpp"
#include "smc/verify/stability_boundary.hpp"
#include "recipe_common.hpp"
#include "spray_boom_internal.hpp"

namespace smc::synth::recipes {
namespace {

constexpr double kPi = 3.14159265358979323846;
std::string num(double v) { return synth::detail::format_number(v); }

/// Sliding band for the reaching metrics [°]: |s| ≤ 0.05° counts as on the surface.
constexpr double kSlidingBand = 0.05;

std::map<std::string, double> overrides_for(const SprayBoomDesignSpec& spec, const SprayBoomScenarioSpec& sc) {
  std::map<std::string, double> o = spec.plant_overrides;
  for (const auto& [k, v] : sc.overrides) o[k] = v;
  if (o.count("initial_pressure") == 0) o["initial_pressure"] = sc.setpoints.front().second;
  return o;
}

verify::Scenario to_scenario(const SprayBoomDesignSpec& spec, const SprayBoomScenarioSpec& sc) {
  verify::Scenario s;
  s.name = sc.name;
  s.duration = sc.duration;
  std::vector<double> times, values;
  for (std::size_t i = 1; i < sc.setpoints.size(); ++i) {
    times.push_back(sc.setpoints[i].first);
    values.push_back(sc.setpoints[i].second);
  }
  s.reference = verify::Signal::steps(sc.setpoints.front().second, times, values);
  s.noise_std = sc.noise_std;
  s.quantization_step = sc.quantization;
  s.saturation_lower = -spec.u_max;
  s.saturation_upper = spec.u_max;
  s.parameter_set = spec.parameter_set;
  s.parameter_overrides = overrides_for(spec, sc);
  s.seed = sc.seed;
  s.record_interval = 1e-3;
  return s;
}

const SprayBoomScenarioSpec& find_scenario(const SprayBoomDesignSpec& spec, const std::string& name) {
  for (const auto& sc : spec.scenarios) {
    if (sc.name == name) return sc;
  }
  std::string names;
  for (const auto& sc : spec.scenarios) names += (names.empty() ? "" : ", ") + sc.name;
  throw std::invalid_argument("--scenario: no scenario '" + name + "' in the design (scenarios: " + names + ")");
}

verify::MetricOptions metric_options(const SprayBoomDesignSpec& spec) {
  verify::MetricOptions m;
  m.settling_band = spec.settling_band;
  m.sliding_band = kSlidingBand;
  return m;
}

std::string unit_of(const std::string& metric) {
  const std::string base = metric.substr(metric.find('.') == std::string::npos ? 0 : metric.find('.') + 1);
  if (base.find("time") != std::string::npos || base == "limit_cycle_period") return "s";
  if (base.find("error") != std::string::npos || base == "limit_cycle_amplitude") return "bar";
  if (base.find("percent") != std::string::npos) return "%";
  if (base.rfind("s_", 0) == 0) return "deg";
  if (base == "chattering_index") return "V/s";
  return "";
}

emit::Series series_of(const verify::TimeSeries& ts, const std::string& column, const std::string& label,
                       double scale = 1.0) {
  return detail::column_series(ts, column, label, scale);
}

emit::Plot plot(const std::string& title, const std::string& y, std::vector<emit::Series> series) {
  return detail::time_plot(title, y, std::move(series));
}

}  // namespace

namespace detail {

models::SprayBoomParameters plant_parameters(const SprayBoomDesignSpec& spec) {
  return plant_parameters(spec, {});
}

models::SprayBoomParameters plant_parameters(const SprayBoomDesignSpec& spec,
                                             const std::map<std::string, double>& overrides) {
  std::map<std::string, double> all = spec.plant_overrides;
  for (const auto& [k, v] : overrides) all[k] = v;
  verify::SprayBoomPlant plant;
  plant.configure(spec.parameter_set, all);
  return plant.parameters();
}

void verify_scenarios(const SprayBoomDesignSpec& spec, const runtime::DelaySmcGains& gains, emit::Report& report,
                      std::vector<std::string>& failures) {
  verify::SprayBoomPlant plant;
  const auto map = models::SprayBoomOutputMap::from_parameters(plant_parameters(spec));
  emit::Table comparison;
  comparison.caption = "SMC vs PID baseline (same scenarios)";
  comparison.header = {"scenario", "controller", "steady-state error [bar]", "settling time [s]", "limit cycle",
                       "chattering [V/s]"};
  for (const auto& sc : spec.scenarios) {
    const verify::Scenario scenario = to_scenario(spec, sc);
    emit::Scenario rs;
    rs.name = sc.name;
    rs.description = sc.description.empty() ? scenario.summary() : sc.description;
    verify::DelaySmcLoop smc(gains, map);
    const auto result = verify::simulate(plant, smc, scenario);
    if (!result.ok()) {
      rs.failure = "simulation failed: " + result.summary();
      failures.push_back("scenario " + sc.name + ": " + rs.failure);
      report.scenarios.push_back(rs);
      continue;
    }
    const auto metrics = verify::compute_metrics(result.series, scenario, metric_options(spec));
    const auto table = metrics.table();
    for (const auto& [name, value] : table.entries) {
      if (name.rfind("segment", 0) == 0) continue;  // overall values in the report; segments in the JSON plots
      rs.metrics.push_back({name, value, unit_of(name)});
    }
    const auto checks = verify::check_requirements(spec.requirements, table);
    for (const auto& c : checks.checks) {
      rs.requirements.push_back(emit::Requirement::from(c, unit_of(c.requirement.metric)));
      if (!c.holds) failures.push_back("scenario " + sc.name + ": requirement fails: " + c.summary());
    }
    rs.plots.push_back(plot("Pressure and set point", "pressure [bar]",
                            {series_of(result.series, "reference", "set point"),
                             series_of(result.series, "output", "pressure (plant)"),
                             series_of(result.series, "measurement", "pressure (measured)")}));
    rs.plots.push_back(plot("Valve angle", "angle [deg]",
                            {series_of(result.series, "angle_rad", "valve angle", 180.0 / kPi),
                             series_of(result.series, "x_hat", "predictor x_hat"),
                             series_of(result.series, "reference_angle", "set point angle")}));
    rs.plots.push_back(plot("Command", "u [V]", {series_of(result.series, "u", "u")}));
    rs.plots.push_back(plot("Sliding variable", "s [deg]", {series_of(result.series, "s", "s")}));
    const auto& o = metrics.overall;
    comparison.rows.push_back({sc.name, "SMC", num(o.steady_state_error), num(o.settling_time),
                               o.limit_cycle.detected ? "yes" : "no", num(o.chattering_index)});
    if (spec.pid) {
      verify::PidLoop pid(*spec.pid);
      const auto pr = verify::simulate(plant, pid, scenario);
      if (pr.ok()) {
        const auto pm = verify::compute_metrics(pr.series, scenario, metric_options(spec)).overall;
        comparison.rows.push_back({sc.name, "PID", num(pm.steady_state_error), num(pm.settling_time),
                                   pm.limit_cycle.detected ? "yes" : "no", num(pm.chattering_index)});
        rs.plots.push_back(plot("PID baseline: pressure", "pressure [bar]",
                                {series_of(pr.series, "reference", "set point"),
                                 series_of(pr.series, "output", "pressure (PID)")}));
      } else {
        comparison.rows.push_back({sc.name, "PID", "-", "-", "simulation failed: " + pr.summary(), "-"});
      }
    }
    report.scenarios.push_back(std::move(rs));
  }
  report.comparisons.push_back(comparison);

  if (spec.evaluation_boundary && report.bound_ladder) {
    // The observer-gain boundary of the evaluation model (first scenario, by simulation),
    // against the design-model certificates.
    // Scenario: a 0.5 bar step from the first scenario's initial pressure, then an
    // unannounced 2 V, 0.1 s voltage pulse at the motor (a set-point step alone hardly
    // excites the prediction error, since the predictor follows the valve).
    const auto& sc = spec.scenarios.front();
    verify::Scenario scenario = to_scenario(spec, sc);
    const double p0 = sc.setpoints.front().second;
    scenario.name = "E boundary (step + voltage pulse)";
    scenario.duration = 6.0;
    scenario.reference = verify::Signal::steps(p0, {0.5}, {p0 + 0.5});
    scenario.disturbance = verify::Signal::steps(0.0, {1.0, 1.1}, {2.0, 0.0});
    verify::StabilityBoundaryOptions bo;
    bo.stable_gain = gains.e;
    bo.unstable_gain = std::max(2.5 * kPi / (2.0 * spec.h_max), 2.0 * gains.e);
    bo.relative_tolerance = 0.03;
    bo.max_runs = 12;
    const auto b = verify::find_observer_gain_boundary(plant, gains, map, scenario, bo);
    emit::Table t;
    t.caption = "Observer-gain boundary: design-model certificates vs the evaluation model (simulation)";
    t.header = {"quantity", "E [1/s]"};
    t.rows.push_back({"chosen E", num(gains.e)});
    for (const auto& r : report.bound_ladder->rows) {
      if (std::isfinite(r.value)) t.rows.push_back({r.method + " (" + r.delay_class + ")", num(r.value)});
    }
    t.rows.push_back({"evaluation model, stable up to (" + std::string(verify::to_string(b.status)) + ")",
                      num(b.stable_gain)});
    t.rows.push_back({"evaluation model, unstable from", num(b.unstable_gain)});
    report.comparisons.push_back(t);
    if (std::isfinite(b.boundary())) {
      report.bound_ladder->reference_lines.push_back({"evaluation-model boundary (simulation)", b.boundary()});
    }
    report.notes.push_back("Evaluation-model E boundary by simulation (0.5 bar step and a 2 V, 0.1 s motor pulse, plant of "
                           "scenario " + sc.name + "): stable up to " + num(b.stable_gain) + ", unstable from " +
                           num(b.unstable_gain) + " (" + verify::to_string(b.status) + ", " +
                           std::to_string(b.runs.size()) + " runs)");
    if (b.status == verify::BoundaryStatus::lower_not_stable) {
      failures.push_back("the chosen E = " + num(gains.e) + " is not stable on the evaluation model (E-boundary run)");
    }
  }
}

}  // namespace detail

namespace {

/// A scenario with a campaign sample's parameters; "controller.h_hat" (the delay estimate ĥ
/// [s]) goes into the gains.
verify::SimulationResult run_sample(const SprayBoomDesignSpec& spec, runtime::DelaySmcGains g,
                                    const SprayBoomScenarioSpec& sc, const std::map<std::string, double>& parameters,
                                    verify::Scenario& scenario) {
  scenario = to_scenario(spec, sc);
  for (const auto& [k, v] : apply_sample_parameters(scenario, parameters)) {
    if (k != "controller.h_hat") throw std::invalid_argument("campaign parameter '" + k + "': unknown to spray_boom");
    g.h_hat = v;
  }
  verify::SprayBoomPlant plant;
  const auto map = models::SprayBoomOutputMap::from_parameters(detail::plant_parameters(spec));
  verify::DelaySmcLoop smc(g, map);
  return verify::simulate(plant, smc, scenario);
}

}  // namespace

verify::SimulationResult simulate_spray_boom(const SprayBoomDesignSpec& spec, const emit::GainSet& gains,
                                             const std::string& scenario_name,
                                             const std::map<std::string, double>& parameters) {
  verify::Scenario scenario;
  return run_sample(spec, detail::delay_smc_gains(gains), find_scenario(spec, scenario_name), parameters, scenario);
}

namespace detail {

verify::SampleEvaluator spray_boom_evaluator(const SprayBoomDesignSpec& spec, const runtime::DelaySmcGains& gains,
                                             const std::string& scenario_name) {
  const SprayBoomScenarioSpec* sc = &find_scenario(spec, scenario_name);
  return [&spec, gains, sc](std::uint64_t, const std::map<std::string, double>& parameters) {
    verify::Scenario scenario;
    const verify::SimulationResult r = run_sample(spec, gains, *sc, parameters, scenario);
    if (!r.ok()) return sample_outcome(false, r.summary(), {}, {});
    const auto table = verify::compute_metrics(r.series, scenario, metric_options(spec)).table();
    verify::MetricTable overall;
    for (const auto& e : table.entries) {
      if (e.first.rfind("segment", 0) != 0) overall.add(e.first, e.second);
    }
    return sample_outcome(true, "", overall, verify::check_requirements(spec.requirements, table).checks, r.series);
  };
}

}  // namespace detail

verify::SampleEvaluator spray_boom_sample_evaluator(const SprayBoomDesignSpec& spec, const emit::GainSet& gains,
                                                    const std::string& scenario) {
  return detail::spray_boom_evaluator(spec, detail::delay_smc_gains(gains), scenario);
}

}  // namespace smc::synth::recipes
