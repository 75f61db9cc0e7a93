#pragma once
// Position control of a hydraulic exciter by integral sliding mode (ISMC) for the ideal
// force and nonstandard backstepping from that force to the valve input (seed 003: Flayyih,
// Hamzah, Hassan 2020, Sections 3.1-3.3, with the corrections of
// ../shared/spec/seed-003-hydraulic-exciter.md). Control model (9): x1 = z, x2 = ż,
// x3 = F_h = P1 A1 − P2 A2,
//   ẋ2 = a1 x3 − g − a2 x2,   ẋ3 = −a3 x2 + a4 uh,   a1 = 1/m, a2 = c/m.
// 1. ISMC (28), (20) corrected: e1 = z − xr, e2 = ż − ẋr,
//      u_n = (1/a1)(−n1 e1 − n2 e2 + g + a2 x2 + ẍr)       (so ė2 = −n1 e1 − n2 e2)
//      s = e2 + z_I,  ż_I = n1 e1 + n2 e2,  z_I(0) = −e2(0) ⇒ s(0) = 0 (no reaching phase)
//      u = u_n − ρ sat(s/φ)                                 (ρ > |δ|/a1, (25))
//    The `conventional` surface instead uses s = e2 + λ e1 with u_n = (1/a1)(g + a2 x2 + ẍr − λ e2)
//    (same ρ, φ): it has a reaching phase whenever s(0) ≠ 0 — the comparison of the paper.
// 2. Backstepping (3.2): ee = F_h − u, the demanded force rate
//      r = a3 x2 + u̇ − k_e ee − K0 sat(ee/φ0)                (K0 = k0 + d̄ [N/s])
//    and uh = r / a4(sign r): a4 > 0 on both sides, so sign(uh) = sign(r) and the
//    sign(uh)-dependence of a4 is resolved by computing a4 uh = r first. a4 is floored at
//    5 % of its value at the centre (P1 = P2 = (Ps + Pt)/2, z = 0) so that a chamber near a
//    supply/tank limit cannot demand an unbounded opening. u̇ from a differentiator
//    (differentiators.hpp: the paper's atan SMD or Levant's).
// 3. |uh| ≤ u_max. While uh saturates the force cannot follow u: ee grows and the ISMC's
//    guarantee (s stays in the layer) is void until ee recovers (docs/runtime.md).
//
// Runtime guarantees: no heap, no exceptions, no I/O, constant time, never NaN out. A
// non-finite input or an overflowing update gives a hold sample: uh = 0 (valve centred),
// state kept (z_I and the differentiator are only advanced by valid samples), sticky
// fault flag until reset().
#include <cmath>

#include "smc/runtime/differentiators.hpp"
#include "smc/runtime/numeric.hpp"

namespace smc::runtime {

enum class ExciterSurface { integral = 0, conventional = 1 };
enum class ExciterDifferentiator { atan_smd = 0, levant = 1 };
enum class ExciterFlowLaw { paper_linear = 0, orifice = 1 };

/// Gains and the controller's plant model (plain data; field order = the C struct's).
struct IsmcBacksteppingGains {
  ExciterSurface surface = ExciterSurface::integral;
  ExciterDifferentiator differentiator = ExciterDifferentiator::atan_smd;
  ExciterFlowLaw flow_law = ExciterFlowLaw::paper_linear;
  // model
  double mass = 0.0;             ///< m > 0 [kg]
  double damping = 0.0;          ///< c ≥ 0 [N s/m]
  double gravity = 0.0;          ///< g ≥ 0 [m/s²]
  double area_1 = 0.0;           ///< A1 > 0 [m²]
  double area_2 = 0.0;           ///< A2 > 0 [m²]
  double volume_1 = 0.0;         ///< V01 > 0 [m³]
  double volume_2 = 0.0;         ///< V02 > 0 [m³]
  double bulk_modulus = 0.0;     ///< β > 0 [Pa]
  double flow_gain = 0.0;        ///< k > 0: kv [m³/(s·Pa)] (linear) or kv_o [m³/(s·√Pa)] (orifice)
  double supply_pressure = 0.0;  ///< Ps > Pt [Pa]
  double tank_pressure = 0.0;    ///< Pt ≥ 0 [Pa]
  // ISMC
  double n1 = 0.0;      ///< > 0 [1/s²]
  double n2 = 0.0;      ///< > 0 [1/s]
  double lambda = 0.0;  ///< conventional surface slope > 0 [1/s] (unused for the integral one)
  double rho = 0.0;     ///< switching gain ≥ 0 [N]
  double phi = 0.0;     ///< boundary layer of s > 0 [m/s]
  // backstepping
  double k_e = 0.0;     ///< > 0 [1/s]
  double k0 = 0.0;      ///< K0 ≥ 0 [N/s]
  double phi0 = 0.0;    ///< boundary layer of ee > 0 [N]
  // differentiator
  double alpha = 0.0;   ///< atan SMD α > 0 [N/s]
  double gamma = 0.0;   ///< atan SMD γ > 0 [1/N]
  double tau_d = 0.0;   ///< atan SMD low-pass τ > 0 [s]
  double levant_l = 0.0;  ///< Levant L > 0 [N/s²]
  double ts = 0.0;      ///< sample period > 0 [s]
  double u_max = 0.0;   ///< |uh| ≤ u_max > 0
};

enum class IsmcBacksteppingStatus {
  ok = 0,
  not_set_up = 1,
  invalid_mode = 2,            ///< surface, differentiator or flow law not an enum value
  invalid_model = 3,           ///< a plant field not finite or out of range
  invalid_surface = 4,         ///< n1, n2 (or λ for the conventional surface) not > 0
  invalid_switching = 5,       ///< ρ < 0 or φ ≤ 0
  invalid_backstepping = 6,    ///< k_e ≤ 0, K0 < 0 or φ0 ≤ 0
  invalid_differentiator = 7,  ///< the selected differentiator's parameters not > 0
  invalid_sample_period = 8,
  invalid_output_limit = 9,
};

constexpr const char* to_string(IsmcBacksteppingStatus s) noexcept {
  switch (s) {
    case IsmcBacksteppingStatus::ok:
      return "ok";
    case IsmcBacksteppingStatus::not_set_up:
      return "not_set_up";
    case IsmcBacksteppingStatus::invalid_mode:
      return "invalid_mode";
    case IsmcBacksteppingStatus::invalid_model:
      return "invalid_model";
    case IsmcBacksteppingStatus::invalid_surface:
      return "invalid_surface";
    case IsmcBacksteppingStatus::invalid_switching:
      return "invalid_switching";
    case IsmcBacksteppingStatus::invalid_backstepping:
      return "invalid_backstepping";
    case IsmcBacksteppingStatus::invalid_differentiator:
      return "invalid_differentiator";
    case IsmcBacksteppingStatus::invalid_sample_period:
      return "invalid_sample_period";
    case IsmcBacksteppingStatus::invalid_output_limit:
      return "invalid_output_limit";
  }
  return "unknown";
}

constexpr IsmcBacksteppingStatus validate(const IsmcBacksteppingGains& g) noexcept {
  const auto pos = [](double x) { return is_finite(x) && x > 0.0; };
  const auto nonneg = [](double x) { return is_finite(x) && x >= 0.0; };
  const int s = static_cast<int>(g.surface), d = static_cast<int>(g.differentiator), f = static_cast<int>(g.flow_law);
  if (s < 0 || s > 1 || d < 0 || d > 1 || f < 0 || f > 1) {
    return IsmcBacksteppingStatus::invalid_mode;
  }
  if (!pos(g.mass) || !nonneg(g.damping) || !nonneg(g.gravity) || !pos(g.area_1) || !pos(g.area_2) ||
      !pos(g.volume_1) || !pos(g.volume_2) || !pos(g.bulk_modulus) || !pos(g.flow_gain) || !nonneg(g.tank_pressure) ||
      !is_finite(g.supply_pressure) || !(g.supply_pressure > g.tank_pressure)) {
    return IsmcBacksteppingStatus::invalid_model;
  }
  if (!pos(g.n1) || !pos(g.n2) || (g.surface == ExciterSurface::conventional && !pos(g.lambda)) ||
      !is_finite(g.lambda)) {
    return IsmcBacksteppingStatus::invalid_surface;
  }
  if (!nonneg(g.rho) || !pos(g.phi)) {
    return IsmcBacksteppingStatus::invalid_switching;
  }
  if (!pos(g.k_e) || !nonneg(g.k0) || !pos(g.phi0)) {
    return IsmcBacksteppingStatus::invalid_backstepping;
  }
  if (g.differentiator == ExciterDifferentiator::atan_smd ? !(pos(g.alpha) && pos(g.gamma) && pos(g.tau_d))
                                                          : !pos(g.levant_l)) {
    return IsmcBacksteppingStatus::invalid_differentiator;
  }
  if (!pos(g.ts)) {
    return IsmcBacksteppingStatus::invalid_sample_period;
  }
  if (!pos(g.u_max)) {
    return IsmcBacksteppingStatus::invalid_output_limit;
  }
  return IsmcBacksteppingStatus::ok;
}

/// Measured state: z [m], ż [m/s], P1, P2 [Pa]. Reference: xr, ẋr, ẍr.
struct ExciterMeasurement {
  double position, velocity, pressure_1, pressure_2;
};
struct ExciterReference {
  double position, velocity, acceleration;
};

class IsmcBackstepping {
 public:
  IsmcBacksteppingStatus setup(const IsmcBacksteppingGains& gains) noexcept {
    status_ = validate(gains);
    gains_ = status_ == IsmcBacksteppingStatus::ok ? gains : IsmcBacksteppingGains{};
    if (status_ == IsmcBacksteppingStatus::ok) {
      const bool ok = gains.differentiator == ExciterDifferentiator::atan_smd
                          ? atan_.setup(gains.alpha, gains.gamma, gains.tau_d, gains.ts)
                          : levant_.setup(gains.levant_l, gains.ts);
      if (!ok) status_ = IsmcBacksteppingStatus::invalid_differentiator;
      const double mid = 0.5 * (gains.supply_pressure + gains.tank_pressure);
      a4_floor_ = 0.05 * force_rate_gain(0.0, mid, mid, 1.0);
    }
    reset();
    return status_;
  }

  /// One sample → valve input uh ∈ [−u_max, u_max].
  double step(const ExciterMeasurement& x, const ExciterReference& r) noexcept {
    if (status_ != IsmcBacksteppingStatus::ok) {
      fault_ = true;
      return 0.0;
    }
    if (!is_finite(x.position) || !is_finite(x.velocity) || !is_finite(x.pressure_1) || !is_finite(x.pressure_2) ||
        !is_finite(r.position) || !is_finite(r.velocity) || !is_finite(r.acceleration)) {
      return hold();
    }
    const IsmcBacksteppingGains& g = gains_;
    const double e1 = x.position - r.position, e2 = x.velocity - r.velocity;
    const double a2 = g.damping / g.mass;
    const bool integral = g.surface == ExciterSurface::integral;
    // Candidate states, committed only if the sample is valid (a hold sample keeps them all:
    // z_I, and the differentiators, which are advanced on copies).
    const double z_i = integral && !started_ ? -e2 : z_i_;  // s(0) = 0
    AtanDifferentiator atan_next = atan_;
    LevantDifferentiator levant_next = levant_;
    // (28) / the conventional equivalent control, and the sliding variable.
    const double un = integral ? g.mass * (-g.n1 * e1 - g.n2 * e2 + g.gravity + a2 * x.velocity + r.acceleration)
                               : g.mass * (g.gravity + a2 * x.velocity + r.acceleration - g.lambda * e2);
    const double s = integral ? e2 + z_i : e2 + g.lambda * e1;
    const double u = un - g.rho * sat_unit(s / g.phi);
    // Backstepping on the force.
    const double u_dot = g.differentiator == ExciterDifferentiator::atan_smd ? atan_next.step(u) : levant_next.step(u);
    const double force = x.pressure_1 * g.area_1 - x.pressure_2 * g.area_2;
    const double ee = force - u;
    const double v1 = g.volume_1 + g.area_1 * x.position, v2 = g.volume_2 - g.area_2 * x.position;
    const double a3 = g.bulk_modulus * (g.area_1 * g.area_1 / v1 + g.area_2 * g.area_2 / v2);
    const double rate = a3 * x.velocity + u_dot - g.k_e * ee - g.k0 * sat_unit(ee / g.phi0);
    double a4 = force_rate_gain(x.position, x.pressure_1, x.pressure_2, rate);
    if (!(a4 >= a4_floor_)) a4 = a4_floor_;
    const double v = rate / a4;
    if (!is_finite(v) || !is_finite(s) || !is_finite(u) || !(v1 > 0.0) || !(v2 > 0.0)) {
      return hold();
    }
    const double uh = saturate(v, -g.u_max, g.u_max);
    saturated_ = uh != v;
    atan_ = atan_next;
    levant_ = levant_next;
    z_i_ = integral ? z_i + g.ts * (g.n1 * e1 + g.n2 * e2) : z_i;
    if (!is_finite(z_i_)) z_i_ = 0.0;
    started_ = true;
    s_ = s;
    u_ = u;
    u_dot_ = u_dot;
    ee_ = ee;
    uh_ = uh;
    return uh;
  }

  void reset() noexcept {
    atan_.reset();
    levant_.reset();
    z_i_ = 0.0;
    s_ = u_ = u_dot_ = ee_ = uh_ = 0.0;
    started_ = false;
    saturated_ = false;
    fault_ = status_ != IsmcBacksteppingStatus::ok;
  }

  IsmcBacksteppingStatus status() const noexcept { return status_; }
  const IsmcBacksteppingGains& gains() const noexcept { return gains_; }
  bool fault() const noexcept { return fault_; }
  bool saturated() const noexcept { return saturated_; }
  double sliding_variable() const noexcept { return s_; }  ///< s of the last valid sample [m/s]
  double ideal_force() const noexcept { return u_; }       ///< u [N]
  double ideal_force_rate() const noexcept { return u_dot_; }  ///< the differentiator's u̇ [N/s]
  double force_error() const noexcept { return ee_; }      ///< ee = F_h − u [N]
  double integral_state() const noexcept { return z_i_; }  ///< z_I for the next sample [m/s]
  double last_command() const noexcept { return uh_; }

  /// a4 of (9) at (z, P1, P2) for the sign of the demanded rate (the spec's H1, H2).
  double force_rate_gain(double z, double p1, double p2, double sign) const noexcept {
    const IsmcBacksteppingGains& g = gains_;
    const bool open_p = sign >= 0.0;
    const double h1 = pressure_term(open_p ? g.supply_pressure - p1 : p1 - g.tank_pressure);
    const double h2 = pressure_term(open_p ? p2 - g.tank_pressure : g.supply_pressure - p2);
    const double v1 = g.volume_1 + g.area_1 * z, v2 = g.volume_2 - g.area_2 * z;
    return g.flow_gain * g.bulk_modulus * (h1 * g.area_1 / v1 + h2 * g.area_2 / v2);
  }

 private:
  double pressure_term(double dp) const noexcept {
    return gains_.flow_law == ExciterFlowLaw::paper_linear ? dp : std::copysign(std::sqrt(dp < 0.0 ? -dp : dp), dp);
  }
  double hold() noexcept {
    fault_ = true;
    saturated_ = false;
    uh_ = 0.0;
    return 0.0;
  }

  IsmcBacksteppingGains gains_{};
  IsmcBacksteppingStatus status_ = IsmcBacksteppingStatus::not_set_up;
  AtanDifferentiator atan_;
  LevantDifferentiator levant_;
  double a4_floor_ = 0.0;
  double z_i_ = 0.0;
  double s_ = 0.0, u_ = 0.0, u_dot_ = 0.0, ee_ = 0.0, uh_ = 0.0;
  bool started_ = false, saturated_ = false, fault_ = true;
};

}  // namespace smc::runtime
