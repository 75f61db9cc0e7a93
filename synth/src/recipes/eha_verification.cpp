// Closed-loop verification of an EHA gain set on the evaluation plants P1 and P2
// (verify/eha_plants.hpp, verify/eha_controllers.hpp), with the SPC baseline and the
// uncertainty box's vertices and random samples.
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <stdexcept>

#include "../format_number.hpp"
#include "eha_internal.hpp"
#include "recipe_common.hpp"
#include "smc/verify/eha_controllers.hpp"
#include "smc/verify/eha_plants.hpp"
#include "smc/verify/metrics.hpp"

namespace smc::synth::recipes {
namespace {

std::string num(double v) { return std::isnan(v) ? std::string("-") : synth::detail::format_number(v); }

/// Fraction of the run at its end over which tail_error is taken.
constexpr double kTailFraction = 0.2;
/// Half-width of the window around a reference reversal for reversal_error [s].
constexpr double kReversalWindow = 0.05;

std::map<std::string, double> overrides_for(const EhaDesignSpec& spec, const EhaScenarioSpec& sc,
                                            const std::map<std::string, double>& extra = {}) {
  std::map<std::string, double> o = spec.plant_overrides;
  for (const auto& [k, v] : sc.overrides) o[k] = v;
  for (const auto& [k, v] : extra) o[k] = v;
  return o;
}

verify::Scenario to_scenario(const EhaDesignSpec& spec, const EhaScenarioSpec& sc,
                             const std::map<std::string, double>& extra = {}) {
  verify::Scenario s;
  s.name = sc.name;
  s.duration = sc.duration;
  const auto o = overrides_for(spec, sc, extra);
  const auto it = o.find("initial_position");
  s.reference.initial_value = it == o.end() ? 0.0 : it->second;
  for (const auto& [t, x] : sc.steps) s.reference.moves.push_back({t, x, 0.0});
  if (sc.sine_amplitude > 0.0) s.reference.sines.push_back({sc.sine_amplitude, sc.sine_frequency, 0.0, 0.0});
  if (sc.disturbance_amplitude > 0.0) {
    s.disturbance.sines.push_back({sc.disturbance_amplitude, sc.disturbance_frequency, 0.0, 0.0});
  }
  s.saturation_lower = -spec.u_max;
  s.saturation_upper = spec.u_max;
  s.parameter_set = spec.parameter_set;
  s.parameter_overrides = o;
  s.record_interval = spec.sample_period;
  return s;
}

std::unique_ptr<verify::EhaPlantBase> make_plant(const EhaDesignSpec& spec, const std::string& which) {
  models::EhaParameters base;
  base.sample_period = spec.sample_period;
  if (which == "P2") return std::make_unique<verify::EhaP2Plant>(base);
  return std::make_unique<verify::EhaP1Plant>(base);
}

std::map<std::string, double> parameter_overrides(const models::EhaParameters& p) {
  return {{"mass", p.mass},
          {"piston_area", p.piston_area},
          {"pump_displacement", p.pump_displacement},
          {"bulk_modulus", p.bulk_modulus},
          {"leakage_coefficient", p.leakage_coefficient},
          {"a1", p.friction.quadratic_coefficient},
          {"a2", p.friction.linear_coefficient},
          {"a3", p.friction.coulomb_level}};
}

/// max |r − y| over the last kTailFraction of the run.
double tail_error(const verify::TimeSeries& ts) {
  if (ts.size() == 0) return std::numeric_limits<double>::quiet_NaN();
  const double from = ts.time.back() - kTailFraction * (ts.time.back() - ts.time.front());
  double m = 0.0;
  for (std::size_t k = 0; k < ts.size(); ++k) {
    if (ts.time[k] >= from) m = std::max(m, std::abs(ts.reference[k] - ts.output[k]));
  }
  return m;
}

/// max |r − y| within ±kReversalWindow of each sign change of the reference slope, after
/// the first second (the transient); NaN when the reference never reverses.
double reversal_error(const verify::TimeSeries& ts) {
  double m = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> reversals;
  for (std::size_t k = 2; k < ts.size(); ++k) {
    const double d1 = ts.reference[k - 1] - ts.reference[k - 2];
    const double d2 = ts.reference[k] - ts.reference[k - 1];
    if (ts.time[k] > 1.0 && d1 * d2 < 0.0) reversals.push_back(ts.time[k - 1]);
  }
  if (reversals.empty()) return m;
  m = 0.0;
  std::size_t r = 0;
  for (std::size_t k = 0; k < ts.size(); ++k) {
    while (r < reversals.size() && reversals[r] + kReversalWindow < ts.time[k]) ++r;
    if (r < reversals.size() && std::abs(ts.time[k] - reversals[r]) <= kReversalWindow) {
      m = std::max(m, std::abs(ts.reference[k] - ts.output[k]));
    }
  }
  return m;
}

/// Samples with |S| > φ after S first entered the layer.
double layer_exits(const verify::TimeSeries& ts) {
  const auto* s = ts.column("S");
  const auto* phi = ts.column("phi");
  if (s == nullptr || phi == nullptr) return std::numeric_limits<double>::quiet_NaN();
  bool inside = false;
  double exits = 0.0;
  for (std::size_t k = 0; k < s->size(); ++k) {
    const bool in = std::abs((*s)[k]) <= (*phi)[k] * (1.0 + 1e-9);
    if (inside && !in) exits += 1.0;
    inside = inside || in;
  }
  return exits;
}

/// The friction force along the run [N]: Ff(v) of the quadratic law, or A P_L when P2 is
/// at rest (the static friction that holds it).
std::vector<double> friction_force(const verify::TimeSeries& ts, const models::EhaParameters& p, bool p2) {
  std::vector<double> f;
  const auto* v = ts.column("velocity");
  const auto* pl = ts.column("load_pressure");
  if (v == nullptr) return f;
  const double a1 = p.friction.quadratic_coefficient, a2 = p.friction.linear_coefficient,
               a3 = p.friction.coulomb_level;
  for (std::size_t k = 0; k < v->size(); ++k) {
    const double x = (*v)[k];
    if (p2 && x == 0.0 && pl != nullptr) {
      f.push_back(std::clamp(p.piston_area * (*pl)[k], -a3, a3));
    } else {
      const double sg = x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0);
      f.push_back(a2 * x + (a1 * x * x + a3) * sg);
    }
  }
  return f;
}

emit::Series series(const verify::TimeSeries& ts, const std::vector<double>& y, const std::string& label,
                    double scale = 1.0) {
  return detail::values_series(ts, y, label, scale);
}

emit::Series column(const verify::TimeSeries& ts, const std::string& name, const std::string& label, double scale = 1.0) {
  return detail::column_series(ts, name, label, scale);
}

emit::Plot plot(const std::string& title, const std::string& y, std::vector<emit::Series> s) {
  return detail::time_plot(title, y, std::move(s));
}

std::string unit_of(const std::string& metric) {
  const std::string base = metric.substr(metric.find('.') == std::string::npos ? 0 : metric.find('.') + 1);
  if (base.find("ratio") != std::string::npos) return "";
  if (base.find("time") != std::string::npos || base == "limit_cycle_period") return "s";
  if (base.find("error") != std::string::npos || base == "limit_cycle_amplitude") return "m";
  if (base.find("percent") != std::string::npos) return "%";
  if (base == "chattering_index") return "(rad/s)/s";
  return "";
}

struct Run {
  verify::SimulationResult result;
  verify::MetricTable table;
  std::size_t saturated = 0;
};

Run run_smc(const EhaDesignSpec& spec, const runtime::DiscreteSmcGains& gains, const EhaScenarioSpec& sc,
            const verify::Scenario& scenario) {
  Run r;
  auto plant = make_plant(spec, sc.plant);
  verify::EhaDiscreteSmcLoop loop(gains, scenario.reference);
  r.result = verify::simulate(*plant, loop, scenario);
  r.saturated = loop.saturated_samples();
  if (!r.result.ok()) return r;
  verify::MetricOptions mo;
  mo.settling_band = spec.settling_band;
  mo.sliding_signal = "";
  const auto metrics = verify::compute_metrics(r.result.series, scenario, mo);
  for (const auto& e : metrics.table().entries) {
    // Overall values only; the sliding-variable metrics need a fixed band, the layer
    // metrics below replace them.
    if (e.first.rfind("segment", 0) == 0 || e.first.rfind("s_", 0) == 0 || e.first == "reaching_time") continue;
    r.table.add(e.first, e.second);
  }
  r.table.add("tail_error", tail_error(r.result.series));
  r.table.add("reversal_error", reversal_error(r.result.series));
  r.table.add("layer_exits", layer_exits(r.result.series));
  r.table.add("saturated_samples", static_cast<double>(r.saturated));
  return r;
}

verify::SimulationResult run_spc(const EhaDesignSpec& spec, const runtime::ScheduledProportionalGains& g,
                                 const EhaScenarioSpec& sc, const verify::Scenario& scenario) {
  auto plant = make_plant(spec, sc.plant);
  verify::EhaSpcLoop loop(g, spec.sample_period);
  return verify::simulate(*plant, loop, scenario);
}

const std::vector<verify::Requirement>& requirements_for(const EhaDesignSpec& spec, const EhaScenarioSpec& sc) {
  return sc.has_checks ? sc.checks : spec.requirements;
}

/// The scenario's requirement checks on `table`; a missing metric (e.g.
/// tail_error_ratio_to_spc without a baseline, or a baseline run that failed) fails when
/// `missing_fails` and is skipped otherwise (the box samples, which run the SMC alone).
std::vector<verify::RequirementCheck> checks_for(const EhaDesignSpec& spec, const EhaScenarioSpec& sc,
                                                 const verify::MetricTable& table, bool missing_fails) {
  return verify::check_requirements(requirements_for(spec, sc), table,
                                    missing_fails ? verify::MissingMetric::fail : verify::MissingMetric::skip)
      .checks;
}

}  // namespace

namespace detail {

void verify_eha_scenarios(const EhaDesignSpec& spec, const runtime::DiscreteSmcGains& gains, emit::Report& report,
                          std::vector<std::string>& failures) {
  emit::Table comparison;
  comparison.caption = "SMC vs the SPC baseline (same scenarios, same plants)";
  comparison.header = {"scenario", "plant", "controller", "tail error [m]", "error at reversals [m]", "settling time [s]",
                       "limit cycle"};
  for (const auto& sc : spec.scenarios) {
    const verify::Scenario scenario = to_scenario(spec, sc);
    const models::EhaParameters p = eha_plant_parameters(spec, sc.overrides);
    emit::Scenario rs;
    rs.name = sc.name;
    rs.description = (sc.description.empty() ? scenario.summary() : sc.description) + " (plant " + sc.plant + ")";
    Run smc = run_smc(spec, gains, sc, scenario);
    if (!smc.result.ok()) {
      rs.failure = "simulation failed: " + smc.result.summary();
      failures.push_back("scenario " + sc.name + ": " + rs.failure);
      report.scenarios.push_back(rs);
      continue;
    }
    verify::SimulationResult spc;
    double spc_tail = std::numeric_limits<double>::quiet_NaN();
    if (spec.spc && sc.baseline) {
      spc = run_spc(spec, *spec.spc, sc, scenario);
      if (spc.ok()) {
        spc_tail = tail_error(spc.series);
        smc.table.add("spc_tail_error", spc_tail);
        smc.table.add("tail_error_ratio_to_spc", smc.table.value("tail_error") / spc_tail);
      }
    }
    for (const auto& [name, value] : smc.table.entries) rs.metrics.push_back({name, value, unit_of(name)});
    detail::record_requirement_checks(rs, checks_for(spec, sc, smc.table, true), &unit_of, failures);
    const auto& ts = smc.result.series;
    std::vector<double> err(ts.size());
    for (std::size_t k = 0; k < ts.size(); ++k) err[k] = ts.reference[k] - ts.output[k];
    std::vector<emit::Series> pos = {column(ts, "reference", "reference", 1e3), column(ts, "output", "position (SMC)", 1e3)};
    std::vector<emit::Series> e = {series(ts, err, "error (SMC)", 1e3)};
    std::vector<emit::Series> u = {column(ts, "u", "u (SMC)")};
    std::vector<emit::Series> f = {series(ts, friction_force(ts, p, sc.plant == "P2"), "friction (SMC)")};
    if (spc.ok()) {
      const auto& bs = spc.series;
      std::vector<double> be(bs.size());
      for (std::size_t k = 0; k < bs.size(); ++k) be[k] = bs.reference[k] - bs.output[k];
      pos.push_back(column(bs, "output", "position (SPC)", 1e3));
      e.push_back(series(bs, be, "error (SPC)", 1e3));
      u.push_back(column(bs, "u", "u (SPC)"));
      f.push_back(series(bs, friction_force(bs, p, sc.plant == "P2"), "friction (SPC)"));
    }
    rs.plots.push_back(plot("Position and reference", "position [mm]", pos));
    rs.plots.push_back(plot("Tracking error", "error [mm]", e));
    rs.plots.push_back(plot("Command (pump speed)", "u [rad/s]", u));
    {
      const auto* phi = ts.column("phi");
      std::vector<double> neg;
      if (phi) {
        for (double v : *phi) neg.push_back(-v);
      }
      rs.plots.push_back(plot("Sliding variable and boundary layer", "S [m/s^2]",
                              {column(ts, "S", "S(k)"), column(ts, "phi", "+phi(k)"), series(ts, neg, "-phi(k)")}));
    }
    rs.plots.push_back(plot("Friction force", "Ff [N]", f));
    const auto metric = [&](const char* n) { return smc.table.contains(n) ? smc.table.value(n) : std::nan(""); };
    comparison.rows.push_back({sc.name, sc.plant, "SMC", num(metric("tail_error")), num(metric("reversal_error")),
                               num(metric("settling_time")), metric("limit_cycle") > 0.5 ? "yes" : "no"});
    if (spec.spc && sc.baseline) {
      if (spc.ok()) {
        verify::MetricOptions mo;
        mo.settling_band = spec.settling_band;
        mo.sliding_signal = "";
        const auto bm = verify::compute_metrics(spc.series, scenario, mo).overall;
        comparison.rows.push_back({sc.name, sc.plant, "SPC", num(spc_tail), num(reversal_error(spc.series)),
                                   num(bm.settling_time), bm.limit_cycle.detected ? "yes" : "no"});
      } else {
        comparison.rows.push_back({sc.name, sc.plant, "SPC", "simulation failed: " + spc.summary(), "-", "-", "-"});
      }
    }
    if (spec.spc_case2 && sc.baseline) {
      const auto r100 = run_spc(spec, *spec.spc_case2, sc, scenario);
      if (r100.ok()) {
        const double tail = tail_error(r100.series);
        double scale = sc.sine_amplitude;
        for (const auto& st : sc.steps) scale = std::max(scale, std::abs(st.second - scenario.reference.initial_value));
        comparison.rows.push_back({sc.name, sc.plant, "SPC x100 (Case II gains)", num(tail), num(reversal_error(r100.series)),
                                   "-", tail > scale ? "yes: unstable (error beyond the reference's own size)" : "-"});
        if (tail > scale) {
          report.notes.push_back("Scenario " + sc.name + " (" + sc.plant + "): the x100 SPC gains of Case II are unstable on "
                                 "this model: tail error " + num(tail) + " m exceeds the reference's " + num(scale) + " m.");
        }
      } else {
        comparison.rows.push_back({sc.name, sc.plant, "SPC x100 (Case II gains)", "simulation failed: " + r100.summary(),
                                   "-", "-", "unstable"});
      }
    }
    report.scenarios.push_back(std::move(rs));
  }
  report.comparisons.push_back(comparison);

  // Case III: the first scenario at every vertex of the box and at random samples.
  const auto& box = spec.uncertainty;
  const bool sample_box = (box.vertices || box.random_samples > 0) && !detail::boxed_dimensions(box).empty();
  if (!sample_box) return;
  const auto& sc = spec.scenarios.front();
  const models::EhaParameters nominal = eha_plant_parameters(spec, sc.overrides);
  std::vector<std::pair<std::string, models::EhaParameters>> samples;
  if (box.vertices) {
    const auto vs = detail::box_vertices(nominal, box);
    for (std::size_t i = 0; i < vs.size(); ++i) samples.emplace_back("vertex " + std::to_string(i), vs[i]);
  }
  std::mt19937_64 gen(box.seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int i = 0; i < box.random_samples; ++i) {
    models::EhaUncertaintySet::Coordinates theta{};
    for (const std::size_t d : detail::boxed_dimensions(box)) theta[d] = unit(gen);
    samples.emplace_back("sample " + std::to_string(i), box.set.parameters_at(nominal, theta));
  }
  struct Row {
    std::string name;
    double tail = 0.0;
    bool holds = true;
    std::string why;
    models::EhaParameters p;
  };
  std::vector<Row> rows;
  for (const auto& [name, q] : samples) {
    const verify::Scenario scenario = to_scenario(spec, sc, parameter_overrides(q));
    Row row{name, std::numeric_limits<double>::quiet_NaN(), true, "", q};
    const Run r = run_smc(spec, gains, sc, scenario);
    if (!r.result.ok()) {
      row.holds = false;
      row.why = "simulation failed: " + r.result.summary();
    } else {
      row.tail = r.table.value("tail_error");
      for (const auto& c : checks_for(spec, sc, r.table, false)) {
        if (!c.holds) {
          row.holds = false;
          if (row.why.empty()) row.why = c.summary();
        }
      }
    }
    rows.push_back(row);
  }
  std::sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) {
    if (a.holds != b.holds) return !a.holds;
    return (std::isnan(a.tail) ? HUGE_VAL : a.tail) > (std::isnan(b.tail) ? HUGE_VAL : b.tail);
  });
  emit::Table t;
  t.caption = "Uncertainty set: scenario " + sc.name + " at " + std::to_string(rows.size()) +
              " parameter vectors (worst first, at most 10 shown)";
  t.header = {"sample", "tail error [m]", "requirements", "mass", "piston_area", "pump_displacement", "bulk_modulus",
              "leakage", "a1", "a2", "a3"};
  std::size_t failing = 0;
  for (const auto& r : rows) failing += r.holds ? 0 : 1;
  for (std::size_t i = 0; i < rows.size() && i < 10; ++i) {
    const auto& r = rows[i];
    t.rows.push_back({r.name, num(r.tail), r.holds ? "hold" : "FAIL: " + r.why, num(r.p.mass), num(r.p.piston_area),
                      num(r.p.pump_displacement), num(r.p.bulk_modulus), num(r.p.leakage_coefficient),
                      num(r.p.friction.quadratic_coefficient), num(r.p.friction.linear_coefficient),
                      num(r.p.friction.coulomb_level)});
  }
  report.comparisons.push_back(t);
  report.notes.push_back("Uncertainty set (scenario " + sc.name + "): " + std::to_string(rows.size()) +
                         " parameter vectors simulated, " + std::to_string(failing) + " fail; worst tail error " +
                         (rows.empty() ? std::string("-") : num(rows.front().tail)) + " m (" +
                         (rows.empty() ? std::string("-") : rows.front().name) + ").");
  if (failing > 0) {
    failures.push_back("uncertainty set: " + std::to_string(failing) + " of " + std::to_string(rows.size()) +
                       " parameter vectors fail scenario " + sc.name + " (worst: " + rows.front().name + ", " +
                       rows.front().why + ")");
  }
}

}  // namespace detail

namespace {

const EhaScenarioSpec& find_scenario(const EhaDesignSpec& spec, const std::string& name) {
  for (const auto& sc : spec.scenarios) {
    if (sc.name == name) return sc;
  }
  std::string names;
  for (const auto& sc : spec.scenarios) names += (names.empty() ? "" : ", ") + sc.name;
  throw std::invalid_argument("--scenario: no scenario '" + name + "' in the design (scenarios: " + names + ")");
}

verify::Scenario sample_scenario(const EhaDesignSpec& spec, const EhaScenarioSpec& sc,
                                 const std::map<std::string, double>& parameters) {
  verify::Scenario scenario = to_scenario(spec, sc);
  const auto rest = apply_sample_parameters(scenario, parameters);
  if (!rest.empty()) throw std::invalid_argument("campaign parameter '" + rest.begin()->first + "': unknown to eha");
  return scenario;
}

}  // namespace

verify::SimulationResult simulate_eha(const EhaDesignSpec& spec, const emit::GainSet& gains, const std::string& name,
                                      const std::map<std::string, double>& parameters) {
  const EhaScenarioSpec& sc = find_scenario(spec, name);
  const verify::Scenario scenario = sample_scenario(spec, sc, parameters);
  auto plant = make_plant(spec, sc.plant);
  verify::EhaDiscreteSmcLoop loop(eha_smc_gains(gains), scenario.reference);
  return verify::simulate(*plant, loop, scenario);
}

namespace detail {

verify::SampleEvaluator eha_evaluator(const EhaDesignSpec& spec, const runtime::DiscreteSmcGains& gains,
                                      const std::string& name) {
  const EhaScenarioSpec* sc = &find_scenario(spec, name);
  return [&spec, gains, sc](std::uint64_t, const std::map<std::string, double>& parameters) {
    const verify::Scenario scenario = sample_scenario(spec, *sc, parameters);
    const Run r = run_smc(spec, gains, *sc, scenario);
    if (!r.result.ok()) return sample_outcome(false, r.result.summary(), {}, {});
    return sample_outcome(true, "", r.table, checks_for(spec, *sc, r.table, false), r.result.series);
  };
}

}  // namespace detail

verify::SampleEvaluator eha_sample_evaluator(const EhaDesignSpec& spec, const emit::GainSet& gains,
                                             const std::string& scenario) {
  return detail::eha_evaluator(spec, eha_smc_gains(gains), scenario);
}

}  // namespace smc::synth::recipes
