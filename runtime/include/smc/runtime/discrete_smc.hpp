#pragma once
// Misawa's discrete sliding-mode controller with an adaptive boundary layer, in the form
// derived for the EHA of seed 001 (Wang, Habibi, Burton, Sampson, ACC 2006, eqs. (36)-(39);
// the printed equations are garbled, see docs/runtime.md "Discrete SMC" for the derivation):
//
//   e(k)   = xd(k) − x(k),       S(k) = C e(k),   C = [c1, c2, 1]            (22)-(23)
//   p̂(k)   = [S(k) + C (xd(k+1) − xd(k)) − Ts C f̂(x(k))] / g                 nominal equivalent
//   u(k)   = a p̂(k) + [b |p̂(k)| + β K / g] sat(S(k) / φ(k)),                 (37)
//            a = (β² + 1)/(2β),  b = (β² − 1)/(2β),  K = Σ + 2ε
//   φ(k+1) = max{ γ W(k),  2.2 β [g b |p̂(k)| + β K] / (3 − β²) },                (39)
//            W(k) = g (β² − 1) |p̂(k)| + (1 + β²) Σ + 2 β² ε
//
// for the plant S(k+1) = S(k) + C(xd(k+1) − xd(k)) − Ts C f̂(x) − g Δb u(k) − d(k), where
// g = Ts C b̂ is the nominal input gain of S, Δb ∈ [1/β, β] the input-gain uncertainty and
// |d(k)| ≤ Σ the lumped discretisation error and disturbance. The nominal drift is
//   C f̂(x) = c1 x2 + c2 x3 + f̂3(x),
//   f̂3(x)  = f_x3 x3 + f_x2 x2 + (f_x2x3 x2 x3 + f_x2x2 x2² + f_0) sign(x2)   (the EHA's (11)).
// Guarantees (proved in docs/runtime.md, tested in tests/runtime/discrete_smc_test.cpp):
//   * Inside the layer, |S(k+1)| ≤ W(k) for every admissible Δb and d. With γ = 1 (the
//     default) φ(k+1) ≥ W(k), so the layer is invariant: once |S| ≤ φ, it stays.
//     γ < 1 is the paper's shrunk layer: not invariant in the worst case.
//   * The second term of (39) keeps the in-layer loop gain β(g b|p̂| + βK)/φ ≤ (3 − β²)/2.2
//     < 1, which removes the two-sample chattering of the plain γ-shrunk layer.
//   * Needs 1 ≤ β < √3 (checked by validate()).
// Both hold while the command is not saturated (u_max): saturation is reported.
//
// Runtime guarantees: no heap, no exceptions, no I/O, constant time, never NaN out. A
// non-finite input (or an update that overflows) gives a hold sample: the command 0, φ
// kept, a sticky fault flag until reset().
#include <array>
#include <cstddef>

#include "smc/runtime/numeric.hpp"

namespace smc::runtime {

/// Discrete SMC gains (plain data), SI units of the EHA: x = (position [m], velocity [m/s],
/// acceleration [m/s²]), u = pump speed [rad/s].
struct DiscreteSmcGains {
  double c1 = 0.0;       ///< surface coefficient of e1; > 0 (C = [c1, c2, 1] Hurwitz/Schur)
  double c2 = 0.0;       ///< surface coefficient of e2; > 0
  double ts = 0.0;       ///< sample period Ts [s]; > 0
  double g = 0.0;        ///< nominal input gain of S, g = Ts C b̂ [(m/s²)/(rad/s)]; ≠ 0, finite
  double f_x3 = 0.0;     ///< drift coefficients of f̂3 (see the header comment); finite
  double f_x2 = 0.0;
  double f_x2x3 = 0.0;
  double f_x2x2 = 0.0;
  double f_0 = 0.0;
  double beta = 1.0;     ///< gain-margin factor β; 1 ≤ β < √3; covers Δb ∈ [1/β, β]
  double sigma = 0.0;    ///< Σ ≥ |d(k)| (discretisation + lumped uncertainty in S units); ≥ 0
  double epsilon = 0.0;  ///< ε > 0 (reaching margin; K = Σ + 2ε)
  double gamma = 1.0;    ///< boundary-layer factor γ in (0, 1]; 1 = provably invariant layer
  double u_max = 0.0;    ///< |u| ≤ u_max; > 0, finite
  double phi_initial = 0.0;  ///< φ(0) > 0, finite
};

/// Outcome of DiscreteSmc::setup: ok, or the first invalid field in struct order.
enum class DiscreteSmcStatus {
  ok = 0,
  not_set_up = 1,
  invalid_surface = 2,          ///< c1 or c2 not finite or ≤ 0
  invalid_sample_period = 3,    ///< ts not finite or ≤ 0
  invalid_input_gain = 4,       ///< g not finite or 0
  invalid_drift = 5,            ///< a drift coefficient not finite
  invalid_beta = 6,             ///< β not finite, < 1 or ≥ √3
  invalid_sigma = 7,            ///< Σ not finite or < 0
  invalid_epsilon = 8,          ///< ε not finite or ≤ 0
  invalid_gamma = 9,            ///< γ not in (0, 1]
  invalid_output_limit = 10,    ///< u_max not finite or ≤ 0
  invalid_initial_layer = 11,   ///< φ(0) not finite or ≤ 0
};

constexpr const char* to_string(DiscreteSmcStatus s) noexcept {
  switch (s) {
    case DiscreteSmcStatus::ok: return "ok";
    case DiscreteSmcStatus::not_set_up: return "not_set_up";
    case DiscreteSmcStatus::invalid_surface: return "invalid_surface";
    case DiscreteSmcStatus::invalid_sample_period: return "invalid_sample_period";
    case DiscreteSmcStatus::invalid_input_gain: return "invalid_input_gain";
    case DiscreteSmcStatus::invalid_drift: return "invalid_drift";
    case DiscreteSmcStatus::invalid_beta: return "invalid_beta";
    case DiscreteSmcStatus::invalid_sigma: return "invalid_sigma";
    case DiscreteSmcStatus::invalid_epsilon: return "invalid_epsilon";
    case DiscreteSmcStatus::invalid_gamma: return "invalid_gamma";
    case DiscreteSmcStatus::invalid_output_limit: return "invalid_output_limit";
    case DiscreteSmcStatus::invalid_initial_layer: return "invalid_initial_layer";
  }
  return "unknown";
}

/// √3 to double precision: the upper limit of β (the (3 − β²) in (39)).
constexpr double kSqrt3 = 1.7320508075688772;

constexpr DiscreteSmcStatus validate(const DiscreteSmcGains& g) noexcept {
  if (!is_finite(g.c1) || !(g.c1 > 0.0) || !is_finite(g.c2) || !(g.c2 > 0.0)) return DiscreteSmcStatus::invalid_surface;
  if (!is_finite(g.ts) || !(g.ts > 0.0)) return DiscreteSmcStatus::invalid_sample_period;
  if (!is_finite(g.g) || g.g == 0.0) return DiscreteSmcStatus::invalid_input_gain;
  if (!is_finite(g.f_x3) || !is_finite(g.f_x2) || !is_finite(g.f_x2x3) || !is_finite(g.f_x2x2) || !is_finite(g.f_0)) {
    return DiscreteSmcStatus::invalid_drift;
  }
  if (!is_finite(g.beta) || g.beta < 1.0 || !(g.beta < kSqrt3)) return DiscreteSmcStatus::invalid_beta;
  if (!is_finite(g.sigma) || g.sigma < 0.0) return DiscreteSmcStatus::invalid_sigma;
  if (!is_finite(g.epsilon) || !(g.epsilon > 0.0)) return DiscreteSmcStatus::invalid_epsilon;
  if (!is_finite(g.gamma) || !(g.gamma > 0.0) || g.gamma > 1.0) return DiscreteSmcStatus::invalid_gamma;
  if (!is_finite(g.u_max) || !(g.u_max > 0.0)) return DiscreteSmcStatus::invalid_output_limit;
  if (!is_finite(g.phi_initial) || !(g.phi_initial > 0.0)) return DiscreteSmcStatus::invalid_initial_layer;
  return DiscreteSmcStatus::ok;
}

class DiscreteSmc {
 public:
  using Vector3 = std::array<double, 3>;

  DiscreteSmcStatus setup(const DiscreteSmcGains& gains) noexcept {
    status_ = validate(gains);
    gains_ = status_ == DiscreteSmcStatus::ok ? gains : DiscreteSmcGains{};
    reset();
    return status_;
  }

  /// One period: measured state x(k), reference xd(k) and xd(k+1) (each (pos, vel, acc))
  /// → pump speed u(k) ∈ [−u_max, u_max].
  double step(const Vector3& x, const Vector3& xd, const Vector3& xd_next) noexcept {
    if (status_ != DiscreteSmcStatus::ok) {
      fault_ = true;
      return 0.0;
    }
    for (std::size_t i = 0; i < 3; ++i) {
      if (!is_finite(x[i]) || !is_finite(xd[i]) || !is_finite(xd_next[i])) return hold();
    }
    const DiscreteSmcGains& g = gains_;
    const double s = surface(xd, x);
    const double reference_step = surface(xd_next, Vector3{0.0, 0.0, 0.0}) - surface(xd, Vector3{0.0, 0.0, 0.0});
    const double x2 = x[1], x3 = x[2];
    const double sgn = x2 > 0.0 ? 1.0 : (x2 < 0.0 ? -1.0 : 0.0);
    const double f3 = g.f_x3 * x3 + g.f_x2 * x2 + (g.f_x2x3 * x2 * x3 + g.f_x2x2 * x2 * x2 + g.f_0) * sgn;
    const double drift = g.c1 * x2 + g.c2 * x3 + f3;
    const double p = (s + reference_step - g.ts * drift) / g.g;
    const double beta2 = g.beta * g.beta;
    const double a = (beta2 + 1.0) / (2.0 * g.beta);
    const double b = (beta2 - 1.0) / (2.0 * g.beta);
    const double k = g.sigma + 2.0 * g.epsilon;
    const double abs_p = p < 0.0 ? -p : p;
    const double abs_g = g.g < 0.0 ? -g.g : g.g;
    const double switching = b * abs_p + g.beta * k / abs_g;
    // (sign: u = a p̂ + […]·sat(S/φ)·sign(g) so that the correction drives S toward 0.)
    const double v = a * p + switching * sat_unit(s / phi_) * (g.g < 0.0 ? -1.0 : 1.0);
    const double worst = abs_g * (beta2 - 1.0) * abs_p + (1.0 + beta2) * g.sigma + 2.0 * beta2 * g.epsilon;
    const double anti_chatter = 2.2 * g.beta * (abs_g * b * abs_p + g.beta * k) / (3.0 - beta2);
    const double phi_next = g.gamma * worst > anti_chatter ? g.gamma * worst : anti_chatter;
    if (!is_finite(s) || !is_finite(p) || !is_finite(v) || !is_finite(phi_next) || !(phi_next > 0.0)) return hold();
    const double u = saturate(v, -g.u_max, g.u_max);
    saturated_ = u != v;
    surface_ = s;
    equivalent_ = p;
    layer_used_ = phi_;
    phi_ = phi_next;
    command_ = u;
    return u;
  }

  /// φ = φ(0), fault and saturation cleared.
  void reset() noexcept {
    phi_ = status_ == DiscreteSmcStatus::ok ? gains_.phi_initial : 1.0;
    layer_used_ = phi_;
    surface_ = 0.0;
    equivalent_ = 0.0;
    command_ = 0.0;
    saturated_ = false;
    fault_ = false;
  }

  DiscreteSmcStatus status() const noexcept { return status_; }
  const DiscreteSmcGains& gains() const noexcept { return gains_; }
  bool fault() const noexcept { return fault_; }
  /// The last command was clipped to ±u_max (the layer guarantees assume it was not).
  bool saturated() const noexcept { return saturated_; }
  /// S(k) of the last valid sample.
  double surface_value() const noexcept { return surface_; }
  /// p̂(k) of the last valid sample.
  double equivalent_control() const noexcept { return equivalent_; }
  /// φ(k) used by the last valid sample.
  double layer_width_used() const noexcept { return layer_used_; }
  /// φ(k+1), the width the next sample will use.
  double layer_width() const noexcept { return phi_; }
  double last_command() const noexcept { return command_; }

 private:
  /// C (r − y) with C = [c1, c2, 1].
  double surface(const Vector3& r, const Vector3& y) const noexcept {
    return gains_.c1 * (r[0] - y[0]) + gains_.c2 * (r[1] - y[1]) + (r[2] - y[2]);
  }

  double hold() noexcept {
    fault_ = true;
    command_ = 0.0;
    return 0.0;
  }

  DiscreteSmcGains gains_{};
  DiscreteSmcStatus status_ = DiscreteSmcStatus::not_set_up;
  double phi_ = 1.0;
  double layer_used_ = 1.0;
  double surface_ = 0.0;
  double equivalent_ = 0.0;
  double command_ = 0.0;
  bool saturated_ = false;
  bool fault_ = false;
};

}  // namespace smc::runtime
