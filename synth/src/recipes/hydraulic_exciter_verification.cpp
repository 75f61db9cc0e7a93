// Closed-loop verification of an ISMC + backstepping gain set on the hydraulic exciter
// (verify/hydraulic_exciter_plant.hpp, verify/hydraulic_exciter_controllers.hpp): every
// scenario, the conventional SMC with the same gains (reaching phase), the other
// differentiator, the valve-lag study and the box's vertices.
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "../format_number.hpp"
#include "hydraulic_exciter_internal.hpp"
#include "recipe_common.hpp"
#include "smc/verify/hydraulic_exciter_controllers.hpp"
#include "smc/verify/hydraulic_exciter_plant.hpp"
#include "smc/verify/metrics.hpp"

namespace smc::synth::recipes {
namespace {

std::string num(double v) { return std::isnan(v) ? std::string("-") : synth::detail::format_number(v); }

const double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInitialWindow = 0.05;  // [s] "from t = 0": the window of max_s_initial

verify::Scenario to_scenario(const ExciterDesignSpec& spec, const ExciterScenarioSpec& sc,
                             const std::map<std::string, double>& extra = {}) {
  const models::HydraulicExciterParameters nominal = hydraulic_exciter_parameters(spec);
  const models::ProfileSample r0 = sc.make_profile().at(0.0);
  verify::Scenario s;
  s.name = sc.name;
  s.duration = sc.duration;
  s.reference = verify::Signal::constant(0.0);  // the loop evaluates the profile itself (signal "xr")
  s.disturbance = verify::Signal::constant(sc.disturbance_force);
  s.parameter_set = spec.parameter_set;
  std::map<std::string, double> o = spec.plant_overrides;
  for (const auto& [k, v] : sc.overrides) o[k] = v;
  for (const auto& [k, v] : extra) o[k] = v;
  // The spec's preload: A1 P1 − A2 P2 = u(0) (the controller's nominal ideal force), P1 + P2 = Ps.
  o["initial_force"] = nominal.mass * (nominal.gravity + r0.acceleration) + nominal.damping * r0.velocity -
                       sc.disturbance_force;
  o["initial_position"] = r0.position + sc.initial_offset;
  s.parameter_overrides = o;
  s.record_interval = std::max(spec.sample_period, sc.duration / 5000.0);
  return s;
}

verify::SimulationResult simulate_with(const ExciterDesignSpec& spec, const runtime::IsmcBacksteppingGains& g,
                                       const ExciterScenarioSpec& sc, const std::map<std::string, double>& extra = {}) {
  verify::HydraulicExciterPlant plant;
  verify::ExciterLoop loop(g, sc.make_profile());
  return verify::simulate(plant, loop, to_scenario(spec, sc, extra));
}

bool in_transient(const ExciterDesignSpec& spec, const models::RoadProfile& profile, double t) {
  if (t < spec.transient_window) return true;
  for (double b : profile.breakpoints()) {
    if (std::abs(t - b) < spec.transient_window) return true;
  }
  return false;
}

verify::MetricTable metrics_of(const ExciterDesignSpec& spec, const ExciterScenarioSpec& sc, const verify::TimeSeries& ts,
                               double phi) {
  verify::MetricTable t;
  const auto* z = ts.column("position");
  const auto* xr = ts.column("xr");
  const auto* s = ts.column("s");
  const auto* ee = ts.column("ee");
  const auto* uh = ts.column("u");
  const auto* ud = ts.column("u_dot");
  const auto* udf = ts.column("u_dot_fd");
  const auto* sat = ts.column("saturated");
  if (!z || !xr || !s || !ee || !uh || !ud || !udf || !sat || ts.size() < 2) return t;
  const models::RoadProfile profile = sc.make_profile();
  double max_e = 0, sum_e = 0, max_uh = 0, max_s = 0, max_s0 = 0, max_ee = 0, sum_ee = 0, sum_d = 0, sats = 0;
  double reaching = 0.0;
  std::size_t n_steady = 0;
  bool reached = false;
  for (std::size_t k = 0; k < ts.size(); ++k) {
    const double tk = ts.time[k];
    if (!reached && std::abs((*s)[k]) <= phi) {
      reached = true;
      reaching = tk;
    }
    if (k == 0) continue;  // the first record precedes the first command
    const double e = (*z)[k] - (*xr)[k];
    max_e = std::max(max_e, std::abs(e));
    sum_e += e * e;
    max_uh = std::max(max_uh, std::abs((*uh)[k]));
    sats += (*sat)[k] > 0.5 ? 1.0 : 0.0;
    if (tk < kInitialWindow) max_s0 = std::max(max_s0, std::abs((*s)[k]));
    if (!in_transient(spec, profile, tk)) {
      max_s = std::max(max_s, std::abs((*s)[k]));
      max_ee = std::max(max_ee, std::abs((*ee)[k]));
      sum_ee += (*ee)[k] * (*ee)[k];
      sum_d += ((*ud)[k] - (*udf)[k]) * ((*ud)[k] - (*udf)[k]);
      ++n_steady;
    }
  }
  const double n = static_cast<double>(ts.size() - 1);
  const double ns = static_cast<double>(std::max<std::size_t>(n_steady, 1));
  t.add("max_error", max_e);
  t.add("rms_error", std::sqrt(sum_e / n));
  t.add("max_valve_input", max_uh);
  t.add("saturated_fraction", sats / n);
  t.add("max_s_initial", max_s0);
  t.add("reaching_time", reached ? reaching : kNaN);
  t.add("max_s", max_s);
  t.add("max_force_error", max_ee);
  t.add("rms_force_error", std::sqrt(sum_ee / ns));
  t.add("differentiator_rms_error", std::sqrt(sum_d / ns));
  return t;
}

std::string unit_of(const std::string& m) {
  if (m.find("force_error") != std::string::npos) return "N";
  if (m.find("differentiator") != std::string::npos) return "N/s";
  if (m.find("_s") != std::string::npos && m.rfind("max_s", 0) == 0) return "m/s";
  if (m.find("error") != std::string::npos) return "m";
  if (m.find("time") != std::string::npos) return "s";
  return "";
}

}  // namespace

namespace detail {

void verify_exciter_scenarios(const ExciterDesignSpec& spec, const runtime::IsmcBacksteppingGains& gains,
                              emit::Report& report, std::vector<std::string>& failures, bool studies) {
  emit::Table reaching;
  reaching.caption = "Integral vs conventional sliding surface (same rho, phi; lambda = " + num(gains.lambda) +
                     " 1/s): the ISMC has no reaching phase";
  reaching.header = {"scenario", "surface", "max |s| in the first 50 ms [m/s]", "reaching time [s]", "max error [m]"};
  emit::Table diffs;
  diffs.caption = "Differentiators of the ideal force (same gains otherwise)";
  diffs.header = {"scenario", "differentiator", "rms |v - du/dt| [N/s]", "rms force error [N]", "max error [m]"};
  emit::Table lag;
  lag.caption = "Force error and the valve lag (tau_v of the plant vs an ideal valve)";
  lag.header = {"scenario", "valve lag [s]", "rms force error [N]", "max force error [N]", "max error [m]"};
  const auto diff_name = [](runtime::ExciterDifferentiator d) {
    return d == runtime::ExciterDifferentiator::atan_smd ? "atan SMD (paper)" : "Levant RED";
  };
  for (const auto& sc : spec.scenarios) {
    emit::Scenario rs;
    rs.name = sc.name;
    rs.description = sc.description.empty() ? sc.profile + " profile" : sc.description;
    const verify::SimulationResult r = simulate_with(spec, gains, sc);
    if (!r.ok()) {
      rs.failure = "simulation failed: " + r.summary();
      failures.push_back("scenario " + sc.name + ": " + rs.failure);
      report.scenarios.push_back(rs);
      continue;
    }
    const verify::MetricTable table = metrics_of(spec, sc, r.series, gains.phi);
    for (const auto& [name, value] : table.entries) rs.metrics.push_back({name, value, unit_of(name)});
    const auto checks =
        verify::check_requirements(sc.has_checks ? sc.checks : spec.requirements, table, verify::MissingMetric::fail);
    record_requirement_checks(rs, checks.checks, &unit_of, failures);
    const auto& ts = r.series;
    std::vector<double> err(ts.size()), phi_hi(ts.size(), gains.phi), phi_lo(ts.size(), -gains.phi);
    for (std::size_t k = 0; k < ts.size(); ++k) err[k] = ts.states[0][k] - ts.column("xr")->at(k);
    rs.plots.push_back(time_plot("Table position and road profile", "z [mm]",
                                 {column_series(ts, "xr", "xr", 1e3), column_series(ts, "position", "z", 1e3)}));
    rs.plots.push_back(time_plot("Tracking error", "z - xr [mm]", {values_series(ts, err, "error", 1e3)}));
    rs.plots.push_back(time_plot("Integral sliding variable", "s [m/s]",
                                 {column_series(ts, "s", "s"), values_series(ts, phi_hi, "+phi"), values_series(ts, phi_lo, "-phi")}));
    rs.plots.push_back(time_plot("Hydraulic force and ideal force", "force [N]",
                                 {column_series(ts, "u_ideal", "u (ideal)"), column_series(ts, "force", "F_h")}));
    rs.plots.push_back(time_plot("Backstepping error", "ee [N]", {column_series(ts, "ee", "ee = F_h - u")}));
    rs.plots.push_back(time_plot("Valve input", "uh", {column_series(ts, "u", "uh")}));
    rs.plots.push_back(time_plot("Derivative of the ideal force", "du/dt [N/s]",
                                 {column_series(ts, "u_dot_fd", "backward difference"), column_series(ts, "u_dot", "differentiator")}));
    report.scenarios.push_back(std::move(rs));

    if (!studies) continue;
    if (sc.compare_conventional) {
      auto conv = gains;
      conv.surface = runtime::ExciterSurface::conventional;
      const auto cr = simulate_with(spec, conv, sc);
      const auto ct = cr.ok() ? metrics_of(spec, sc, cr.series, gains.phi) : verify::MetricTable{};
      const auto v = [](const verify::MetricTable& t, const char* n) { return t.contains(n) ? t.value(n) : kNaN; };
      reaching.rows.push_back({sc.name, "integral (ISMC)", num(v(table, "max_s_initial")), num(v(table, "reaching_time")),
                               num(v(table, "max_error"))});
      reaching.rows.push_back({sc.name, "conventional", cr.ok() ? num(v(ct, "max_s_initial")) : "simulation failed",
                               num(v(ct, "reaching_time")), num(v(ct, "max_error"))});
    }
    {
      auto other = gains;
      other.differentiator = gains.differentiator == runtime::ExciterDifferentiator::atan_smd ? runtime::ExciterDifferentiator::levant
                                                                                             : runtime::ExciterDifferentiator::atan_smd;
      const auto orr = simulate_with(spec, other, sc);
      const auto ot = orr.ok() ? metrics_of(spec, sc, orr.series, gains.phi) : verify::MetricTable{};
      const auto v = [](const verify::MetricTable& t, const char* n) { return t.contains(n) ? t.value(n) : kNaN; };
      diffs.rows.push_back({sc.name, std::string(diff_name(gains.differentiator)) + " (designed)",
                            num(v(table, "differentiator_rms_error")), num(v(table, "rms_force_error")), num(v(table, "max_error"))});
      diffs.rows.push_back({sc.name, diff_name(other.differentiator), num(v(ot, "differentiator_rms_error")),
                            num(v(ot, "rms_force_error")), num(v(ot, "max_error"))});
      const auto ideal = simulate_with(spec, gains, sc, {{"valve_lag", 0.0}});
      const auto it = ideal.ok() ? metrics_of(spec, sc, ideal.series, gains.phi) : verify::MetricTable{};
      const double tau = hydraulic_exciter_parameters(spec, sc.overrides).valve_lag;
      lag.rows.push_back({sc.name, num(tau), num(v(table, "rms_force_error")), num(v(table, "max_force_error")), num(v(table, "max_error"))});
      lag.rows.push_back({sc.name, "0 (ideal valve)", num(v(it, "rms_force_error")), num(v(it, "max_force_error")), num(v(it, "max_error"))});
    }
  }
  if (!reaching.rows.empty()) report.comparisons.push_back(reaching);
  if (!diffs.rows.empty()) report.comparisons.push_back(diffs);
  if (!lag.rows.empty()) report.comparisons.push_back(lag);

  // The box's vertices on the first scenario.
  if (!spec.vertices) return;
  const auto& sc = spec.scenarios.front();
  emit::Table t;
  t.caption = "Uncertainty box: scenario " + sc.name + " at every vertex (worst first)";
  t.header = {"vertex", "max error [m]", "rms error [m]", "max |uh|", "requirements", "overrides"};
  struct Row {
    std::string name, why, overrides;
    double max_error = kNaN, rms_error = kNaN, valve = kNaN;
    bool holds = true;
  };
  std::vector<Row> rows;
  const auto vertices = exciter_box_vertices(spec);
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    Row row;
    row.name = "vertex " + std::to_string(i);
    for (const auto& [k, v] : vertices[i]) row.overrides += (row.overrides.empty() ? "" : ", ") + k + " = " + num(v);
    const auto vr = simulate_with(spec, gains, sc, vertices[i]);
    if (!vr.ok()) {
      row.holds = false;
      row.why = "simulation failed: " + vr.summary();
    } else {
      const auto vt = metrics_of(spec, sc, vr.series, gains.phi);
      row.max_error = vt.value("max_error");
      row.rms_error = vt.value("rms_error");
      row.valve = vt.value("max_valve_input");
      const auto checks =
          verify::check_requirements(sc.has_checks ? sc.checks : spec.requirements, vt, verify::MissingMetric::fail);
      for (const auto& c : checks.checks) {
        if (!c.holds && row.holds) {
          row.holds = false;
          row.why = c.summary();
        }
      }
    }
    rows.push_back(row);
  }
  std::sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) {
    if (a.holds != b.holds) return !a.holds;
    return (std::isnan(a.max_error) ? HUGE_VAL : a.max_error) > (std::isnan(b.max_error) ? HUGE_VAL : b.max_error);
  });
  std::size_t failing = 0;
  for (const auto& r : rows) {
    failing += r.holds ? 0 : 1;
    t.rows.push_back({r.name, num(r.max_error), num(r.rms_error), num(r.valve), r.holds ? "hold" : "FAIL: " + r.why, r.overrides});
  }
  report.comparisons.push_back(t);
  report.notes.push_back("Uncertainty box (scenario " + sc.name + "): " + std::to_string(rows.size()) + " vertices, " +
                         std::to_string(failing) + " fail; worst max error " + (rows.empty() ? "-" : num(rows.front().max_error)) + " m.");
  if (failing > 0) {
    failures.push_back("uncertainty box: " + std::to_string(failing) + " of " + std::to_string(rows.size()) +
                       " vertices fail scenario " + sc.name + " (worst: " + rows.front().name + ", " + rows.front().why + ")");
  }
}

}  // namespace detail

namespace {

const ExciterScenarioSpec& find_scenario(const ExciterDesignSpec& spec, const std::string& name) {
  for (const auto& sc : spec.scenarios) {
    if (sc.name == name) return sc;
  }
  std::string names;
  for (const auto& sc : spec.scenarios) names += (names.empty() ? "" : ", ") + sc.name;
  throw std::invalid_argument("--scenario: no scenario '" + name + "' in the design (scenarios: " + names + ")");
}

verify::SimulationResult run_sample(const ExciterDesignSpec& spec, const runtime::IsmcBacksteppingGains& g,
                                    const ExciterScenarioSpec& sc, const std::map<std::string, double>& parameters) {
  verify::Scenario scenario = to_scenario(spec, sc);
  const auto rest = apply_sample_parameters(scenario, parameters);
  if (!rest.empty()) throw std::invalid_argument("campaign parameter '" + rest.begin()->first + "': unknown to hydraulic_exciter");
  verify::HydraulicExciterPlant plant;
  verify::ExciterLoop loop(g, sc.make_profile());
  return verify::simulate(plant, loop, scenario);
}

}  // namespace

verify::SimulationResult simulate_hydraulic_exciter(const ExciterDesignSpec& spec, const emit::GainSet& gains,
                                                    const std::string& name,
                                                    const std::map<std::string, double>& parameters) {
  return run_sample(spec, hydraulic_exciter_gains(gains), find_scenario(spec, name), parameters);
}

namespace detail {

verify::SampleEvaluator exciter_evaluator(const ExciterDesignSpec& spec, const runtime::IsmcBacksteppingGains& gains,
                                          const std::string& name) {
  const ExciterScenarioSpec* sc = &find_scenario(spec, name);
  return [&spec, gains, sc](std::uint64_t, const std::map<std::string, double>& parameters) {
    const verify::SimulationResult r = run_sample(spec, gains, *sc, parameters);
    if (!r.ok()) return sample_outcome(false, r.summary(), {}, {});
    const verify::MetricTable table = metrics_of(spec, *sc, r.series, gains.phi);
    return sample_outcome(true, "", table,
                          verify::check_requirements(sc->has_checks ? sc->checks : spec.requirements, table,
                                                     verify::MissingMetric::fail)
                              .checks,
                          r.series);
  };
}

}  // namespace detail

verify::SampleEvaluator hydraulic_exciter_sample_evaluator(const ExciterDesignSpec& spec, const emit::GainSet& gains,
                                                           const std::string& scenario) {
  return detail::exciter_evaluator(spec, hydraulic_exciter_gains(gains), scenario);
}

}  // namespace smc::synth::recipes
