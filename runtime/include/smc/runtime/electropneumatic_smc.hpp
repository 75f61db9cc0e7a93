#pragma once
// MIMO sliding-mode control of an electropneumatic actuator: position y and chamber-P
// pressure p_P with two servo-distributors (seed 004: Ayadi et al., Mech. Syst. Signal
// Process. 109 (2018) 27-44, with the reconstructions of
// ../shared/spec/seed-004-electropneumatic.md).
//
// Control model (42)-(51), dry friction neglected (Assumption 3), states z = [y, v, a, p_P]:
//   a     = (S_P p_P − S_N p_N − b_v v − F_ext)/M,  F_ext = (S_P − S_N) P_E   (no accelerometer)
//   ṗ_P   = (k r T/V_P) q_P − k S_P p_P v/V_P,      V_P = V_DP + S_P (l/2 + y)
//   ṗ_N   = (k r T/V_N) q_N + k S_N p_N v/V_N,      V_N = V_DN + S_N (l/2 − y)
//   M ȧ   = (S_P k r T/V_P) q_P − (S_N k r T/V_N) q_N + M f_q,
//   M f_q = −k S_P² p_P v/V_P − k S_N² p_N v/V_N − b_v a                       (L_f³ h1)
//   q_X   = φ_X(p_X) + ψ_X(p_X, sign u_X) u_X    degree-5 polynomials (41)
// so [ȧ, ṗ_P]ᵀ = F + G(x) u with G = [[S_P k r T ψ_P/(M V_P), −S_N k r T ψ_N/(M V_N)],
// [k r T ψ_P/V_P, 0]] (48)-(51), det G = S_N (k r T)² ψ_P ψ_N/(M V_P V_N) > 0 while ψ > 0.
//
// Outputs h = [y, p_P], relative degrees 3 and 1; errors e = y − y_d, ė, ë = a − a_d;
// surfaces s1 = c1 e + c2 ė + ë, s2 = p_P − p_Pd (4). The law imposes
//   ṡ1 → w1 = j_d − c1 ė − c2 ë − r1,   ṗ_P → w2 = ṗ_Pd − r2
// with the robust terms
//   classic SMC (10)-(11):          r_i = η_i sign(s_i)  (sat(s_i/φ_i) if a layer φ_i > 0)
//   adaptive SMC (12)-(35):         r_i = θ̂_iᵀ W(s_i) = k̂p_i s_i + k̂d_i ṡ_i,
//                                   c1, c2 replaced by the adapted ĉ11, ĉ12 (moving surface).
// G⁻¹ is applied in flow space because ψ depends on sign u: the flows that realise (w1, w2),
//   q_P* = (w2 + k S_P p_P v/V_P) V_P/(k r T),
//   q_N* = ((S_P k r T/V_P) q_P* + M f_q − M w1) V_N/(S_N k r T),
// then u_X = (q_X* − φ_X)/ψ_X(p_X, sign(q_X* − φ_X)), |u_X| ≤ u_max.  ψ is floored at
// psi_min (> 0) so that a chamber near a supply/exhaust limit (ψ → 0) cannot flip the sign
// of a G entry or demand an unbounded opening; invertible() reports whether the last sample
// needed the floor.
//
// Adaptation (ASMC), explicit Euler at the sample period, after the command is computed:
//   θ̂̇_i = Proj(Γ_i s_i W(s_i)),  W(s_i) = [s_i, ṡ_i]ᵀ,  Γ_i = diag(γ_kp_i, γ_kd_i)   (17), (32)
//     Proj: free inside ‖θ̂_i‖ < Mθ_i or when the update points inwards (θ̂_iᵀ Γ_i s_i W ≤ 0;
//     the printed "≥" of (32) is wrong); otherwise the update's component along θ̂_i is
//     removed (tangent of the ball) and θ̂_i is rescaled onto the ball if Euler left it.
//     θ̂_i ≥ 0 componentwise in addition (a negative k̂d would turn the PD term destabilising).
//   ĉ̇11 = γ_c1 s1 ė,  ĉ̇12 = γ_c2 s1 ë, clipped to [c_min, c_max] (18), (35).
//   ṡ_i: backward difference of s_i through a first-order filter of time constant τ_s
//   (the spec's ~5 ms; it stops k̂d drifting with sensor noise).
//
// Runtime guarantees: no heap, no exceptions, no I/O, constant time, never NaN out. A
// non-finite input or result gives a hold sample (both valves centred, u = 0), leaves every
// state untouched and sets a sticky fault until reset(). Adapted parameters never leave
// their bounds, whatever the input.
#include <cmath>

#include "smc/runtime/numeric.hpp"

namespace smc::runtime {

enum class PneumaticLaw { classic_smc = 0, adaptive_smc = 1 };

/// Degree-5 affine flow model of one servo-distributor (41): polynomials in
/// ξ = (p − pressure_center)/pressure_half_range, ascending coefficients, kg/s.
struct PneumaticFlowPolynomial {
  double phi[6] = {0, 0, 0, 0, 0, 0};          ///< φ(p): flow at u = 0 (leakage balance)
  double psi_fill[6] = {0, 0, 0, 0, 0, 0};     ///< ψ(p, +): flow per unit opening towards supply
  double psi_exhaust[6] = {0, 0, 0, 0, 0, 0};  ///< ψ(p, −): flow per unit opening towards exhaust
};

/// Gains and the controller's plant model (plain data; field order = the C struct's).
struct ElectropneumaticSmcGains {
  PneumaticLaw law = PneumaticLaw::classic_smc;
  // control model
  double mass = 0.0;                 ///< M > 0 [kg]
  double area_p = 0.0;               ///< S_P > 0 [m²]
  double area_n = 0.0;               ///< S_N > 0 [m²]
  double dead_volume_p = 0.0;        ///< V_DP > 0 [m³]
  double dead_volume_n = 0.0;        ///< V_DN > 0 [m³]
  double stroke = 0.0;               ///< l > 0 [m]
  double polytropic_index = 0.0;     ///< k > 0
  double gas_constant = 0.0;         ///< r > 0 [J/(kg K)]
  double temperature = 0.0;          ///< T_s > 0 [K]
  double viscous_friction = 0.0;     ///< b_v ≥ 0 [N s/m]
  double atmospheric_pressure = 0.0; ///< P_E ≥ 0 [Pa] (F_ext = (S_P − S_N) P_E)
  double pressure_center = 0.0;      ///< polynomial variable centre [Pa]
  double pressure_half_range = 0.0;  ///< polynomial variable scale > 0 [Pa]
  double psi_min = 0.0;              ///< floor of ψ > 0 [kg/s per unit opening]
  PneumaticFlowPolynomial flow_p;    ///< servo-distributor of chamber P
  PneumaticFlowPolynomial flow_n;    ///< servo-distributor of chamber N
  // surfaces and switching (classic SMC; c1, c2 also start the ASMC's moving surface)
  double c1 = 0.0;    ///< > 0 [1/s²]
  double c2 = 0.0;    ///< > 0 [1/s] (s² + c2 s + c1 Hurwitz)
  double eta1 = 0.0;  ///< η1 ≥ 0 [m/s³]
  double eta2 = 0.0;  ///< η2 ≥ 0 [Pa/s]
  double layer1 = 0.0;  ///< boundary layer φ1 ≥ 0 of s1 [m/s²] (0: sign, the paper's)
  double layer2 = 0.0;  ///< boundary layer φ2 ≥ 0 of s2 [Pa] (0: sign)
  // adaptive SMC: initial PD gains, adaptation gains, projection bounds
  double kp1 = 0.0, kd1 = 0.0;   ///< θ̂_1(0) ≥ 0: [1/s], [-]
  double kp2 = 0.0, kd2 = 0.0;   ///< θ̂_2(0) ≥ 0: [1/s], [-]
  double gamma_kp1 = 0.0, gamma_kd1 = 0.0;  ///< Γ_1 ≥ 0
  double gamma_kp2 = 0.0, gamma_kd2 = 0.0;  ///< Γ_2 ≥ 0
  double theta_bound1 = 0.0;  ///< Mθ_1 > 0, ‖θ̂_1‖ ≤ Mθ_1
  double theta_bound2 = 0.0;  ///< Mθ_2 > 0
  double gamma_c1 = 0.0, gamma_c2 = 0.0;    ///< surface adaptation gains ≥ 0
  double c1_min = 0.0, c1_max = 0.0;        ///< 0 < c1_min ≤ c1 ≤ c1_max
  double c2_min = 0.0, c2_max = 0.0;        ///< 0 < c2_min ≤ c2 ≤ c2_max
  double sdot_filter = 0.0;   ///< τ_s ≥ 0 of the ṡ filter [s]
  double ts = 0.0;            ///< sample period > 0 [s]
  double u_max = 0.0;         ///< 0 < |u_X| ≤ u_max ≤ 1
};

enum class ElectropneumaticSmcStatus {
  ok = 0,
  not_set_up = 1,
  invalid_law = 2,
  invalid_model = 3,        ///< a plant field not finite or out of range
  invalid_flow_model = 4,   ///< a coefficient not finite, scale or psi_min not > 0
  invalid_surface = 5,      ///< c1, c2 not > 0
  invalid_switching = 6,    ///< η or a layer negative
  invalid_adaptation = 7,   ///< an adaptive gain negative, a bound not > 0, θ̂(0) outside its ball,
                            ///< c1/c2 outside [min, max]
  invalid_sample_period = 8,
  invalid_output_limit = 9,
};

constexpr const char* to_string(ElectropneumaticSmcStatus s) noexcept {
  switch (s) {
    case ElectropneumaticSmcStatus::ok:
      return "ok";
    case ElectropneumaticSmcStatus::not_set_up:
      return "not_set_up";
    case ElectropneumaticSmcStatus::invalid_law:
      return "invalid_law";
    case ElectropneumaticSmcStatus::invalid_model:
      return "invalid_model";
    case ElectropneumaticSmcStatus::invalid_flow_model:
      return "invalid_flow_model";
    case ElectropneumaticSmcStatus::invalid_surface:
      return "invalid_surface";
    case ElectropneumaticSmcStatus::invalid_switching:
      return "invalid_switching";
    case ElectropneumaticSmcStatus::invalid_adaptation:
      return "invalid_adaptation";
    case ElectropneumaticSmcStatus::invalid_sample_period:
      return "invalid_sample_period";
    case ElectropneumaticSmcStatus::invalid_output_limit:
      return "invalid_output_limit";
  }
  return "unknown";
}

namespace detail {
constexpr bool all_finite(const double (&c)[6]) noexcept {
  for (double v : c) {
    if (!is_finite(v)) return false;
  }
  return true;
}
inline double horner(const double (&c)[6], double xi) noexcept {
  return c[0] + xi * (c[1] + xi * (c[2] + xi * (c[3] + xi * (c[4] + xi * c[5]))));
}
}  // namespace detail

constexpr ElectropneumaticSmcStatus validate(const ElectropneumaticSmcGains& g) noexcept {
  const auto pos = [](double x) { return is_finite(x) && x > 0.0; };
  const auto nonneg = [](double x) { return is_finite(x) && x >= 0.0; };
  const int law = static_cast<int>(g.law);
  if (law < 0 || law > 1) return ElectropneumaticSmcStatus::invalid_law;
  if (!pos(g.mass) || !pos(g.area_p) || !pos(g.area_n) || !pos(g.dead_volume_p) || !pos(g.dead_volume_n) ||
      !pos(g.stroke) || !pos(g.polytropic_index) || !pos(g.gas_constant) || !pos(g.temperature) ||
      !nonneg(g.viscous_friction) || !nonneg(g.atmospheric_pressure)) {
    return ElectropneumaticSmcStatus::invalid_model;
  }
  if (!is_finite(g.pressure_center) || !pos(g.pressure_half_range) || !pos(g.psi_min) ||
      !detail::all_finite(g.flow_p.phi) || !detail::all_finite(g.flow_p.psi_fill) ||
      !detail::all_finite(g.flow_p.psi_exhaust) || !detail::all_finite(g.flow_n.phi) ||
      !detail::all_finite(g.flow_n.psi_fill) || !detail::all_finite(g.flow_n.psi_exhaust)) {
    return ElectropneumaticSmcStatus::invalid_flow_model;
  }
  if (!pos(g.c1) || !pos(g.c2)) return ElectropneumaticSmcStatus::invalid_surface;
  if (!nonneg(g.eta1) || !nonneg(g.eta2) || !nonneg(g.layer1) || !nonneg(g.layer2)) {
    return ElectropneumaticSmcStatus::invalid_switching;
  }
  if (g.law == PneumaticLaw::adaptive_smc) {
    const bool gains_ok = nonneg(g.kp1) && nonneg(g.kd1) && nonneg(g.kp2) && nonneg(g.kd2) && nonneg(g.gamma_kp1) &&
                          nonneg(g.gamma_kd1) && nonneg(g.gamma_kp2) && nonneg(g.gamma_kd2) && nonneg(g.gamma_c1) &&
                          nonneg(g.gamma_c2) && nonneg(g.sdot_filter);
    const bool bounds_ok = pos(g.theta_bound1) && pos(g.theta_bound2) && pos(g.c1_min) && pos(g.c2_min) &&
                           is_finite(g.c1_max) && is_finite(g.c2_max) && g.c1_min <= g.c1 && g.c1 <= g.c1_max &&
                           g.c2_min <= g.c2 && g.c2 <= g.c2_max;
    if (!gains_ok || !bounds_ok || g.kp1 * g.kp1 + g.kd1 * g.kd1 > g.theta_bound1 * g.theta_bound1 ||
        g.kp2 * g.kp2 + g.kd2 * g.kd2 > g.theta_bound2 * g.theta_bound2) {
      return ElectropneumaticSmcStatus::invalid_adaptation;
    }
  }
  if (!pos(g.ts)) return ElectropneumaticSmcStatus::invalid_sample_period;
  if (!pos(g.u_max) || g.u_max > 1.0) return ElectropneumaticSmcStatus::invalid_output_limit;
  return ElectropneumaticSmcStatus::ok;
}

/// Measured state: y [m], v [m/s], p_P, p_N [Pa abs].
struct PneumaticMeasurement {
  double position, velocity, pressure_p, pressure_n;
};
/// References: y_d and its first three derivatives, p_Pd and ṗ_Pd.
struct PneumaticReference {
  double position, velocity, acceleration, jerk, pressure, pressure_rate;
};
/// Both valve openings, in [−u_max, u_max].
struct PneumaticCommand {
  double u_p, u_n;
};

/// The 2×2 decoupling matrix G(x) in valve-opening units (row 1: ȧ [m/s³], row 2: ṗ_P [Pa/s]).
struct PneumaticDecoupling {
  double g11, g12, g21, g22;
  double determinant() const noexcept { return g11 * g22 - g12 * g21; }
};

class ElectropneumaticSmc {
 public:
  ElectropneumaticSmcStatus setup(const ElectropneumaticSmcGains& gains) noexcept {
    status_ = validate(gains);
    gains_ = status_ == ElectropneumaticSmcStatus::ok ? gains : ElectropneumaticSmcGains{};
    reset();
    return status_;
  }

  /// One sample: both valve openings.
  PneumaticCommand step(const PneumaticMeasurement& x, const PneumaticReference& r) noexcept {
    if (status_ != ElectropneumaticSmcStatus::ok) {
      fault_ = true;
      return PneumaticCommand{0.0, 0.0};
    }
    if (!is_finite(x.position) || !is_finite(x.velocity) || !is_finite(x.pressure_p) || !is_finite(x.pressure_n) ||
        !is_finite(r.position) || !is_finite(r.velocity) || !is_finite(r.acceleration) || !is_finite(r.jerk) ||
        !is_finite(r.pressure) || !is_finite(r.pressure_rate)) {
      return hold();
    }
    const ElectropneumaticSmcGains& g = gains_;
    const bool adaptive = g.law == PneumaticLaw::adaptive_smc;
    const double vp = volume_p(x.position), vn = volume_n(x.position);
    if (!(vp > 0.0) || !(vn > 0.0)) return hold();
    const double krt = g.polytropic_index * g.gas_constant * g.temperature;
    const double a = acceleration(x);
    const double e = x.position - r.position, de = x.velocity - r.velocity, dde = a - r.acceleration;
    const double c1 = adaptive ? c1_hat_ : g.c1, c2 = adaptive ? c2_hat_ : g.c2;
    const double s1 = c1 * e + c2 * de + dde;
    const double s2 = x.pressure_p - r.pressure;
    // ṡ by a filtered backward difference (only the ASMC uses it).
    double sd1 = sdot1_, sd2 = sdot2_;
    if (started_) {
      const double alpha = g.ts / (g.sdot_filter + g.ts);
      sd1 += alpha * ((s1 - s1_) / g.ts - sd1);
      sd2 += alpha * ((s2 - s2_) / g.ts - sd2);
    }
    double r1, r2;
    if (adaptive) {
      r1 = kp1_ * s1 + kd1_ * sd1;
      r2 = kp2_ * s2 + kd2_ * sd2;
    } else {
      r1 = g.eta1 * (g.layer1 > 0.0 ? sat_unit(s1 / g.layer1) : sign(s1));
      r2 = g.eta2 * (g.layer2 > 0.0 ? sat_unit(s2 / g.layer2) : sign(s2));
    }
    const double w1 = r.jerk - c1 * de - c2 * dde - r1;
    const double w2 = r.pressure_rate - r2;
    // G⁻¹ in flow space.
    const double mfq = -g.polytropic_index * g.area_p * g.area_p * x.pressure_p * x.velocity / vp -
                       g.polytropic_index * g.area_n * g.area_n * x.pressure_n * x.velocity / vn -
                       g.viscous_friction * a;
    const double qp = (w2 + g.polytropic_index * g.area_p * x.pressure_p * x.velocity / vp) * vp / krt;
    const double qn = (g.area_p * krt / vp * qp + mfq - g.mass * w1) * vn / (g.area_n * krt);
    bool floored = false;
    const double up = opening(g.flow_p, x.pressure_p, qp, floored);
    const double un = opening(g.flow_n, x.pressure_n, qn, floored);
    if (!is_finite(up) || !is_finite(un) || !is_finite(s1) || !is_finite(s2) || !is_finite(sd1) ||
        !is_finite(sd2)) {
      return hold();
    }
    const PneumaticCommand u{saturate(up, -g.u_max, g.u_max), saturate(un, -g.u_max, g.u_max)};
    if (adaptive) adapt(s1, s2, sd1, sd2, de, dde);
    s1_ = s1;
    s2_ = s2;
    sdot1_ = sd1;
    sdot2_ = sd2;
    acceleration_ = a;
    invertible_ = !floored;
    saturated_ = u.u_p != up || u.u_n != un;
    started_ = true;
    command_ = u;
    return u;
  }

  void reset() noexcept {
    const ElectropneumaticSmcGains& g = gains_;
    kp1_ = g.kp1;
    kd1_ = g.kd1;
    kp2_ = g.kp2;
    kd2_ = g.kd2;
    c1_hat_ = g.c1;
    c2_hat_ = g.c2;
    s1_ = s2_ = sdot1_ = sdot2_ = acceleration_ = 0.0;
    command_ = PneumaticCommand{0.0, 0.0};
    started_ = false;
    saturated_ = false;
    invertible_ = true;
    fault_ = status_ != ElectropneumaticSmcStatus::ok;
  }

  ElectropneumaticSmcStatus status() const noexcept { return status_; }
  const ElectropneumaticSmcGains& gains() const noexcept { return gains_; }
  bool fault() const noexcept { return fault_; }
  bool saturated() const noexcept { return saturated_; }
  /// false if the last sample needed the ψ floor (G(x) near singular there).
  bool invertible() const noexcept { return invertible_; }
  double s1() const noexcept { return s1_; }  ///< s1 of the last valid sample [m/s²]
  double s2() const noexcept { return s2_; }  ///< s2 [Pa]
  double s1_rate() const noexcept { return sdot1_; }  ///< filtered ṡ1 [m/s³]
  double s2_rate() const noexcept { return sdot2_; }  ///< filtered ṡ2 [Pa/s]
  double acceleration() const noexcept { return acceleration_; }  ///< a from the pressures [m/s²]
  /// The adapted parameters (for the ASMC; the classic law keeps the initial values).
  double kp1() const noexcept { return kp1_; }
  double kd1() const noexcept { return kd1_; }
  double kp2() const noexcept { return kp2_; }
  double kd2() const noexcept { return kd2_; }
  double c1_hat() const noexcept { return c1_hat_; }
  double c2_hat() const noexcept { return c2_hat_; }
  PneumaticCommand last_command() const noexcept { return command_; }

  /// V_P(y), V_N(y) [m³].
  double volume_p(double y) const noexcept { return gains_.dead_volume_p + gains_.area_p * (0.5 * gains_.stroke + y); }
  double volume_n(double y) const noexcept { return gains_.dead_volume_n + gains_.area_n * (0.5 * gains_.stroke - y); }
  /// a = (S_P p_P − S_N p_N − b_v v − F_ext)/M [m/s²].
  double acceleration(const PneumaticMeasurement& x) const noexcept {
    const ElectropneumaticSmcGains& g = gains_;
    return (g.area_p * x.pressure_p - g.area_n * x.pressure_n - g.viscous_friction * x.velocity -
            (g.area_p - g.area_n) * g.atmospheric_pressure) /
           g.mass;
  }
  /// φ(p) and ψ(p, sign) of one servo-distributor's polynomial model [kg/s].
  double phi(const PneumaticFlowPolynomial& f, double p) const noexcept { return detail::horner(f.phi, xi(p)); }
  double psi(const PneumaticFlowPolynomial& f, double p, double opening_sign) const noexcept {
    return detail::horner(opening_sign >= 0.0 ? f.psi_fill : f.psi_exhaust, xi(p));
  }
  /// G(x) (48)-(51) for the given signs of u_P, u_N (ψ not floored).
  PneumaticDecoupling decoupling(const PneumaticMeasurement& x, double sign_p, double sign_n) const noexcept {
    const ElectropneumaticSmcGains& g = gains_;
    const double krt = g.polytropic_index * g.gas_constant * g.temperature;
    const double vp = volume_p(x.position), vn = volume_n(x.position);
    const double psi_p = psi(g.flow_p, x.pressure_p, sign_p), psi_n = psi(g.flow_n, x.pressure_n, sign_n);
    return PneumaticDecoupling{g.area_p * krt * psi_p / (g.mass * vp), -g.area_n * krt * psi_n / (g.mass * vn),
                               krt * psi_p / vp, 0.0};
  }

 private:
  double xi(double p) const noexcept { return (p - gains_.pressure_center) / gains_.pressure_half_range; }
  /// u = (q* − φ)/ψ(sign(q* − φ)), ψ floored at psi_min.
  double opening(const PneumaticFlowPolynomial& f, double p, double q, bool& floored) const noexcept {
    const double dq = q - phi(f, p);
    double k = psi(f, p, dq);
    if (!(k >= gains_.psi_min)) {
      k = gains_.psi_min;
      floored = true;
    }
    return dq / k;
  }

  /// (32)-(35): one Euler step of the adaptation with projection.
  void adapt(double s1, double s2, double sd1, double sd2, double de, double dde) noexcept {
    const ElectropneumaticSmcGains& g = gains_;
    project_step(kp1_, kd1_, g.ts * g.gamma_kp1 * s1 * s1, g.ts * g.gamma_kd1 * s1 * sd1, g.theta_bound1);
    project_step(kp2_, kd2_, g.ts * g.gamma_kp2 * s2 * s2, g.ts * g.gamma_kd2 * s2 * sd2, g.theta_bound2);
    const double c1 = c1_hat_ + g.ts * g.gamma_c1 * s1 * de;
    const double c2 = c2_hat_ + g.ts * g.gamma_c2 * s1 * dde;
    if (is_finite(c1)) c1_hat_ = saturate(c1, g.c1_min, g.c1_max);
    if (is_finite(c2)) c2_hat_ = saturate(c2, g.c2_min, g.c2_max);
  }

  /// θ ← θ + Proj(d) within ‖θ‖ ≤ M and θ ≥ 0; a non-finite update is dropped.
  static void project_step(double& kp, double& kd, double dkp, double dkd, double bound) noexcept {
    if (!is_finite(dkp) || !is_finite(dkd)) return;
    const double n2 = kp * kp + kd * kd;
    const double outward = kp * dkp + kd * dkd;
    if (n2 >= bound * bound && outward > 0.0) {  // on the bound and pointing out: tangent part only
      dkp -= outward / n2 * kp;
      dkd -= outward / n2 * kd;
    }
    double p = kp + dkp, d = kd + dkd;
    if (!(p >= 0.0)) p = 0.0;
    if (!(d >= 0.0)) d = 0.0;
    const double n = std::sqrt(p * p + d * d);
    if (n > bound) {
      p *= bound / n;
      d *= bound / n;
    }
    if (is_finite(p) && is_finite(d)) {
      kp = p;
      kd = d;
    }
  }

  PneumaticCommand hold() noexcept {
    fault_ = true;
    saturated_ = false;
    command_ = PneumaticCommand{0.0, 0.0};
    return command_;
  }

  ElectropneumaticSmcGains gains_{};
  ElectropneumaticSmcStatus status_ = ElectropneumaticSmcStatus::not_set_up;
  double kp1_ = 0.0, kd1_ = 0.0, kp2_ = 0.0, kd2_ = 0.0, c1_hat_ = 0.0, c2_hat_ = 0.0;
  double s1_ = 0.0, s2_ = 0.0, sdot1_ = 0.0, sdot2_ = 0.0, acceleration_ = 0.0;
  PneumaticCommand command_{0.0, 0.0};
  bool started_ = false, saturated_ = false, invertible_ = true, fault_ = true;
};

}  // namespace smc::runtime
