// The electropneumatic recipe (recipes/electropneumatic.hpp): flow-model identification,
// surfaces, envelope, disturbance bounds and switching gains, invertibility and opening
// checks, gain set and report. Closed-loop verification is in electropneumatic_verification.cpp.
#include "smc/synth/recipes/electropneumatic.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "../format_number.hpp"
#include "electropneumatic_internal.hpp"
#include "recipe_common.hpp"
#include "smc/models/electropneumatic/control_model.hpp"
#include "smc/models/electropneumatic/dynamics.hpp"
#include "smc/models/electropneumatic/iso6358_valve.hpp"
#include "smc/runtime/reference_filter.hpp"

namespace smc::synth::recipes {
namespace {

std::string num(double v) { return synth::detail::format_number(v); }

/// Step 3: the operating envelope along every scenario's reference (e = 0), and the
/// flow-model errors there.
struct Envelope {
  double p_min = HUGE_VAL, p_max = -HUGE_VAL;  ///< chamber pressures visited [Pa]
  double opening = 0.0;          ///< max |u_X| of the feed-forward (fitted model)
  double min_det_g = HUGE_VAL;   ///< min det G(x) (fitted ψ)
  double min_psi = HUGE_VAL;     ///< min fitted ψ at the visited pressures and signs
  double flow_term1 = 0.0;       ///< max |S_P k r T δq_P/V_P − S_N k r T δq_N/V_N|/M [m/s³]
  double flow_term2 = 0.0;       ///< max k r T |δq_P|/V_P [Pa/s]
  double max_flow_error = 0.0;   ///< max |δq| [kg/s]
  double velocity = 0.0, acceleration = 0.0;  ///< max |ẏ_d|, |ÿ_d|
  std::size_t points = 0;
};

void add_to_envelope(const PneumaticDesignSpec& spec, const PneumaticScenarioSpec& sc,
                     const models::FlowPolynomialModel& model, Envelope& env) {
  const models::ElectropneumaticParameters p = electropneumatic_parameters(spec, sc.overrides, sc.parameter_set);
  const double krt = p.polytropic_index * p.gas_constant * p.temperature;
  runtime::LagCascadeReference yref, pref;
  yref.setup(4, sc.target.position_bandwidth, spec.sample_period);
  pref.setup(2, sc.target.pressure_bandwidth, spec.sample_period);
  yref.reset(sc.overrides.count("initial_position") ? sc.overrides.at("initial_position") : sc.target.offset);
  pref.reset(sc.overrides.count("initial_pressure_p") ? sc.overrides.at("initial_pressure_p") : sc.target.pressure);
  const auto steps = static_cast<long>(std::floor(sc.duration / spec.sample_period));
  for (long k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * spec.sample_period;
    const runtime::ReferenceSample y = yref.step(sc.target.position_at(t));
    const runtime::ReferenceSample pp = pref.step(sc.target.pressure);
    const double v = y.rate, a = y.acceleration;
    // The control model's trajectory (Assumption 3: no dry friction, as the controller
    // computes it); dry friction shifts p_N by up to ±F_S/S_N, counted in the pressure range.
    const double pn = (p.area_p * pp.value - p.viscous_friction * v - p.external_force() + sc.disturbance_force -
                       p.mass * a) / p.area_n;
    const double dpn = (p.area_p * pp.rate - p.viscous_friction * a - p.mass * y.jerk) / p.area_n;
    const double shift = p.static_friction / p.area_n;
    const double vp = p.volume_p(y.value), vn = p.volume_n(y.value);
    const double qp = (pp.rate + p.polytropic_index * p.area_p * pp.value * v / vp) * vp / krt;
    const double qn = (dpn - p.polytropic_index * p.area_n * pn * v / vn) * vn / krt;
    const double dqp = qp - model.phi_at(pp.value), dqn = qn - model.phi_at(pn);
    const double psi_p = model.psi_at(pp.value, dqp), psi_n = model.psi_at(pn, dqn);
    const double up = dqp / psi_p, un = dqn / psi_n;
    // What the evaluation valve delivers at those openings, against the fitted model.
    const double ep = models::servo_distributor_mass_flow(p, up, pp.value) - qp;
    const double en = models::servo_distributor_mass_flow(p, un, pn) - qn;
    env.p_min = std::min({env.p_min, pp.value, pn - shift});
    env.p_max = std::max({env.p_max, pp.value, pn + shift});
    env.opening = std::max({env.opening, std::abs(up), std::abs(un)});
    env.min_psi = std::min({env.min_psi, psi_p, psi_n});
    models::ElectropneumaticState x;
    x.position = y.value;
    x.velocity = v;
    x.pressure_p = pp.value;
    x.pressure_n = pn;
    env.min_det_g = std::min(env.min_det_g, models::pneumatic_lie_derivatives(p, model, x, up, un).determinant());
    env.flow_term1 = std::max(env.flow_term1, std::abs(p.area_p * krt * ep / vp - p.area_n * krt * en / vn) / p.mass);
    env.flow_term2 = std::max(env.flow_term2, krt * std::abs(ep) / vp);
    env.max_flow_error = std::max({env.max_flow_error, std::abs(ep), std::abs(en)});
    env.velocity = std::max(env.velocity, std::abs(v));
    env.acceleration = std::max(env.acceleration, std::abs(a));
    ++env.points;
  }
}

void copy_coefficients(const std::array<double, 6>& from, double (&to)[6]) {
  for (std::size_t i = 0; i < 6; ++i) to[i] = from[i];
}

const char* law_name(runtime::PneumaticLaw law) {
  return law == runtime::PneumaticLaw::adaptive_smc ? "adaptive SMC with moving surface" : "classic MIMO SMC";
}

/// The gain set's entries, in the C struct's field order.
std::vector<emit::GainValue> gain_values(const runtime::ElectropneumaticSmcGains& g) {
  std::vector<emit::GainValue> v = {
      {"law", static_cast<double>(static_cast<int>(g.law)), "", "SMC_PNEUMATIC_LAW_* (0 classic, 1 adaptive)"},
      {"mass", g.mass, "kg", "M"},
      {"area_p", g.area_p, "m^2", "S_P"},
      {"area_n", g.area_n, "m^2", "S_N"},
      {"dead_volume_p", g.dead_volume_p, "m^3", "V_DP"},
      {"dead_volume_n", g.dead_volume_n, "m^3", "V_DN"},
      {"stroke", g.stroke, "m", "l"},
      {"polytropic_index", g.polytropic_index, "", "k"},
      {"gas_constant", g.gas_constant, "J/(kg K)", "r"},
      {"temperature", g.temperature, "K", "T_s"},
      {"viscous_friction", g.viscous_friction, "N s/m", "b_v"},
      {"atmospheric_pressure", g.atmospheric_pressure, "Pa", "P_E"},
      {"pressure_center", g.pressure_center, "Pa", "flow polynomial variable centre"},
      {"pressure_half_range", g.pressure_half_range, "Pa", "flow polynomial variable scale"},
      {"psi_min", g.psi_min, "kg/s", "floor of psi"}};
  const auto poly = [&v](const char* side, const char* which, const double (&c)[6], const char* unit) {
    for (int i = 0; i < 6; ++i) {
      v.push_back({std::string("flow_") + side + "_" + which + "_" + std::to_string(i), c[i], unit,
                   std::string("chamber ") + (side[0] == 'p' ? "P" : "N") + " " + which + ", xi^" + std::to_string(i)});
    }
  };
  poly("p", "phi", g.flow_p.phi, "kg/s");
  poly("p", "psi_fill", g.flow_p.psi_fill, "kg/s");
  poly("p", "psi_exhaust", g.flow_p.psi_exhaust, "kg/s");
  poly("n", "phi", g.flow_n.phi, "kg/s");
  poly("n", "psi_fill", g.flow_n.psi_fill, "kg/s");
  poly("n", "psi_exhaust", g.flow_n.psi_exhaust, "kg/s");
  const std::vector<emit::GainValue> rest = {
      {"c1", g.c1, "1/s^2", "surface s1 = c1 e + c2 de + dde"},
      {"c2", g.c2, "1/s", "surface"},
      {"eta1", g.eta1, "m/s^3", "switching gain of s1 (classic SMC)"},
      {"eta2", g.eta2, "Pa/s", "switching gain of s2 (classic SMC)"},
      {"layer1", g.layer1, "m/s^2", "boundary layer of s1 (0: sign)"},
      {"layer2", g.layer2, "Pa", "boundary layer of s2 (0: sign)"},
      {"kp1", g.kp1, "1/s", "initial adaptive PD gain"},
      {"kd1", g.kd1, "", "initial adaptive PD gain"},
      {"kp2", g.kp2, "1/s", "initial adaptive PD gain"},
      {"kd2", g.kd2, "", "initial adaptive PD gain"},
      {"gamma_kp1", g.gamma_kp1, "", "adaptation gain"},
      {"gamma_kd1", g.gamma_kd1, "", "adaptation gain"},
      {"gamma_kp2", g.gamma_kp2, "", "adaptation gain"},
      {"gamma_kd2", g.gamma_kd2, "", "adaptation gain"},
      {"theta_bound1", g.theta_bound1, "", "projection radius of (kp1, kd1)"},
      {"theta_bound2", g.theta_bound2, "", "projection radius of (kp2, kd2)"},
      {"gamma_c1", g.gamma_c1, "", "surface adaptation gain"},
      {"gamma_c2", g.gamma_c2, "", "surface adaptation gain"},
      {"c1_min", g.c1_min, "1/s^2", "projection box of c1"},
      {"c1_max", g.c1_max, "1/s^2", "projection box of c1"},
      {"c2_min", g.c2_min, "1/s", "projection box of c2"},
      {"c2_max", g.c2_max, "1/s", "projection box of c2"},
      {"sdot_filter", g.sdot_filter, "s", "time constant of the s-rate filter"},
      {"ts", g.ts, "s", "sample period"},
      {"u_max", g.u_max, "", "valve opening limit"}};
  v.insert(v.end(), rest.begin(), rest.end());
  return v;
}

}  // namespace

runtime::ElectropneumaticSmcGains electropneumatic_gains(const emit::GainSet& gs) {
  runtime::ElectropneumaticSmcGains g;
  const double law = gs.value("law");
  if (law != 0.0 && law != 1.0) throw std::invalid_argument("gain set: law must be 0 or 1");
  g.law = static_cast<runtime::PneumaticLaw>(static_cast<int>(law));
  // Every field by name through the emission table (same names, same order).
  const std::vector<emit::GainValue> names = gain_values(g);
  runtime::ElectropneumaticSmcGains out = g;
  double* scalars[] = {&out.mass, &out.area_p, &out.area_n, &out.dead_volume_p, &out.dead_volume_n, &out.stroke,
                       &out.polytropic_index, &out.gas_constant, &out.temperature, &out.viscous_friction,
                       &out.atmospheric_pressure, &out.pressure_center, &out.pressure_half_range, &out.psi_min};
  std::size_t k = 1;
  for (double* f : scalars) *f = gs.value(names[k++].name);
  for (auto* poly : {&out.flow_p, &out.flow_n}) {
    for (double* c : {poly->phi, poly->psi_fill, poly->psi_exhaust}) {
      for (int i = 0; i < 6; ++i) c[i] = gs.value(names[k++].name);
    }
  }
  double* tail[] = {&out.c1, &out.c2, &out.eta1, &out.eta2, &out.layer1, &out.layer2, &out.kp1, &out.kd1, &out.kp2,
                    &out.kd2, &out.gamma_kp1, &out.gamma_kd1, &out.gamma_kp2, &out.gamma_kd2, &out.theta_bound1,
                    &out.theta_bound2, &out.gamma_c1, &out.gamma_c2, &out.c1_min, &out.c1_max, &out.c2_min,
                    &out.c2_max, &out.sdot_filter, &out.ts, &out.u_max};
  for (double* f : tail) *f = gs.value(names[k++].name);
  return out;
}

namespace {

using detail::Cert;

/// Steps 1–4: the identified flow model, the surface, the envelope and the disturbance bounds.
struct Analysis {
  FlowFitResult fit;
  Envelope env;
  double c1 = 0.0, c2 = 0.0, friction_term = 0.0;
  detail::PneumaticDisturbance bounds;
};

Analysis analyse(const PneumaticDesignSpec& spec) {
  Analysis a;
  const models::ElectropneumaticParameters p = electropneumatic_parameters(spec);
  // 1. Identification.
  a.fit = fit_flow_model(p, spec.fit, spec.fit_tolerance);
  // 2. Surface.
  a.c1 = spec.poles.first * spec.poles.second;
  a.c2 = -(spec.poles.first + spec.poles.second);
  // 3. Envelope.
  if (a.fit.status != FlowFitStatus::numerical_failure) {
    for (const auto& sc : spec.scenarios) add_to_envelope(spec, sc, a.fit.model, a.env);
  }
  // 4. Disturbance bounds: the controller's acceleration has no dry friction, so s1 sees
  //    c2 (F_f + d)/M; the flow-model errors enter through G.
  const bool adaptive = spec.law == runtime::PneumaticLaw::adaptive_smc;
  const double c2_eff = adaptive ? std::max(a.c2, spec.c2_range.second) : a.c2;
  a.friction_term = c2_eff * (p.static_friction + spec.disturbance_bound) / p.mass;
  a.bounds.d1 = a.friction_term + a.env.flow_term1;
  a.bounds.d2 = a.env.flow_term2;
  return a;
}

RecipeOutcome run(const PneumaticDesignSpec& spec, const std::optional<emit::GainSet>& given, bool closed_loop) {
  RecipeOutcome out;
  emit::Report& rep = out.report;
  const models::ElectropneumaticParameters p = electropneumatic_parameters(spec);
  std::vector<Cert> certs;
  const bool adaptive = spec.law == runtime::PneumaticLaw::adaptive_smc;

  const Analysis an = analyse(spec);
  const FlowFitResult& fit = an.fit;
  const Envelope& env = an.env;
  const double c1 = an.c1, c2 = an.c2, friction_term = an.friction_term;
  const detail::PneumaticDisturbance bounds = an.bounds;
  double eta1 = spec.eta1.value_or(spec.eta_margin * bounds.d1);
  double eta2 = spec.eta2.value_or(spec.eta_margin * bounds.d2);

  runtime::ElectropneumaticSmcGains g;
  g.law = spec.law;
  g.mass = p.mass;
  g.area_p = p.area_p;
  g.area_n = p.area_n;
  g.dead_volume_p = p.dead_volume_p;
  g.dead_volume_n = p.dead_volume_n;
  g.stroke = p.stroke;
  g.polytropic_index = p.polytropic_index;
  g.gas_constant = p.gas_constant;
  g.temperature = p.temperature;
  g.viscous_friction = p.viscous_friction;
  g.atmospheric_pressure = p.atmospheric_pressure;
  g.pressure_center = fit.model.pressure_center;
  g.pressure_half_range = fit.model.pressure_half_range;
  const double centre = 0.5 * (spec.fit.operating_min + spec.fit.operating_max);
  g.psi_min = std::max(spec.psi_floor * fit.model.psi_at(centre, 1.0), std::numeric_limits<double>::min());
  copy_coefficients(fit.model.phi, g.flow_p.phi);
  copy_coefficients(fit.model.psi_fill, g.flow_p.psi_fill);
  copy_coefficients(fit.model.psi_exhaust, g.flow_p.psi_exhaust);
  g.flow_n = g.flow_p;  // identical servo-distributors
  g.c1 = c1;
  g.c2 = c2;
  g.eta1 = eta1;
  g.eta2 = eta2;
  g.layer1 = spec.layer1;
  g.layer2 = spec.layer2;
  g.kp1 = spec.kp1;
  g.kd1 = spec.kd1;
  g.kp2 = spec.kp2;
  g.kd2 = spec.kd2;
  g.gamma_kp1 = spec.gamma_kp1;
  g.gamma_kd1 = spec.gamma_kd1;
  g.gamma_kp2 = spec.gamma_kp2;
  g.gamma_kd2 = spec.gamma_kd2;
  g.theta_bound1 = spec.theta_bound1;
  g.theta_bound2 = spec.theta_bound2;
  g.gamma_c1 = spec.gamma_c1;
  g.gamma_c2 = spec.gamma_c2;
  g.c1_min = spec.c1_range.first;
  g.c1_max = spec.c1_range.second;
  g.c2_min = spec.c2_range.first;
  g.c2_max = spec.c2_range.second;
  g.sdot_filter = spec.sdot_filter;
  g.ts = spec.sample_period;
  g.u_max = spec.u_max;
  if (given) {
    g = electropneumatic_gains(*given);
    eta1 = g.eta1;
    eta2 = g.eta2;
    if (std::abs(g.c1 - c1) > 1e-9 * c1 || std::abs(g.c2 - c2) > 1e-9 * c2) {
      out.failures.push_back("the gain file's c1, c2 differ from the design's surface poles");
    }
    if (g.law != spec.law) out.failures.push_back("the gain file's law differs from controller.law");
    if (g.ts != spec.sample_period) out.failures.push_back("the gain file's ts differs from controller.sample_period");
    if (g.u_max > spec.u_max) out.failures.push_back("the gain file's u_max exceeds controller.u_max");
    if (g.mass != p.mass || g.area_p != p.area_p || g.area_n != p.area_n || g.dead_volume_p != p.dead_volume_p) {
      out.failures.push_back("the gain file's plant model differs from the design's plant");
    }
    detail::reject_failing_recorded_certificates(out, *given);
  }

  {
    Cert c;
    c.name = "flow model identified (max relative error over the operating band <= " + num(spec.fit_tolerance) + ")";
    c.method = "degree-" + std::to_string(spec.fit.degree) +
               " least squares on the ISO 6358 static characteristic (Eigen BDCSVD), errors / full-scale flow";
    c.holds = fit.status != FlowFitStatus::numerical_failure && fit.status != FlowFitStatus::not_solved &&
              fit.max_relative_error_operating <= spec.fit_tolerance;
    c.margin = spec.fit_tolerance - fit.max_relative_error_operating;
    c.detail = fit.summary() + "; operating band " + num(spec.fit.operating_min) + " .. " + num(spec.fit.operating_max) +
               " Pa, fit range " + num(spec.fit.pressure_min) + " .. " + num(spec.fit.pressure_max) + " Pa";
    certs.push_back(c);
  }
  {
    Cert c;
    c.name = "fitted psi > 0 over the operating band (no G entry flips sign)";
    c.method = "min of psi_fill, psi_exhaust on the operating band";
    c.unit = "kg/s";
    c.holds = fit.min_psi_operating > 0.0;
    c.margin = fit.min_psi_operating;
    c.detail = "min psi = " + num(fit.min_psi_operating) + " kg/s; the runtime floors psi at psi_min = " + num(g.psi_min);
    certs.push_back(c);
  }
  {
    Cert c;
    c.name = adaptive ? "moving surface Hurwitz over the whole projection box" : "surface Hurwitz (s^2 + c2 s + c1)";
    c.method = "second order: Hurwitz iff c1 > 0 and c2 > 0; slowest pole real part at the box's corners";
    c.unit = "1/s";
    const auto slowest = [](double a1, double a2) {
      const double disc = a2 * a2 - 4.0 * a1;
      return disc >= 0.0 ? (a2 - std::sqrt(disc)) / 2.0 : a2 / 2.0;  // −Re of the slowest root
    };
    double decay = slowest(g.c1, g.c2);
    bool ok = g.c1 > 0.0 && g.c2 > 0.0;
    if (adaptive) {
      ok = ok && g.c1_min > 0.0 && g.c2_min > 0.0;
      for (double a1 : {g.c1_min, g.c1_max}) {
        for (double a2 : {g.c2_min, g.c2_max}) decay = std::min(decay, slowest(a1, a2));
      }
    }
    c.holds = ok;
    c.margin = decay;
    c.detail = "c1 = " + num(g.c1) + ", c2 = " + num(g.c2) + " (poles " + num(spec.poles.first) + ", " +
               num(spec.poles.second) + ")" +
               (adaptive ? "; box c1 in [" + num(g.c1_min) + ", " + num(g.c1_max) + "], c2 in [" + num(g.c2_min) + ", " +
                               num(g.c2_max) + "]"
                         : std::string()) +
               "; slowest decay " + num(decay) + " 1/s";
    certs.push_back(c);
  }
  const std::string bound_detail =
      "D1 = c2 (F_S + D)/M + flow errors through G = " + num(friction_term) + " + " + num(env.flow_term1) +
      " m/s^3; D2 = k r T |dq_P|/V_P = " + num(bounds.d2) + " Pa/s (envelope of " + std::to_string(env.points) +
      " reference points, max flow error " + num(env.max_flow_error) + " kg/s)";
  {
    Cert c;
    c.name = std::string("reaching condition eta_i > D_i (6)") + (adaptive ? " of the comparison SMC" : "");
    c.method = "disturbance bounds of both channels along the envelope";
    c.holds = eta1 > bounds.d1 && eta2 > bounds.d2;
    c.margin = std::min(1.0 - bounds.d1 / eta1, 1.0 - bounds.d2 / eta2);
    c.detail = "eta1 = " + num(eta1) + " m/s^3, eta2 = " + num(eta2) + " Pa/s; " + bound_detail;
    if (!adaptive) {
      certs.push_back(c);
    } else {
      rep.notes.push_back("Comparison SMC: " + std::string(c.holds ? "the reaching condition holds" : "the reaching condition FAILS") +
                          " (" + c.detail + "); it does not bind the adaptive design.");
    }
  }
  if (adaptive) {
    Cert c;
    c.name = "adaptive PD term can dominate the disturbance (ultimate bound D_i/kp_i at the projection radius)";
    c.method = "|s_i| <~ D_i / kp_i with kp_i -> M_theta_i (kp only grows); bound below the design's layers";
    const double s1_bound = bounds.d1 / g.theta_bound1, s2_bound = bounds.d2 / g.theta_bound2;
    c.holds = g.theta_bound1 > g.kp1 && g.theta_bound2 > g.kp2 && std::isfinite(s1_bound) && std::isfinite(s2_bound);
    c.margin = std::min(g.theta_bound1 - g.kp1, g.theta_bound2 - g.kp2);
    c.detail = "|s1| <~ " + num(s1_bound) + " m/s^2, |s2| <~ " + num(s2_bound) + " Pa at kp = M_theta; " + bound_detail;
    certs.push_back(c);
  }
  {
    Cert c;
    c.name = "G(x) invertible along the envelope (P_E < p < P_S, det G > 0)";
    c.method = "(48)-(51) with the fitted psi at the reference's pressures (p_N from the force balance, +-F_S/S_N)";
    c.unit = "Pa";
    const double lo = p.atmospheric_pressure, hi = p.supply_pressure;
    c.holds = env.points > 0 && env.p_min > lo && env.p_max < hi && env.min_det_g > 0.0 && env.min_psi > 0.0;
    c.margin = std::min(env.p_min - lo, hi - env.p_max);
    c.detail = "pressures " + num(env.p_min) + " .. " + num(env.p_max) + " Pa within (" + num(lo) + ", " + num(hi) +
               "); min det G = " + num(env.min_det_g) + ", min psi = " + num(env.min_psi) + " kg/s";
    certs.push_back(c);
  }
  {
    Cert c;
    c.name = "feed-forward openings along the envelope within u_max";
    c.method = "u = (q - phi)/psi of the flows that realise the reference";
    c.holds = env.opening < g.u_max;
    c.margin = g.u_max - env.opening;
    c.detail = "max |u| = " + num(env.opening) + " against u_max = " + num(g.u_max) + " (|v_d| <= " + num(env.velocity) +
               " m/s, |a_d| <= " + num(env.acceleration) + " m/s^2)";
    certs.push_back(c);
  }
  const auto setup = runtime::validate(g);
  {
    Cert c;
    c.name = "runtime accepts the gains (projection bounds contain the initial parameters)";
    c.method = "runtime::validate(ElectropneumaticSmcGains)";
    c.holds = setup == runtime::ElectropneumaticSmcStatus::ok;
    c.margin = c.holds ? 0.0 : -1.0;
    c.detail = runtime::to_string(setup);
    certs.push_back(c);
  }

  emit::GainSet& gs = out.gains;
  gs.controller = "electropneumatic";
  gs.recipe = "electropneumatic";
  gs.system = spec.name;
  gs.gains = gain_values(g);
  detail::stamp_provenance(out, spec.path, spec.design_sha256, spec.name,
                           std::string("electropneumatic: ") + law_name(g.law) + " (seed 004)");
  rep.notes.push_back("Plant: M = " + num(p.mass) + " kg, S_P = " + num(p.area_p) + ", S_N = " + num(p.area_n) +
                      " m^2, supply " + num(p.supply_pressure) + " Pa, friction F_S = " + num(p.static_friction) +
                      " N, F_C = " + num(p.coulomb_friction) + " N, valve C_max = " + num(p.valve.sonic_conductance) +
                      " m^3/(s Pa), b = " + num(p.valve.critical_pressure_ratio) + ", opening exponent " +
                      num(p.valve.opening_exponent) + ".");
  rep.notes.push_back("Flow model: " + fit.summary() + ".");
  rep.notes.push_back("Envelope: pressures " + num(env.p_min) + " .. " + num(env.p_max) + " Pa, feed-forward |u| <= " +
                      num(env.opening) + "; disturbance bounds D1 = " + num(bounds.d1) + " m/s^3, D2 = " +
                      num(bounds.d2) + " Pa/s.");
  for (const auto& c : certs) detail::add_certificate(out, c);
  if (closed_loop && setup == runtime::ElectropneumaticSmcStatus::ok) {
    const bool certified = out.failures.empty();
    detail::verify_pneumatic_scenarios(spec, g, bounds, rep, out.failures, certified);
    if (certified && out.failures.empty() && spec.campaign.present) {
      detail::run_design_campaign(spec.campaign, detail::electropneumatic_evaluator(spec, g, bounds, spec.campaign.scenario),
                                  rep, out.failures);
    }
  }
  detail::conclude(out);
  return out;
}

}  // namespace

const std::vector<std::string>& pneumatic_tunable() {
  static const std::vector<std::string> names = {
      "surface.pole",           "controller.eta1",         "controller.eta2",         "adaptation.gamma_kp1",
      "adaptation.gamma_kd1",   "adaptation.gamma_kp2",    "adaptation.theta_bound1", "adaptation.theta_bound2",
      "adaptation.gamma_c1",    "adaptation.gamma_c2",     "adaptation.sdot_filter"};
  return names;
}

namespace {
double* pneumatic_field(PneumaticDesignSpec& s, const std::string& name) {
  if (name == "adaptation.gamma_kp1") return &s.gamma_kp1;
  if (name == "adaptation.gamma_kd1") return &s.gamma_kd1;
  if (name == "adaptation.gamma_kp2") return &s.gamma_kp2;
  if (name == "adaptation.theta_bound1") return &s.theta_bound1;
  if (name == "adaptation.theta_bound2") return &s.theta_bound2;
  if (name == "adaptation.gamma_c1") return &s.gamma_c1;
  if (name == "adaptation.gamma_c2") return &s.gamma_c2;
  if (name == "adaptation.sdot_filter") return &s.sdot_filter;
  return nullptr;
}
}  // namespace

double pneumatic_design_value(const PneumaticDesignSpec& spec, const std::string& name) {
  if (name == "surface.pole") return spec.poles.first;
  if (name == "controller.eta1") return spec.eta1.value_or(std::numeric_limits<double>::quiet_NaN());
  if (name == "controller.eta2") return spec.eta2.value_or(std::numeric_limits<double>::quiet_NaN());
  PneumaticDesignSpec copy = spec;
  if (double* f = pneumatic_field(copy, name)) return *f;
  throw std::invalid_argument("tuning: '" + name + "' is not a tunable electropneumatic design value");
}

void set_pneumatic_design_value(PneumaticDesignSpec& spec, const std::string& name, double value) {
  if (name == "surface.pole") {
    spec.poles = {value, value};
  } else if (name == "controller.eta1") {
    spec.eta1 = value;
  } else if (name == "controller.eta2") {
    spec.eta2 = value;
  } else if (double* f = pneumatic_field(spec, name)) {
    *f = value;
  } else {
    throw std::invalid_argument("tuning: '" + name + "' is not a tunable electropneumatic design value");
  }
}

PneumaticTuning tune_electropneumatic(const PneumaticDesignSpec& spec) {
  PneumaticDesignSpec base = spec;
  base.campaign = CampaignSpec{};
  base.tuning = TuningSpec{};
  auto [result, tuned] = tune_design(
      base, spec.tuning, spec.campaign.set, &set_pneumatic_design_value,
      [](const PneumaticDesignSpec& s) { return run(s, std::nullopt, false); }, &electropneumatic_sample_evaluator);
  tuned.campaign = spec.campaign;
  return {std::move(result), std::move(tuned)};
}

RecipeOutcome design_electropneumatic(const PneumaticDesignSpec& spec) {
  return design_with_tuning(spec, spec.tuning, &tune_electropneumatic,
                            [](const PneumaticDesignSpec& s) { return run(s, std::nullopt, true); });
}
RecipeOutcome choose_electropneumatic_gains(const PneumaticDesignSpec& spec) { return run(spec, std::nullopt, false); }
RecipeOutcome verify_electropneumatic(const PneumaticDesignSpec& spec, const emit::GainSet& gains) {
  if (gains.controller != "electropneumatic" || gains.recipe != "electropneumatic") {
    throw std::invalid_argument("gain set: expected controller electropneumatic of recipe electropneumatic, got " +
                                gains.controller + " / " + gains.recipe);
  }
  return run(spec, gains, true);
}

verify::SampleEvaluator electropneumatic_sample_evaluator(const PneumaticDesignSpec& spec, const emit::GainSet& gains,
                                                          const std::string& scenario) {
  return detail::electropneumatic_evaluator(spec, electropneumatic_gains(gains), analyse(spec).bounds, scenario);
}

}  // namespace smc::synth::recipes
