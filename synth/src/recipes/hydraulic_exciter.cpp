// The hydraulic-exciter recipe (recipes/hydraulic_exciter.hpp): error dynamics, envelope,
// ρ and K0 from the uncertainty box, differentiator conditions, sampled-layer and valve
// checks, gain set and report. Closed-loop verification is in hydraulic_exciter_verification.cpp.
#include "smc/synth/recipes/hydraulic_exciter.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>

#include "../format_number.hpp"
#include "hydraulic_exciter_internal.hpp"
#include "recipe_common.hpp"
#include "smc/models/hydraulic_exciter/dynamics.hpp"
#include "smc/synth/riccati/riccati.hpp"

namespace smc::synth::recipes {
namespace {

std::string num(double v) { return synth::detail::format_number(v); }

constexpr double kEnvelopeStep = 1e-3;  // [s] sampling of the reference profiles

/// Step 2: the operating envelope along every scenario's reference (nominal plant, e = 0).
struct Envelope {
  double force = 0.0;       ///< max |u_n| = |m (g + ẍr) + c ẋr| [N]
  double force_rate = 0.0;  ///< max |u̇| [N/s]
  double force_accel = 0.0;  ///< max |ü| [N/s²]
  double velocity = 0.0;    ///< max |ẋr|
  double a3_velocity = 0.0;  ///< max a3(z) |ẋr| [N/s]
  double demand = 0.0;      ///< max |a3 ẋr + u̇| [N/s]
  double leakage_rate = 0.0;  ///< max β (A1/V1 + A2/V2) C_L |P1 − P2| + external [N/s]
  double valve = 0.0;       ///< max |uh_ff| = |a3 ẋr + u̇| / a4
  double min_volume_fraction = 1.0;  ///< min V_i(z)/V0i along the stroke
};

Envelope envelope_of(const ExciterDesignSpec& spec) {
  const models::HydraulicExciterParameters p = hydraulic_exciter_parameters(spec);
  Envelope e;
  for (const auto& sc : spec.scenarios) {
    const models::RoadProfile profile = sc.make_profile();
    const auto steps = static_cast<long>(std::ceil(sc.duration / kEnvelopeStep));
    for (long k = 0; k <= steps; ++k) {
      const double t = std::min(sc.duration, static_cast<double>(k) * kEnvelopeStep);
      const models::ProfileSample r = profile.at(t);
      const double z = r.position + (k == 0 ? sc.initial_offset : 0.0);
      const double u = p.mass * (p.gravity + r.acceleration) + p.damping * r.velocity - sc.disturbance_force;
      const double du = p.mass * r.jerk + p.damping * r.acceleration;
      const double ddu = p.mass * r.snap + p.damping * r.jerk;
      const models::ExciterPreload pre = models::exciter_preload(p, u);
      const auto gains = models::exciter_force_gains(p, z, pre.pressure_1, pre.pressure_2, 1.0);
      const double rate = gains.a3 * r.velocity + du;
      const auto signed_gains = models::exciter_force_gains(p, z, pre.pressure_1, pre.pressure_2, rate);
      const double v1 = p.chamber_volume_1(z), v2 = p.chamber_volume_2(z);
      e.force = std::max(e.force, std::abs(u));
      e.force_rate = std::max(e.force_rate, std::abs(du));
      e.force_accel = std::max(e.force_accel, std::abs(ddu));
      e.velocity = std::max(e.velocity, std::abs(r.velocity));
      e.a3_velocity = std::max(e.a3_velocity, gains.a3 * std::abs(r.velocity));
      e.demand = std::max(e.demand, std::abs(rate));
      e.leakage_rate = std::max(e.leakage_rate, p.bulk_modulus * (p.area_1 / v1 + p.area_2 / v2) *
                                                     (p.internal_leakage * std::abs(pre.pressure_1 - pre.pressure_2) +
                                                      p.external_leakage * std::max(pre.pressure_1, pre.pressure_2)));
      e.valve = std::max(e.valve, signed_gains.a4 > 0.0 ? std::abs(rate) / signed_gains.a4 : HUGE_VAL);
      e.min_volume_fraction = std::min({e.min_volume_fraction, v1 / p.volume_1, v2 / p.volume_2});
    }
  }
  return e;
}

/// Step 1: n1, n2 from poles or the LQ weight (CARE of ė1 = e2, ė2 = v, cost q1 e1² + q2 e2² + r v²).
struct Surface {
  double n1 = 0.0, n2 = 0.0;
  std::string how;
  bool ok = true;
};

Surface surface_of(const ExciterDesignSpec& spec) {
  Surface s;
  if (spec.poles) {
    s.n1 = spec.poles->first * spec.poles->second;
    s.n2 = -(spec.poles->first + spec.poles->second);
    s.how = "poles " + num(spec.poles->first) + ", " + num(spec.poles->second);
    return s;
  }
  Eigen::Matrix2d A;
  A << 0.0, 1.0, 0.0, 0.0;
  const Eigen::Vector2d B(0.0, 1.0);
  Eigen::Matrix2d Q = Eigen::Matrix2d::Zero();
  Q(0, 0) = spec.lq_weights->first;
  Q(1, 1) = spec.lq_weights->second;
  const Eigen::MatrixXd R = Eigen::MatrixXd::Constant(1, 1, spec.lq_r);
  const auto care = riccati::solve_care(A, B, Q, R);
  s.ok = riccati::is_usable(care.status) && care.K.size() == 2;
  if (s.ok) {
    s.n1 = care.K(0, 0);
    s.n2 = care.K(0, 1);
  }
  s.how = "LQ weights q = [" + num(spec.lq_weights->first) + ", " + num(spec.lq_weights->second) + "], r = " +
          num(spec.lq_r) + " (CARE: " + std::string(riccati::to_string(care.status)) + ")";
  return s;
}

}  // namespace

namespace detail {

std::vector<std::map<std::string, double>> exciter_box_vertices(const ExciterDesignSpec& spec) {
  const models::HydraulicExciterParameters p = hydraulic_exciter_parameters(spec);
  struct Dim {
    double width;
    std::vector<std::pair<std::string, double>> fields;
  };
  const std::vector<Dim> dims = {{spec.mass_uncertainty, {{"mass", p.mass}}},
                                 {spec.damping_uncertainty, {{"damping", p.damping}}},
                                 {spec.bulk_modulus_uncertainty, {{"bulk_modulus", p.bulk_modulus}}},
                                 {spec.area_uncertainty, {{"area_1", p.area_1}, {"area_2", p.area_2}}}};
  std::vector<const Dim*> boxed;
  for (const auto& d : dims) {
    if (d.width > 0.0) boxed.push_back(&d);
  }
  std::vector<std::map<std::string, double>> out;
  for (unsigned bits = 0; bits < (1U << boxed.size()); ++bits) {
    std::map<std::string, double> o;
    for (std::size_t i = 0; i < boxed.size(); ++i) {
      const double sign = ((bits >> i) & 1U) ? 1.0 : -1.0;
      for (const auto& [key, value] : boxed[i]->fields) o[key] = value * (1.0 + sign * boxed[i]->width);
    }
    out.push_back(o);
  }
  return out;
}

}  // namespace detail

runtime::IsmcBacksteppingGains hydraulic_exciter_gains(const emit::GainSet& gs) {
  runtime::IsmcBacksteppingGains g;
  const auto mode = [&](const char* name) {
    const double v = gs.value(name);
    if (v != 0.0 && v != 1.0) throw std::invalid_argument(std::string("gain set: ") + name + " must be 0 or 1");
    return static_cast<int>(v);
  };
  g.surface = static_cast<runtime::ExciterSurface>(mode("surface"));
  g.differentiator = static_cast<runtime::ExciterDifferentiator>(mode("differentiator"));
  g.flow_law = static_cast<runtime::ExciterFlowLaw>(mode("flow_law"));
  g.mass = gs.value("mass");
  g.damping = gs.value("damping");
  g.gravity = gs.value("gravity");
  g.area_1 = gs.value("area_1");
  g.area_2 = gs.value("area_2");
  g.volume_1 = gs.value("volume_1");
  g.volume_2 = gs.value("volume_2");
  g.bulk_modulus = gs.value("bulk_modulus");
  g.flow_gain = gs.value("flow_gain");
  g.supply_pressure = gs.value("supply_pressure");
  g.tank_pressure = gs.value("tank_pressure");
  g.n1 = gs.value("n1");
  g.n2 = gs.value("n2");
  g.lambda = gs.value("lambda");
  g.rho = gs.value("rho");
  g.phi = gs.value("phi");
  g.k_e = gs.value("k_e");
  g.k0 = gs.value("k0");
  g.phi0 = gs.value("phi0");
  g.alpha = gs.value("alpha");
  g.gamma = gs.value("gamma");
  g.tau_d = gs.value("tau_d");
  g.levant_l = gs.value("levant_l");
  g.ts = gs.value("ts");
  g.u_max = gs.value("u_max");
  return g;
}

namespace {

using detail::Cert;

RecipeOutcome run(const ExciterDesignSpec& spec, const std::optional<emit::GainSet>& given, bool closed_loop) {
  RecipeOutcome out;
  emit::Report& rep = out.report;
  const models::HydraulicExciterParameters p = hydraulic_exciter_parameters(spec);
  std::vector<Cert> certs;

  // 1. Error dynamics.
  const Surface surf = surface_of(spec);
  // 2. Envelope.
  const Envelope env = envelope_of(spec);
  // 5. Differentiator bound (needed by K0).
  const double h = env.force_rate, ddu = env.force_accel;
  const double levant_l = spec.levant_l.value_or(spec.levant_margin * std::max(ddu, 1.0));
  double diff_error = 0.0;
  bool diff_ok = true;
  std::string diff_detail;
  if (spec.differentiator == runtime::ExciterDifferentiator::atan_smd) {
    diff_ok = h < spec.alpha * M_PI / 2.0;
    const double c = std::cos(h / spec.alpha);
    diff_error = diff_ok ? spec.tau_d * ddu + ddu / (spec.alpha * spec.gamma * c * c) : HUGE_VAL;
    diff_detail = "sup|du/dt| = " + num(h) + " N/s < alpha pi/2 = " + num(spec.alpha * M_PI / 2.0) +
                  "; bound |v - du/dt| <= tau sup|u''| + sup|u''|/(alpha gamma cos^2(h/alpha)) = " + num(diff_error) + " N/s";
  } else {
    diff_ok = levant_l > ddu;
    diff_error = 2.0 * levant_l * spec.sample_period;  // O(L Ts) accuracy of the sampled RED (estimate)
    diff_detail = "L = " + num(levant_l) + " > sup|u''| = " + num(ddu) + " N/s^2; sampled accuracy ~ 2 L Ts = " +
                  num(diff_error) + " N/s (estimate)";
  }
  // 3–4. ρ and K0 over the box.
  double rho_min = 0.0, d_box = 0.0;
  bool rho_feasible = true;
  const double m = p.mass, a2 = p.damping / p.mass;
  for (const auto& v : detail::exciter_box_vertices(spec)) {
    const models::HydraulicExciterParameters q = hydraulic_exciter_parameters(spec, v);
    const double kappa = (q.area_1 / p.area_1) * (m / q.mass);
    const double da2 = std::abs(q.damping / q.mass - a2);
    const double denom = 1.0 - std::abs(kappa - 1.0);
    if (!(denom > 0.0)) {
      rho_feasible = false;
      continue;
    }
    const double need = (std::abs(kappa - 1.0) * env.force + (da2 * env.velocity + spec.disturbance_bound / q.mass) * m +
                         kappa * spec.phi0) / denom;
    rho_min = std::max(rho_min, need);
    const double ba = (q.bulk_modulus * q.area_1) / (p.bulk_modulus * p.area_1) - 1.0;
    const double b = q.bulk_modulus / p.bulk_modulus - 1.0;
    d_box = std::max(d_box, std::abs(ba) * env.a3_velocity + std::abs(b) * env.demand);
  }
  const double d_total = d_box + env.leakage_rate + diff_error;
  double rho = spec.rho.value_or(spec.rho_margin * rho_min);
  double k0_total = spec.k0_total.value_or(spec.k0 + spec.k0_margin * d_total);
  double n1 = surf.n1, n2 = surf.n2;
  double lambda = spec.conventional_slope.value_or(n2 / 2.0);

  runtime::IsmcBacksteppingGains g;
  g.surface = runtime::ExciterSurface::integral;
  g.differentiator = spec.differentiator;
  g.flow_law = p.flow_law == models::ValveFlowLaw::orifice ? runtime::ExciterFlowLaw::orifice : runtime::ExciterFlowLaw::paper_linear;
  g.mass = p.mass;
  g.damping = p.damping;
  g.gravity = p.gravity;
  g.area_1 = p.area_1;
  g.area_2 = p.area_2;
  g.volume_1 = p.volume_1;
  g.volume_2 = p.volume_2;
  g.bulk_modulus = p.bulk_modulus;
  g.flow_gain = p.flow_law == models::ValveFlowLaw::orifice ? p.orifice_gain() : p.valve_gain;
  g.supply_pressure = p.supply_pressure;
  g.tank_pressure = p.tank_pressure;
  g.n1 = n1;
  g.n2 = n2;
  g.lambda = lambda;
  g.rho = rho;
  g.phi = spec.phi;
  g.k_e = spec.k_e;
  g.k0 = k0_total;
  g.phi0 = spec.phi0;
  g.alpha = spec.alpha;
  g.gamma = spec.gamma;
  g.tau_d = spec.tau_d;
  g.levant_l = levant_l;
  g.ts = spec.sample_period;
  g.u_max = spec.u_max;
  if (given) {
    g = hydraulic_exciter_gains(*given);
    n1 = g.n1;
    n2 = g.n2;
    rho = g.rho;
    k0_total = g.k0;
    const double dev = std::max(std::abs(g.n1 - surf.n1) / surf.n1, std::abs(g.n2 - surf.n2) / surf.n2);
    if (dev > 1e-9) out.failures.push_back("the gain file's n1, n2 differ from the design's surface");
    if (g.ts != spec.sample_period) out.failures.push_back("the gain file's ts differs from controller.sample_period");
    if (g.u_max > spec.u_max) out.failures.push_back("the gain file's u_max exceeds controller.u_max");
    if (g.mass != p.mass || g.area_1 != p.area_1 || g.bulk_modulus != p.bulk_modulus || g.volume_1 != p.volume_1) {
      out.failures.push_back("the gain file's plant model differs from the design's plant");
    }
    detail::reject_failing_recorded_certificates(out, *given);
  }

  {
    Cert c;
    c.name = "nominal error dynamics Hurwitz (e'' + n2 e' + n1 e = 0)";
    c.method = surf.how;
    c.unit = "1/s";
    const std::complex<double> disc = std::sqrt(std::complex<double>(n2 * n2 - 4.0 * n1));
    const double decay = std::min(-((-n2 + disc) / 2.0).real(), -((-n2 - disc) / 2.0).real());
    c.holds = surf.ok && n1 > 0.0 && n2 > 0.0;
    c.margin = decay;
    c.detail = "n1 = " + num(n1) + ", n2 = " + num(n2) + "; slowest decay " + num(decay) + " 1/s";
    certs.push_back(c);
  }
  {
    Cert c;
    c.name = "switching gain covers the matched perturbation (rho > |delta|/a1, (25))";
    c.method = "vertices of the box: delta = (kappa-1) a1 u + (a2-a2') x2 + D/m' + kappa a1 ee, |ee| <= phi0";
    c.unit = "N";
    c.holds = rho_feasible && rho >= rho_min * (1.0 - 1e-12);
    c.margin = rho - rho_min;
    c.detail = rho_feasible ? "rho = " + num(rho) + " N >= " + num(rho_min) + " N (envelope |u| <= " + num(env.force) +
                                  " N, |x2| <= " + num(env.velocity) + " m/s, disturbance <= " + num(spec.disturbance_bound) + " N)"
                            : "NO rho: the force-gain uncertainty |kappa - 1| >= 1 at a vertex";
    certs.push_back(c);
  }
  {
    Cert c;
    c.name = "backstepping gain covers the force-rate perturbation (K0 - k0 >= d)";
    c.method = "|b'A'/(bA) - 1| a3|x2| + |b'/b - 1|(a3|x2| + |du/dt|) + leakage + differentiator error";
    c.unit = "N/s";
    const double base = given ? 0.0 : spec.k0;
    c.holds = k0_total - base >= d_total * (1.0 - 1e-12);
    c.margin = k0_total - base - d_total;
    c.detail = "K0 = " + num(k0_total) + " N/s; d = " + num(d_total) + " (box " + num(d_box) + ", leakage " +
               num(env.leakage_rate) + ", differentiator " + num(diff_error) + ")";
    certs.push_back(c);
  }
  {
    Cert c;
    c.name = spec.differentiator == runtime::ExciterDifferentiator::atan_smd ? "atan differentiator follows du/dt (h < alpha pi/2)"
                                                                              : "Levant differentiator exact (L > sup|u''|)";
    c.method = spec.differentiator == runtime::ExciterDifferentiator::atan_smd ? "(38)-(39), the spec's error bound" : "Levant 1998";
    c.holds = diff_ok;
    c.margin = spec.differentiator == runtime::ExciterDifferentiator::atan_smd ? 1.0 - h / (spec.alpha * M_PI / 2.0)
                                                                                : 1.0 - ddu / levant_l;
    c.detail = diff_detail;
    certs.push_back(c);
  }
  {
    const double gain_s = rho / (m * spec.phi) * spec.sample_period;
    const double gain_e = (spec.k_e + k0_total / spec.phi0) * spec.sample_period;
    Cert c;
    c.name = "sampled boundary layers resolved at Ts";
    c.method = "(a1 rho/phi) Ts < 1 and (k_e + K0/phi0) Ts < 1 (forward-Euler layers without overshoot)";
    c.holds = gain_s < 1.0 && gain_e < 1.0;
    c.margin = 1.0 - std::max(gain_s, gain_e);
    c.detail = "(a1 rho/phi) Ts = " + num(gain_s) + ", (k_e + K0/phi0) Ts = " + num(gain_e);
    certs.push_back(c);
  }
  {
    Cert c;
    c.name = "valve lag negligible (tau_v k_e <= " + num(spec.valve_lag_ratio_max) + ")";
    c.method = "first-order valve (6) against the force loop";
    const double ratio = p.valve_lag * spec.k_e;
    c.holds = ratio <= spec.valve_lag_ratio_max;
    c.margin = spec.valve_lag_ratio_max - ratio;
    c.detail = "tau_v = " + num(p.valve_lag) + " s, k_e = " + num(spec.k_e) + " 1/s: tau_v k_e = " + num(ratio) +
               "; with the layer tau_v (k_e + K0/phi0) = " + num(p.valve_lag * (spec.k_e + k0_total / spec.phi0));
    certs.push_back(c);
  }
  {
    // The force follows u through the feed-forward u̇ (not through k_e), so the binding delay
    // between the sliding layer and the force is the valve's.
    const double s_loop = rho / (m * spec.phi);
    const double limit = p.valve_lag > 0.0 ? 1.0 / p.valve_lag : HUGE_VAL;
    Cert c;
    c.name = "sliding-layer loop slower than the valve";
    c.method = "(a1 rho/phi) x " + num(spec.bandwidth_separation) + " <= 1/tau_v";
    c.unit = "1/s";
    c.holds = s_loop * spec.bandwidth_separation <= limit;
    c.margin = limit / spec.bandwidth_separation - s_loop;
    c.detail = "a1 rho/phi = " + num(s_loop) + " 1/s, 1/tau_v = " + num(limit) + " 1/s (widen phi or lower rho if it fails)";
    certs.push_back(c);
  }
  {
    Cert c;
    c.name = "valve opening along the profiles within u_max (no saturation)";
    c.method = "feed-forward uh = (a3 x2 + du/dt)/a4(sign) at the preloaded pressures";
    c.holds = env.valve < spec.u_max;
    c.margin = spec.u_max - env.valve;
    c.detail = "max |uh_ff| = " + num(env.valve) + " against u_max = " + num(spec.u_max) +
               "; while uh saturates the force cannot follow u and the ISMC guarantee (s in the layer) is void";
    certs.push_back(c);
  }
  {
    Cert c;
    c.name = "chamber volumes stay positive along the stroke";
    c.method = "V1 = V01 + A1 z, V2 = V02 - A2 z on the profiles";
    c.holds = env.min_volume_fraction > 0.0;
    c.margin = env.min_volume_fraction;
    c.detail = "smallest V/V0 = " + num(env.min_volume_fraction);
    certs.push_back(c);
  }
  const auto setup = runtime::validate(g);
  {
    Cert c;
    c.name = "runtime accepts the gains";
    c.method = "runtime::validate(IsmcBacksteppingGains)";
    c.holds = setup == runtime::IsmcBacksteppingStatus::ok;
    c.margin = c.holds ? 0.0 : -1.0;
    c.detail = runtime::to_string(setup);
    certs.push_back(c);
  }

  emit::GainSet& gs = out.gains;
  gs.controller = "ismc_backstepping";
  gs.recipe = "hydraulic_exciter";
  gs.system = spec.name;
  gs.gains = {{"surface", static_cast<double>(static_cast<int>(g.surface)), "", "SMC_EXCITER_SURFACE_* (0 integral)"},
              {"differentiator", static_cast<double>(static_cast<int>(g.differentiator)), "", "SMC_EXCITER_DIFFERENTIATOR_*"},
              {"flow_law", static_cast<double>(static_cast<int>(g.flow_law)), "", "SMC_EXCITER_FLOW_*"},
              {"mass", g.mass, "kg", "m"},
              {"damping", g.damping, "N s/m", "c"},
              {"gravity", g.gravity, "m/s^2", "g"},
              {"area_1", g.area_1, "m^2", "A1"},
              {"area_2", g.area_2, "m^2", "A2"},
              {"volume_1", g.volume_1, "m^3", "V01"},
              {"volume_2", g.volume_2, "m^3", "V02"},
              {"bulk_modulus", g.bulk_modulus, "Pa", "beta"},
              {"flow_gain", g.flow_gain, g.flow_law == runtime::ExciterFlowLaw::orifice ? "m^3/(s sqrt(Pa))" : "m^3/(s Pa)", "valve flow gain"},
              {"supply_pressure", g.supply_pressure, "Pa", "Ps"},
              {"tank_pressure", g.tank_pressure, "Pa", "Pt"},
              {"n1", g.n1, "1/s^2", "nominal error dynamics"},
              {"n2", g.n2, "1/s", "nominal error dynamics"},
              {"lambda", g.lambda, "1/s", "conventional surface slope (comparison only)"},
              {"rho", g.rho, "N", "ISMC switching gain"},
              {"phi", g.phi, "m/s", "boundary layer of s"},
              {"k_e", g.k_e, "1/s", "backstepping gain"},
              {"k0", g.k0, "N/s", "backstepping switching gain K0"},
              {"phi0", g.phi0, "N", "boundary layer of ee"},
              {"alpha", g.alpha, "N/s", "atan differentiator"},
              {"gamma", g.gamma, "1/N", "atan differentiator"},
              {"tau_d", g.tau_d, "s", "atan differentiator low-pass"},
              {"levant_l", g.levant_l, "N/s^2", "Levant differentiator L"},
              {"ts", g.ts, "s", "sample period"},
              {"u_max", g.u_max, "", "valve input limit"}};
  detail::stamp_provenance(out, spec.path, spec.design_sha256, spec.name,
                           "hydraulic_exciter: ISMC + nonstandard backstepping (seed 003)");
  rep.notes.push_back("Plant: " + std::string(models::to_string(p.flow_law)) + " valve law, V0 = " + num(p.volume_1) +
                      " m^3, hydraulic natural frequency " + num(p.hydraulic_frequency()) + " rad/s, valve lag " +
                      num(p.valve_lag) + " s, internal leakage " + num(p.internal_leakage) + " m^3/(s Pa).");
  rep.notes.push_back("Envelope of the scenarios' references: |u| <= " + num(env.force) + " N, |du/dt| <= " +
                      num(env.force_rate) + " N/s, |u''| <= " + num(env.force_accel) + " N/s^2, a3|x2| <= " +
                      num(env.a3_velocity) + " N/s, feed-forward |uh| <= " + num(env.valve) + ".");
  for (const auto& c : certs) detail::add_certificate(out, c);
  if (closed_loop && setup == runtime::IsmcBacksteppingStatus::ok) {
    const bool certified = out.failures.empty();
    detail::verify_exciter_scenarios(spec, g, rep, out.failures, certified);
    if (certified && out.failures.empty() && spec.campaign.present) {
      detail::run_design_campaign(spec.campaign, detail::exciter_evaluator(spec, g, spec.campaign.scenario), rep,
                                  out.failures);
    }
  }
  detail::conclude(out);
  return out;
}

}  // namespace

const std::vector<std::string>& exciter_tunable() {
  static const std::vector<std::string> names = {"surface.pole", "controller.phi", "controller.rho_margin",
                                                 "controller.k_e", "controller.k0", "controller.phi0"};
  return names;
}

namespace {
double* exciter_field(ExciterDesignSpec& s, const std::string& name) {
  if (name == "controller.phi") return &s.phi;
  if (name == "controller.rho_margin") return &s.rho_margin;
  if (name == "controller.k_e") return &s.k_e;
  if (name == "controller.k0") return &s.k0;
  if (name == "controller.phi0") return &s.phi0;
  return nullptr;
}
}  // namespace

double exciter_design_value(const ExciterDesignSpec& spec, const std::string& name) {
  if (name == "surface.pole") return spec.poles ? spec.poles->first : std::numeric_limits<double>::quiet_NaN();
  ExciterDesignSpec copy = spec;
  if (double* f = exciter_field(copy, name)) return *f;
  throw std::invalid_argument("tuning: '" + name + "' is not a tunable hydraulic_exciter design value");
}

void set_exciter_design_value(ExciterDesignSpec& spec, const std::string& name, double value) {
  if (name == "surface.pole") {
    spec.poles = std::make_pair(value, value);
  } else if (double* f = exciter_field(spec, name)) {
    *f = value;
  } else {
    throw std::invalid_argument("tuning: '" + name + "' is not a tunable hydraulic_exciter design value");
  }
}

std::pair<tune::TuningResult, ExciterDesignSpec> tune_hydraulic_exciter(const ExciterDesignSpec& spec) {
  ExciterDesignSpec base = spec;
  base.campaign = CampaignSpec{};
  base.tuning = TuningSpec{};
  base.vertices = false;
  auto [result, tuned] = tune_design(
      base, spec.tuning, spec.campaign.set, &set_exciter_design_value,
      [](const ExciterDesignSpec& s) { return run(s, std::nullopt, false); }, &hydraulic_exciter_sample_evaluator);
  tuned.campaign = spec.campaign;
  tuned.vertices = spec.vertices;
  return {std::move(result), std::move(tuned)};
}

RecipeOutcome design_hydraulic_exciter(const ExciterDesignSpec& spec) {
  return design_with_tuning(spec, spec.tuning, &tune_hydraulic_exciter,
                            [](const ExciterDesignSpec& s) { return run(s, std::nullopt, true); });
}
RecipeOutcome choose_hydraulic_exciter_gains(const ExciterDesignSpec& spec) { return run(spec, std::nullopt, false); }
RecipeOutcome verify_hydraulic_exciter(const ExciterDesignSpec& spec, const emit::GainSet& gains) {
  if (gains.controller != "ismc_backstepping" || gains.recipe != "hydraulic_exciter") {
    throw std::invalid_argument("gain set: expected controller ismc_backstepping of recipe hydraulic_exciter, got " +
                                gains.controller + " / " + gains.recipe);
  }
  return run(spec, gains, true);
}

}  // namespace smc::synth::recipes
