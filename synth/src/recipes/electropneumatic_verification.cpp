// Closed-loop verification of an electropneumatic gain set (verify/electropneumatic_plant.hpp,
// verify/electropneumatic_controllers.hpp): every scenario with the designed law and the other
// one for comparison, the projection bounds and det G along the runs, and the Lyapunov
// function (24).
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "../format_number.hpp"
#include "electropneumatic_internal.hpp"
#include "recipe_common.hpp"
#include "smc/verify/electropneumatic_controllers.hpp"
#include "smc/verify/electropneumatic_plant.hpp"

namespace smc::synth::recipes {
namespace {

std::string num(double v) { return std::isnan(v) ? std::string("-") : synth::detail::format_number(v); }

const double kNaN = std::numeric_limits<double>::quiet_NaN();

double initial_position(const PneumaticScenarioSpec& sc) {
  return sc.overrides.count("initial_position") ? sc.overrides.at("initial_position") : sc.target.offset;
}
double initial_pressure(const PneumaticScenarioSpec& sc) {
  return sc.overrides.count("initial_pressure_p") ? sc.overrides.at("initial_pressure_p") : sc.target.pressure;
}

verify::Scenario to_scenario(const PneumaticDesignSpec& spec, const PneumaticScenarioSpec& sc) {
  verify::Scenario s;
  s.name = sc.name;
  s.duration = sc.duration;
  s.reference = verify::Signal::constant(0.0);  // the loop generates its references (signals y_d, p_Pd)
  s.disturbance = verify::Signal::constant(sc.disturbance_force);
  s.parameter_set = sc.parameter_set.empty() ? spec.parameter_set : sc.parameter_set;
  std::map<std::string, double> o = spec.plant_overrides;
  for (const auto& [k, v] : sc.overrides) o[k] = v;
  o["initial_position"] = initial_position(sc);
  o["initial_pressure_p"] = initial_pressure(sc);
  o["initial_load_force"] = sc.disturbance_force;  // start balanced (at rest, stuck)
  s.parameter_overrides = o;
  s.saturation_lower = -1.0;
  s.saturation_upper = 1.0;
  s.record_interval = spec.sample_period;  // every sample: the chattering index needs them all
  return s;
}

verify::SimulationResult simulate_with(const PneumaticDesignSpec& spec, const runtime::ElectropneumaticSmcGains& g,
                                       const PneumaticScenarioSpec& sc) {
  verify::ElectropneumaticPlant plant;
  verify::PneumaticLoop loop(g, sc.target, initial_pressure(sc), sc.pressure_noise, sc.seed);
  return verify::simulate(plant, loop, to_scenario(spec, sc));
}

/// Lyapunov function (24), per channel (the channels decouple through G⁻¹): with the
/// adapted parameters' final values as θ*, c*,
///   V_i = ½ (1 + kd_i*) s_i² + ½ Σ (θ*_j − θ̂_j)²/γ_j (+ the surface terms for i = 1),
/// so that V̇_i = −kp_i* s_i² + s_i d_i ≤ |s_i| D_i (the classic SMC: V_i = ½ s_i²,
/// V̇_i ≤ −(η_i − D_i)|s_i|). W_i = V_i − ∫ |s_i| D_i dt must not increase; the largest
/// increase of W_i over any interval, relative to max V_i, is returned (max over channels).
double lyapunov_excess(const verify::TimeSeries& ts, const runtime::ElectropneumaticSmcGains& g,
                       const detail::PneumaticDisturbance& bounds) {
  const auto col = [&](const char* n) { return ts.column(n); };
  const auto *s1 = col("s1"), *s2 = col("s2"), *kp1 = col("kp1"), *kd1 = col("kd1"), *kp2 = col("kp2"),
             *kd2 = col("kd2"), *c1 = col("c1"), *c2 = col("c2");
  if (!s1 || !s2 || !kp1 || !kd1 || !kp2 || !kd2 || !c1 || !c2 || ts.size() < 3) return kNaN;
  const bool adaptive = g.law == runtime::PneumaticLaw::adaptive_smc;
  const std::size_t n = ts.size(), last = n - 1;
  const auto term = [](double star, double value, double gamma) {
    return gamma > 0.0 ? 0.5 * (star - value) * (star - value) / gamma : 0.0;
  };
  double worst = 0.0;
  for (int channel = 0; channel < 2; ++channel) {
    const auto& s = channel == 0 ? *s1 : *s2;
    const auto& kp = channel == 0 ? *kp1 : *kp2;
    const auto& kd = channel == 0 ? *kd1 : *kd2;
    const double gkp = channel == 0 ? g.gamma_kp1 : g.gamma_kp2, gkd = channel == 0 ? g.gamma_kd1 : g.gamma_kd2;
    const double d = channel == 0 ? bounds.d1 : bounds.d2;
    // The largest rise of W over any interval [t_j, t_k]: W_k − min_{j<k} W_j.
    double running_min = HUGE_VAL, rise = 0.0, integral = 0.0, v_max = 0.0;
    for (std::size_t k = 1; k < n; ++k) {  // k = 0 precedes the first command
      double v = 0.5 * s[k] * s[k];
      if (adaptive) {
        v = 0.5 * (1.0 + kd[last]) * s[k] * s[k] + term(kp[last], kp[k], gkp) + term(kd[last], kd[k], gkd);
        if (channel == 0) v += term((*c1)[last], (*c1)[k], g.gamma_c1) + term((*c2)[last], (*c2)[k], g.gamma_c2);
      }
      if (k > 1) integral += std::abs(s[k - 1]) * d * (ts.time[k] - ts.time[k - 1]);
      const double w = v - integral;
      if (running_min < HUGE_VAL) rise = std::max(rise, w - running_min);
      running_min = std::min(running_min, w);
      v_max = std::max(v_max, v);
    }
    worst = std::max(worst, v_max > 0.0 ? rise / v_max : 0.0);
  }
  return worst;
}

verify::MetricTable metrics_of(const PneumaticScenarioSpec& sc, const verify::TimeSeries& ts,
                               const runtime::ElectropneumaticSmcGains& g, const detail::PneumaticDisturbance& bounds) {
  verify::MetricTable t;
  const auto *ey = ts.column("e_y"), *ep = ts.column("e_p"), *up = ts.column("u_P"), *un = ts.column("u_N"),
             *sat = ts.column("saturated"), *inv = ts.column("invertible"), *det = ts.column("det_g"),
             *kp1 = ts.column("kp1"), *kd1 = ts.column("kd1"), *kp2 = ts.column("kp2"), *kd2 = ts.column("kd2"),
             *c1 = ts.column("c1"), *c2 = ts.column("c2");
  if (!ey || !ep || !up || !un || !sat || !inv || !det || !kp1 || !kd1 || !kp2 || !kd2 || !c1 || !c2 || ts.size() < 3) {
    return t;
  }
  double max_e = 0, sum_e = 0, max_p = 0, sum_p = 0, tv = 0, sats = 0, singular = 0, min_det = HUGE_VAL, excess = -HUGE_VAL;
  std::size_t n_window = 0;
  double window_start = kNaN, window_end = 0.0;
  for (std::size_t k = 1; k < ts.size(); ++k) {
    const double tk = ts.time[k];
    // The projection bounds and det G along the whole run.
    excess = std::max({excess, std::hypot((*kp1)[k], (*kd1)[k]) - g.theta_bound1,
                       std::hypot((*kp2)[k], (*kd2)[k]) - g.theta_bound2});
    if (g.law == runtime::PneumaticLaw::adaptive_smc) {
      excess = std::max({excess, g.c1_min - (*c1)[k], (*c1)[k] - g.c1_max, g.c2_min - (*c2)[k], (*c2)[k] - g.c2_max,
                         -(*kp1)[k], -(*kd1)[k], -(*kp2)[k], -(*kd2)[k]});
    }
    min_det = std::min(min_det, (*det)[k]);
    singular += (*inv)[k] > 0.5 ? 0.0 : 1.0;
    if (tk < sc.settle_time) continue;
    if (std::isnan(window_start)) window_start = tk;
    window_end = tk;
    max_e = std::max(max_e, std::abs((*ey)[k]));
    sum_e += (*ey)[k] * (*ey)[k];
    max_p = std::max(max_p, std::abs((*ep)[k]));
    sum_p += std::abs((*ep)[k]);
    sats += (*sat)[k] > 0.5 ? 1.0 : 0.0;
    if (n_window > 0) tv += std::abs((*up)[k] - (*up)[k - 1]) + std::abs((*un)[k] - (*un)[k - 1]);
    ++n_window;
  }
  const double nw = static_cast<double>(std::max<std::size_t>(n_window, 1));
  const double span = window_end - window_start;
  const std::size_t last = ts.size() - 1;
  t.add("max_position_error", max_e);
  t.add("rms_position_error", std::sqrt(sum_e / nw));
  t.add("max_pressure_error", max_p);
  t.add("mean_pressure_error", sum_p / nw);
  t.add("chattering_index", span > 0.0 ? tv / span : kNaN);
  t.add("saturated_fraction", sats / nw);
  t.add("singular_samples", singular);
  t.add("min_det_g", min_det);
  t.add("projection_excess", excess);
  t.add("lyapunov_excess", lyapunov_excess(ts, g, bounds));
  t.add("kp1", (*kp1)[last]);
  t.add("kd1", (*kd1)[last]);
  t.add("kp2", (*kp2)[last]);
  t.add("kd2", (*kd2)[last]);
  t.add("c1", (*c1)[last]);
  t.add("c2", (*c2)[last]);
  return t;
}

std::string unit_of(const std::string& m) {
  if (m.find("position_error") != std::string::npos) return "m";
  if (m.find("pressure_error") != std::string::npos) return "Pa";
  if (m.find("chattering_index") != std::string::npos) return "1/s";
  if (m == "kp1" || m == "kp2") return "1/s";
  if (m == "c1") return "1/s^2";
  if (m == "c2") return "1/s";
  return "";
}

const char* law_label(runtime::PneumaticLaw law) {
  return law == runtime::PneumaticLaw::adaptive_smc ? "ASMC (moving surface)" : "SMC (classic)";
}

}  // namespace

namespace detail {

void verify_pneumatic_scenarios(const PneumaticDesignSpec& spec, const runtime::ElectropneumaticSmcGains& gains,
                                const PneumaticDisturbance& bounds, emit::Report& report,
                                std::vector<std::string>& failures, bool studies) {
  emit::Table cmp;
  cmp.caption = "Classic SMC vs adaptive SMC with moving surface (same model, surface and sampling; metrics after "
                "each scenario's settle time)";
  cmp.header = {"scenario", "law", "max |e_y| [mm]", "rms e_y [mm]", "max |e_p| [mbar]", "mean |e_p| [mbar]",
                "chattering [1/s]", "c1", "c2", "kp1", "kp2", "saturated"};
  runtime::ElectropneumaticSmcGains other = gains;
  other.law = gains.law == runtime::PneumaticLaw::adaptive_smc ? runtime::PneumaticLaw::classic_smc
                                                               : runtime::PneumaticLaw::adaptive_smc;
  const auto row = [&](const std::string& name, runtime::PneumaticLaw law, const verify::MetricTable& m) {
    const auto v = [&](const char* k) { return m.contains(k) ? m.value(k) : kNaN; };
    cmp.rows.push_back({name, law_label(law), num(v("max_position_error") * 1e3), num(v("rms_position_error") * 1e3),
                        num(v("max_pressure_error") * 1e-2), num(v("mean_pressure_error") * 1e-2),
                        num(v("chattering_index")), num(v("c1")), num(v("c2")), num(v("kp1")), num(v("kp2")),
                        num(v("saturated_fraction"))});
  };
  for (const auto& sc : spec.scenarios) {
    emit::Scenario rs;
    rs.name = sc.name;
    rs.description = sc.description.empty() ? "position sine and constant chamber-P pressure" : sc.description;
    const verify::SimulationResult r = simulate_with(spec, gains, sc);
    if (!r.ok()) {
      rs.failure = "simulation failed: " + r.summary();
      failures.push_back("scenario " + sc.name + ": " + rs.failure);
      report.scenarios.push_back(rs);
      continue;
    }
    verify::MetricTable table = metrics_of(sc, r.series, gains, bounds);
    if (studies && sc.compare) {
      const verify::SimulationResult o = simulate_with(spec, other, sc);
      const verify::MetricTable ot = o.ok() ? metrics_of(sc, o.series, other, bounds) : verify::MetricTable{};
      const auto v = [](const verify::MetricTable& t, const char* k) { return t.contains(k) ? t.value(k) : kNaN; };
      table.add("baseline_max_position_error", v(ot, "max_position_error"));
      table.add("baseline_max_pressure_error", v(ot, "max_pressure_error"));
      table.add("baseline_chattering_index", v(ot, "chattering_index"));
      table.add("chattering_ratio", v(ot, "chattering_index") / v(table, "chattering_index"));
      table.add("position_error_ratio", v(table, "max_position_error") / v(ot, "max_position_error"));
      row(sc.name, gains.law, table);
      if (o.ok()) {
        row(sc.name, other.law, ot);
      } else {
        cmp.rows.push_back({sc.name, law_label(other.law), "simulation failed: " + o.summary(), "", "", "", "", "", "",
                            "", "", ""});
      }
    }
    for (const auto& [name, value] : table.entries) rs.metrics.push_back({name, value, unit_of(name)});
    // Built-in checks: adapted parameters inside their bounds, G invertible along the run,
    // the Lyapunov function (24) non-increasing up to the disturbance term.
    std::vector<verify::Requirement> checks = sc.has_checks ? sc.checks : spec.requirements;
    checks.push_back({"projection_excess", verify::Comparison::at_most, 1e-9});
    checks.push_back({"singular_samples", verify::Comparison::at_most, 0.0});
    // Sensor noise is no bounded matched disturbance of (24): the check needs exact pressures.
    if (sc.pressure_noise == 0.0) checks.push_back({"lyapunov_excess", verify::Comparison::at_most, spec.lyapunov_tolerance});
    const auto checked = verify::check_requirements(checks, table, verify::MissingMetric::fail);
    record_requirement_checks(rs, checked.checks, &unit_of, failures);
    const auto& ts = r.series;
    rs.plots.push_back(time_plot("Position and reference", "y [mm]",
                                 {column_series(ts, "y_d", "y_d", 1e3), column_series(ts, "position", "y", 1e3)}));
    rs.plots.push_back(time_plot("Position error", "y - y_d [mm]", {column_series(ts, "e_y", "e_y", 1e3)}));
    rs.plots.push_back(time_plot("Chamber pressures", "p [bar]",
                                 {column_series(ts, "p_Pd", "p_Pd", 1e-5), column_series(ts, "pressure_p", "p_P", 1e-5),
                                  column_series(ts, "pressure_n", "p_N", 1e-5)}));
    rs.plots.push_back(time_plot("Pressure error", "p_P - p_Pd [mbar]", {column_series(ts, "e_p", "e_p", 1e-2)}));
    rs.plots.push_back(time_plot("Valve openings", "u",
                                 {column_series(ts, "u_P", "u_P"), column_series(ts, "u_N", "u_N")}));
    rs.plots.push_back(time_plot("Sliding variables", "s1 [m/s^2]", {column_series(ts, "s1", "s1")}));
    if (gains.law == runtime::PneumaticLaw::adaptive_smc) {
      rs.plots.push_back(time_plot("Adapted surface coefficient", "c1 [1/s^2]", {column_series(ts, "c1", "c1")}));
      rs.plots.push_back(time_plot("Adapted PD gains", "kp [1/s]",
                                   {column_series(ts, "kp1", "kp1"), column_series(ts, "kp2", "kp2")}));
    }
    report.scenarios.push_back(std::move(rs));
  }
  if (!cmp.rows.empty()) report.comparisons.push_back(cmp);
}

}  // namespace detail

namespace {

const PneumaticScenarioSpec& find_scenario(const PneumaticDesignSpec& spec, const std::string& name) {
  for (const auto& sc : spec.scenarios) {
    if (sc.name == name) return sc;
  }
  std::string names;
  for (const auto& sc : spec.scenarios) names += (names.empty() ? "" : ", ") + sc.name;
  throw std::invalid_argument("--scenario: no scenario '" + name + "' in the design (scenarios: " + names + ")");
}

verify::SimulationResult run_sample(const PneumaticDesignSpec& spec, const runtime::ElectropneumaticSmcGains& g,
                                    const PneumaticScenarioSpec& sc, const std::map<std::string, double>& parameters) {
  verify::Scenario scenario = to_scenario(spec, sc);
  const auto rest = apply_sample_parameters(scenario, parameters);
  if (!rest.empty()) throw std::invalid_argument("campaign parameter '" + rest.begin()->first + "': unknown to electropneumatic");
  verify::ElectropneumaticPlant plant;
  verify::PneumaticLoop loop(g, sc.target, initial_pressure(sc), sc.pressure_noise, sc.seed);
  return verify::simulate(plant, loop, scenario);
}

}  // namespace

verify::SimulationResult simulate_electropneumatic(const PneumaticDesignSpec& spec, const emit::GainSet& gains,
                                                   const std::string& name,
                                                   const std::map<std::string, double>& parameters) {
  return run_sample(spec, electropneumatic_gains(gains), find_scenario(spec, name), parameters);
}

namespace detail {

verify::SampleEvaluator electropneumatic_evaluator(const PneumaticDesignSpec& spec,
                                                   const runtime::ElectropneumaticSmcGains& gains,
                                                   const PneumaticDisturbance& bounds, const std::string& name) {
  const PneumaticScenarioSpec* sc = &find_scenario(spec, name);
  return [&spec, gains, bounds, sc](std::uint64_t, const std::map<std::string, double>& parameters) {
    const verify::SimulationResult r = run_sample(spec, gains, *sc, parameters);
    if (!r.ok()) return sample_outcome(false, r.summary(), {}, {});
    const verify::MetricTable table = metrics_of(*sc, r.series, gains, bounds);
    std::vector<verify::Requirement> checks = sc->has_checks ? sc->checks : spec.requirements;
    checks.push_back({"projection_excess", verify::Comparison::at_most, 1e-9});
    checks.push_back({"singular_samples", verify::Comparison::at_most, 0.0});
    // The comparison metrics (baseline_*, ratios) need the other law's run: not per sample.
    return sample_outcome(true, "", table, verify::check_requirements(checks, table, verify::MissingMetric::skip).checks,
                          r.series);
  };
}

}  // namespace detail

}  // namespace smc::synth::recipes
