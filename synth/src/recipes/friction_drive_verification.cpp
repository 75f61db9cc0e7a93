// Closed-loop verification of a friction-drive gain set on the stiff LuGre plant
// (verify/friction_drive_plant.hpp, TR-BDF2): the design's scenarios, the laws of Thm 1 and
// Thm 2 on the ideal case with their Lyapunov functions, the P law's stall against its
// prediction, and the disturbance-regime study.
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include "../format_number.hpp"
#include "friction_drive_internal.hpp"
#include "recipe_common.hpp"
#include "smc/models/friction_drive/disturbance_regime.hpp"
#include "smc/models/friction_drive/dynamics.hpp"
#include "smc/verify/friction_drive_controllers.hpp"
#include "smc/verify/friction_drive_plant.hpp"
#include "smc/verify/metrics.hpp"

namespace smc::synth::recipes {
namespace {

std::string num(double v) { return std::isnan(v) ? std::string("-") : synth::detail::format_number(v); }

constexpr double kTailFraction = 0.1;   // the end of a run over which "final" values are taken
constexpr double kOnTarget = 1e-2;      // |ω − ω_d| [rad/s] at the end: the regime study's "on target"
constexpr double kKickDuration = 0.5;   // [s] the regime study's kick …
constexpr double kKickTorque = 5.0;     // [N m] … added to τ
constexpr double kStallAgreement = 0.01;  // relative: simulated P-law stall vs its prediction

const double kNaN = std::numeric_limits<double>::quiet_NaN();

bool kinematic(runtime::FrictionDriveLaw law) { return law == runtime::FrictionDriveLaw::kinematic; }

verify::Scenario to_scenario(const FrictionDriveDesignSpec& spec, const std::string& name, double duration,
                             double desired_speed, double torque, std::optional<double> kick_time, double kick_duration,
                             double kick_torque, const std::map<std::string, double>& overrides) {
  verify::Scenario s;
  s.name = name;
  s.duration = duration;
  s.reference = verify::Signal::constant(desired_speed);
  s.disturbance = kick_time ? verify::Signal::steps(torque, {*kick_time, *kick_time + kick_duration},
                                                    {torque + kick_torque, torque})
                            : verify::Signal::constant(torque);
  s.parameter_set = spec.parameter_set;
  std::map<std::string, double> o = spec.plant_overrides;
  for (const auto& [k, v] : overrides) o[k] = v;
  s.parameter_overrides = o;
  s.record_interval = std::max(spec.sample_period, duration / 4000.0);
  return s;
}

verify::Scenario to_scenario(const FrictionDriveDesignSpec& spec, const FrictionDriveScenarioSpec& sc) {
  return to_scenario(spec, sc.name, sc.duration, sc.desired_speed, sc.torque, sc.kick_time, sc.kick_duration,
                     sc.kick_torque, sc.overrides);
}

verify::ClosedLoopOptions loop_options(const FrictionDriveDesignSpec& spec) {
  verify::ClosedLoopOptions o;
  o.integrator.method = verify::IntegrationMethod::tr_bdf2;
  o.integrator.relative_tolerance = spec.integrator_tolerance;
  o.integrator.absolute_tolerance = spec.integrator_tolerance * 1e-2;
  return o;
}

verify::SimulationResult simulate_law(const FrictionDriveDesignSpec& spec, const runtime::FrictionDriveGains& gains,
                                      const verify::Scenario& scenario) {
  verify::FrictionDriveLoop loop(gains);
  if (kinematic(gains.law)) {
    verify::FrictionDriveKinematicPlant plant;
    return verify::simulate(plant, loop, scenario, loop_options(spec));
  }
  verify::FrictionDrivePlant plant;
  return verify::simulate(plant, loop, scenario, loop_options(spec));
}

/// What a run shows, from its time series.
struct RunFigures {
  std::vector<double> force, sliding_velocity, speed, lyapunov;
  double final_speed_error = kNaN, final_force = kNaN, final_force_error = kNaN, final_sliding_velocity = kNaN;
  double max_speed_error = kNaN, settling_time = kNaN, saturated_fraction = kNaN;
  double final_speed = kNaN;
  verify::LyapunovCheck lyapunov_check;
  bool has_lyapunov = false;
};

RunFigures figures(const verify::TimeSeries& ts, const models::FrictionDriveParameters& p,
                   const runtime::FrictionDriveGains& g, double desired_speed, double final_torque, double band) {
  RunFigures f;
  const bool kin = kinematic(g.law);
  const auto* slave = ts.column("slave_speed");
  const auto* z = ts.column("bristle_force");
  const auto* master = kin ? ts.column("u") : ts.column("master_speed");
  const auto* sat = ts.column("saturated");
  if (slave == nullptr || z == nullptr || master == nullptr || ts.size() == 0) return f;
  const std::size_t n = ts.size();
  const double t_end = ts.time.back(), from = t_end - kTailFraction * (t_end - ts.time.front());
  f.final_speed_error = f.final_force_error = f.final_sliding_velocity = f.max_speed_error = 0.0;
  double last_outside = ts.time.front();
  bool ever_outside = false;
  double saturated = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double v = models::friction_drive_sliding_velocity(p, (*slave)[k], (*master)[k]);
    const double force = models::friction_drive_contact(p, (*z)[k], v).force;
    const double e = (*slave)[k] - desired_speed;
    f.force.push_back(force);
    f.sliding_velocity.push_back(v);
    f.max_speed_error = std::max(f.max_speed_error, std::abs(e));
    if (std::abs(e) > band) {
      last_outside = ts.time[k];
      ever_outside = true;
    }
    if (ts.time[k] >= from) {
      f.final_speed_error = std::max(f.final_speed_error, std::abs(e));
      f.final_force_error = std::max(f.final_force_error, std::abs(force - final_torque / p.slave_radius));
      f.final_sliding_velocity = std::max(f.final_sliding_velocity, std::abs(v));
    }
    if (sat != nullptr) saturated += (*sat)[k] > 0.5 ? 1.0 : 0.0;
    if (g.law == runtime::FrictionDriveLaw::kinematic && g.ki == 0.0) {
      f.lyapunov.push_back(verify::friction_drive_kinematic_lyapunov(p, g.k, (*slave)[k], desired_speed, (*z)[k]));
    } else if (g.law == runtime::FrictionDriveLaw::master_slave) {
      f.lyapunov.push_back(
          verify::friction_drive_master_slave_lyapunov(p, (*slave)[k], (*master)[k], desired_speed, (*z)[k]));
    }
  }
  f.final_speed = slave->back();
  f.final_force = f.force.back();
  f.settling_time = std::abs(slave->back() - desired_speed) > band ? kNaN : (ever_outside ? last_outside : 0.0);
  f.saturated_fraction = saturated / static_cast<double>(n);
  if (!f.lyapunov.empty()) {
    f.lyapunov_check = verify::check_lyapunov_non_increasing(ts.time, f.lyapunov);
    f.has_lyapunov = true;
  }
  return f;
}

std::string unit_of(const std::string& metric) {
  if (metric.find("speed_error") != std::string::npos || metric == "final_speed") return "rad/s";
  if (metric.find("force") != std::string::npos) return "N";
  if (metric.find("sliding_velocity") != std::string::npos) return "m/s";
  if (metric.find("time") != std::string::npos) return "s";
  return "";
}

verify::MetricTable metric_table(const RunFigures& f) {
  verify::MetricTable t;
  t.add("final_speed_error", f.final_speed_error);
  t.add("max_speed_error", f.max_speed_error);
  t.add("settling_time", f.settling_time);
  t.add("final_speed", f.final_speed);
  t.add("final_force", f.final_force);
  t.add("final_force_error", f.final_force_error);
  t.add("final_sliding_velocity", f.final_sliding_velocity);
  t.add("saturated_fraction", f.saturated_fraction);
  if (f.has_lyapunov) t.add("lyapunov_rise", f.lyapunov_check.largest_rise);
  return t;
}

runtime::FrictionDriveGains law_gains(const runtime::FrictionDriveGains& g, runtime::FrictionDriveLaw law,
                                      const FrictionDriveDesignSpec& spec) {
  runtime::FrictionDriveGains out = g;
  out.law = law;
  out.kp = 0.0;
  out.ki = 0.0;
  if (kinematic(law) && !kinematic(g.law)) {
    // Thm 1's command is a master speed: give it room for the scenarios' speeds.
    double speed = 0.0;
    for (const auto& sc : spec.scenarios) speed = std::max(speed, std::abs(sc.desired_speed));
    out.u_max = std::max(10.0, 4.0 * g.slave_radius * speed / g.master_radius);
  }
  return out;
}

}  // namespace

namespace detail {

void verify_friction_drive_scenarios(const FrictionDriveDesignSpec& spec, const runtime::FrictionDriveGains& gains,
                                     emit::Report& report, std::vector<std::string>& failures) {
  const models::FrictionDriveParameters p = friction_drive_parameters(spec);
  emit::Table stall;
  stall.caption = "The master-slave P law alone (Thm 2) under the scenarios' torque: predicted vs simulated stall";
  stall.header = {"scenario", "tau [N m]", "predicted omega [rad/s]", "simulated omega [rad/s]", "agrees"};
  for (const auto& sc : spec.scenarios) {
    const verify::Scenario scenario = to_scenario(spec, sc);
    const models::FrictionDriveParameters q = friction_drive_parameters(spec, sc.overrides);
    emit::Scenario rs;
    rs.name = sc.name;
    rs.description = sc.description.empty() ? scenario.summary() : sc.description;
    const verify::SimulationResult r = simulate_law(spec, gains, scenario);
    if (!r.ok()) {
      rs.failure = "simulation failed: " + r.summary();
      failures.push_back("scenario " + sc.name + ": " + rs.failure);
      report.scenarios.push_back(rs);
      continue;
    }
    const RunFigures f = figures(r.series, q, gains, sc.desired_speed, sc.torque, spec.settling_band);
    const verify::MetricTable table = metric_table(f);
    for (const auto& [name, value] : table.entries) rs.metrics.push_back({name, value, unit_of(name)});
    const auto checks =
        verify::check_requirements(sc.has_checks ? sc.checks : spec.requirements, table, verify::MissingMetric::fail);
    record_requirement_checks(rs, checks.checks, &unit_of, failures);
    if (f.has_lyapunov && sc.torque == 0.0 && !sc.kick_time) {
      const bool holds = f.lyapunov_check.holds(spec.lyapunov_tolerance);
      rs.requirements.push_back(emit::Requirement::check("lyapunov_rise (Thm " + std::string(kinematic(gains.law) ? "1" : "2") + ")",
                                                         f.lyapunov_check.largest_rise, verify::Comparison::at_most,
                                                         spec.lyapunov_tolerance));
      if (!holds) {
        failures.push_back("scenario " + sc.name + ": the Lyapunov function rises by " + num(f.lyapunov_check.largest_rise) +
                           " (relative) at t = " + num(f.lyapunov_check.rise_time) + " s");
      }
    }
    const auto& ts = r.series;
    std::vector<double> tau_over_r(ts.size());
    for (std::size_t k = 0; k < ts.size(); ++k) tau_over_r[k] = scenario.disturbance.value(ts.time[k]) / q.slave_radius;
    rs.plots.push_back(time_plot("Slave speed", "omega [rad/s]",
                                 {column_series(ts, "reference", "omega_d"), column_series(ts, "slave_speed", "omega")}));
    rs.plots.push_back(time_plot("Friction force", "F [N]",
                                 {values_series(ts, f.force, "F"), values_series(ts, tau_over_r, "tau / r")}));
    rs.plots.push_back(time_plot("Sliding velocity", "v~ [m/s]", {values_series(ts, f.sliding_velocity, "v~")}));
    rs.plots.push_back(time_plot(kinematic(gains.law) ? "Command (master speed)" : "Command (master torque)",
                                 kinematic(gains.law) ? "u [rad/s]" : "u [N m]", {column_series(ts, "u", "u")}));
    if (gains.ki > 0.0) rs.plots.push_back(time_plot("Integral of the speed error", "eta [rad]", {column_series(ts, "eta", "eta")}));
    if (f.has_lyapunov) rs.plots.push_back(time_plot("Lyapunov function", "V [J]", {values_series(ts, f.lyapunov, "V")}));
    report.scenarios.push_back(std::move(rs));

    // The P law alone against the scenario's torque (the paper's "settles off target").
    if (sc.torque != 0.0 && !sc.kick_time && !kinematic(gains.law) &&
        models::friction_drive_regime(q, sc.torque) == models::FrictionDriveRegime::recovering) {
      const auto pg = law_gains(gains, runtime::FrictionDriveLaw::master_slave, spec);
      const auto pr = simulate_law(spec, pg, scenario);
      const double predicted = sc.desired_speed + q.master_radius * q.master_radius * sc.torque /
                                                      (q.slave_radius * q.slave_radius * pg.k);
      const double simulated = pr.ok() ? pr.series.column("slave_speed")->back() : kNaN;
      const bool agrees = std::abs(simulated - predicted) <= kStallAgreement * std::abs(predicted);
      stall.rows.push_back({sc.name, num(sc.torque), num(predicted), num(simulated), agrees ? "yes" : "NO"});
    }
  }
  if (!stall.rows.empty()) report.comparisons.push_back(stall);

  // Thm 1 and Thm 2 on the first scenario without disturbance, with their Lyapunov functions.
  const FrictionDriveScenarioSpec* ideal = nullptr;
  for (const auto& sc : spec.scenarios) {
    if (sc.torque == 0.0 && !sc.kick_time) {
      ideal = &sc;
      break;
    }
  }
  if (spec.compare_laws && ideal != nullptr) {
    emit::Table t;
    t.caption = "The laws of Thm 1 and Thm 2 on the ideal case (" + ideal->name + "), same k";
    t.header = {"law", "final |omega - omega_d| [rad/s]", "final |F| [N]", "V(0) [J]", "V(end) [J]", "largest rise of V",
                "Lyapunov non-increasing"};
    for (const auto law : {runtime::FrictionDriveLaw::kinematic, runtime::FrictionDriveLaw::master_slave}) {
      const auto lg = law_gains(gains, law, spec);
      const auto lr = simulate_law(spec, lg, to_scenario(spec, *ideal));
      if (!lr.ok()) {
        failures.push_back(std::string("law comparison: ") + runtime::to_string(law) + " simulation failed: " + lr.summary());
        continue;
      }
      const RunFigures f = figures(lr.series, friction_drive_parameters(spec, ideal->overrides), lg, ideal->desired_speed, 0.0,
                                   spec.settling_band);
      const bool holds = f.lyapunov_check.holds(spec.lyapunov_tolerance);
      t.rows.push_back({std::string(runtime::to_string(law)) + (kinematic(law) ? " (Thm 1)" : " (Thm 2)"),
                        num(f.final_speed_error), num(std::abs(f.final_force)), num(f.lyapunov_check.initial),
                        num(f.lyapunov_check.final), num(f.lyapunov_check.largest_rise), holds ? "yes" : "NO"});
      if (!holds) {
        failures.push_back(std::string("law comparison: the Lyapunov function of the ") + runtime::to_string(law) +
                           " law rises by " + num(f.lyapunov_check.largest_rise) + " at t = " +
                           num(f.lyapunov_check.rise_time) + " s");
      }
    }
    report.comparisons.push_back(t);
  }

  // The regime study: prediction vs simulation from rest and after a kick.
  if (!spec.regime_torques.empty()) {
    emit::Table t;
    t.caption = "Disturbance regimes (robust law): predicted from the contact, shown by simulation (" +
                num(spec.regime_duration) + " s runs, kick of +" + num(kKickTorque) + " N m for " + num(kKickDuration) +
                " s at " + num(spec.regime_duration / 2) + " s)";
    t.header = {"tau [N m]", "predicted regime", "from rest: final omega [rad/s]", "final F [N]", "after kick: final omega [rad/s]",
                "simulation agrees"};
    for (const double tau : spec.regime_torques) {
      const auto regime = models::friction_drive_regime(p, tau);
      const double wd = spec.scenarios.front().desired_speed;
      const auto rest = simulate_law(spec, gains,
                                     to_scenario(spec, "regime rest", spec.regime_duration, wd, tau, std::nullopt, 0.0, 0.0, {}));
      const auto kick = simulate_law(spec, gains, to_scenario(spec, "regime kick", spec.regime_duration, wd, tau,
                                                              spec.regime_duration / 2, kKickDuration, kKickTorque, {}));
      if (!rest.ok() || !kick.ok()) {
        failures.push_back("regime study at tau = " + num(tau) + ": simulation failed: " + (rest.ok() ? kick : rest).summary());
        continue;
      }
      const RunFigures fr = figures(rest.series, p, gains, wd, tau, spec.settling_band);
      const RunFigures fk = figures(kick.series, p, gains, wd, tau, spec.settling_band);
      const bool rest_on = std::abs(fr.final_speed - wd) < kOnTarget;
      const bool kick_on = std::abs(fk.final_speed - wd) < kOnTarget;
      bool agrees = true;
      std::string why;
      switch (regime) {
        case models::FrictionDriveRegime::recovering:
          agrees = rest_on && kick_on;
          why = "expected on target from rest and after the kick";
          break;
        case models::FrictionDriveRegime::bistable:
          agrees = !kick_on;
          why = "expected a persistent slip after the kick";
          if (!rest_on) why += " (from rest it did not stick either: the transient overshoots the stiction)";
          break;
        case models::FrictionDriveRegime::no_equilibrium:
          agrees = !rest_on;
          why = "expected a runaway";
          break;
      }
      t.rows.push_back({num(tau), models::to_string(regime), num(fr.final_speed), num(fr.final_force), num(fk.final_speed),
                        agrees ? "yes" : "NO: " + why});
      if (!agrees) {
        failures.push_back("regime study at tau = " + num(tau) + ": the simulation contradicts the predicted regime " +
                           models::to_string(regime) + " (" + why + ")");
      }
    }
    report.comparisons.push_back(t);
  }
}

}  // namespace detail

namespace {

const FrictionDriveScenarioSpec& find_scenario(const FrictionDriveDesignSpec& spec, const std::string& name) {
  for (const auto& sc : spec.scenarios) {
    if (sc.name == name) return sc;
  }
  std::string names;
  for (const auto& sc : spec.scenarios) names += (names.empty() ? "" : ", ") + sc.name;
  throw std::invalid_argument("--scenario: no scenario '" + name + "' in the design (scenarios: " + names + ")");
}

verify::Scenario sample_scenario(const FrictionDriveDesignSpec& spec, const FrictionDriveScenarioSpec& sc,
                                 const std::map<std::string, double>& parameters) {
  verify::Scenario scenario = to_scenario(spec, sc);
  const auto rest = apply_sample_parameters(scenario, parameters);
  if (!rest.empty()) throw std::invalid_argument("campaign parameter '" + rest.begin()->first + "': unknown to friction_drive");
  return scenario;
}

}  // namespace

verify::SimulationResult simulate_friction_drive(const FrictionDriveDesignSpec& spec, const emit::GainSet& gains,
                                                 const std::string& name,
                                                 const std::map<std::string, double>& parameters) {
  return simulate_law(spec, friction_drive_gains(gains), sample_scenario(spec, find_scenario(spec, name), parameters));
}

namespace detail {

verify::SampleEvaluator friction_drive_evaluator(const FrictionDriveDesignSpec& spec,
                                                 const runtime::FrictionDriveGains& gains, const std::string& name) {
  const FrictionDriveScenarioSpec* sc = &find_scenario(spec, name);
  return [&spec, gains, sc](std::uint64_t, const std::map<std::string, double>& parameters) {
    const verify::Scenario scenario = sample_scenario(spec, *sc, parameters);
    const verify::SimulationResult r = simulate_law(spec, gains, scenario);
    if (!r.ok()) return sample_outcome(false, r.summary(), {}, {});
    std::map<std::string, double> plant;
    for (const auto& [k, v] : scenario.parameter_overrides) plant[k] = v;
    const models::FrictionDriveParameters q = friction_drive_parameters(spec, plant);
    const RunFigures f = figures(r.series, q, gains, sc->desired_speed, sc->torque, spec.settling_band);
    const verify::MetricTable table = metric_table(f);
    return sample_outcome(true, "", table,
                          verify::check_requirements(sc->has_checks ? sc->checks : spec.requirements, table,
                                                     verify::MissingMetric::skip)
                              .checks,
                          r.series);
  };
}

}  // namespace detail

verify::SampleEvaluator friction_drive_sample_evaluator(const FrictionDriveDesignSpec& spec, const emit::GainSet& gains,
                                                        const std::string& scenario) {
  return detail::friction_drive_evaluator(spec, friction_drive_gains(gains), scenario);
}

}  // namespace smc::synth::recipes
