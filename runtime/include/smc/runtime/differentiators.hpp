#pragma once
// Online differentiators of a sampled signal f(k Ts), for the derivative of the ideal force
// the backstepping needs (seed 003, Flayyih et al. 2020, Section 3.3).
//
// AtanDifferentiator — the paper's sliding-mode differentiator (38)-(39) (reconstructed in
// ../shared/spec/seed-003-hydraulic-exciter.md):
//   σ = η − f,   η̇ = −α atan(γ σ),   τ v̇ + v = −α atan(γ σ),   v ≈ ḟ.
//   Error bound (the spec's, dimensionally consistent form):
//   |v − ḟ| ≲ τ sup|f̈| + sup|f̈| / (α γ cos²(h/α)),  h = sup|ḟ| < α π/2 (else η cannot follow).
// LevantDifferentiator — Levant's robust exact differentiator of first order (Levant,
// "Robust exact differentiation via sliding mode technique", Automatica 34(3), 1998):
//   σ = z0 − f,   ż0 = −λ1 L^{1/2} |σ|^{1/2} sign σ + z1,   ż1 = −λ0 L sign σ,   z1 ≈ ḟ,
//   λ1 = 1.5, λ0 = 1.1, exact for |f̈| ≤ L in continuous time; sampled, |z1 − ḟ| = O(L Ts).
// Both are discretised by forward Euler (the low-pass exactly: v += (1 − e^{−Ts/τ})(w − v)).
// The first sample after reset() initialises η = z0 = f and v = z1 = 0.
// No heap, no exceptions, constant time; a non-finite input leaves the state unchanged and
// returns the last estimate; an update that overflows restarts the differentiator (estimate 0).
// Either event (and a step() before a successful setup()) sets a sticky fault flag that
// only reset() clears, like the controllers' (so a caller can tell a held estimate from a
// measured one).
#include <cmath>

#include "smc/runtime/numeric.hpp"

namespace smc::runtime {

class AtanDifferentiator {
 public:
  /// α > 0 [f/s], γ > 0 [1/f], τ > 0 [s], Ts > 0 [s]; returns false (and stays unusable) otherwise.
  bool setup(double alpha, double gamma, double tau, double ts) noexcept {
    ok_ = is_finite(alpha) && alpha > 0.0 && is_finite(gamma) && gamma > 0.0 && is_finite(tau) && tau > 0.0 &&
          is_finite(ts) && ts > 0.0;
    alpha_ = alpha;
    gamma_ = gamma;
    ts_ = ts;
    filter_ = ok_ ? -std::expm1(-ts / tau) : 0.0;
    reset();
    return ok_;
  }
  /// Restarts (the next sample initialises η = f) and clears the fault flag.
  void reset() noexcept {
    eta_ = 0.0;
    v_ = 0.0;
    started_ = false;
    fault_ = false;
  }
  /// One sample of f; returns the estimate of ḟ, |v| ≤ α π/2.
  double step(double f) noexcept {
    if (!ok_ || !is_finite(f)) {
      fault_ = true;
      return v_;
    }
    if (!started_) {
      eta_ = f;
      started_ = true;
    }
    const double w = -alpha_ * std::atan(gamma_ * (eta_ - f));
    eta_ += ts_ * w;
    v_ += filter_ * (w - v_);
    if (!is_finite(eta_) || !is_finite(v_)) restart();  // overflow: restart at the next sample
    return v_;
  }
  double estimate() const noexcept { return v_; }
  /// Sticky: a non-finite input, an overflow restart or a step() while not set up.
  bool fault() const noexcept { return fault_; }

 private:
  void restart() noexcept {
    reset();
    fault_ = true;
  }

  double alpha_ = 0.0, gamma_ = 0.0, ts_ = 0.0, filter_ = 0.0;
  double eta_ = 0.0, v_ = 0.0;
  bool ok_ = false, started_ = false, fault_ = false;
};

class LevantDifferentiator {
 public:
  static constexpr double kLambda1 = 1.5;
  static constexpr double kLambda0 = 1.1;
  /// L > 0 (a bound on |f̈|), Ts > 0.
  bool setup(double lipschitz, double ts) noexcept {
    ok_ = is_finite(lipschitz) && lipschitz > 0.0 && is_finite(ts) && ts > 0.0;
    l_ = lipschitz;
    sqrt_l_ = ok_ ? std::sqrt(lipschitz) : 0.0;
    ts_ = ts;
    reset();
    return ok_;
  }
  /// Restarts (the next sample initialises z0 = f) and clears the fault flag.
  void reset() noexcept {
    z0_ = 0.0;
    z1_ = 0.0;
    started_ = false;
    fault_ = false;
  }
  /// One sample of f; returns z1 ≈ ḟ (|Δz1| ≤ λ0 L Ts per sample).
  double step(double f) noexcept {
    if (!ok_ || !is_finite(f)) {
      fault_ = true;
      return z1_;
    }
    if (!started_) {
      z0_ = f;
      started_ = true;
    }
    const double sigma = z0_ - f;
    const double sg = sigma > 0.0 ? 1.0 : (sigma < 0.0 ? -1.0 : 0.0);
    const double dz0 = -kLambda1 * sqrt_l_ * std::sqrt(sigma * sg) * sg + z1_;
    const double dz1 = -kLambda0 * l_ * sg;
    z0_ += ts_ * dz0;
    z1_ += ts_ * dz1;
    if (!is_finite(z0_) || !is_finite(z1_)) restart();  // overflow: restart at the next sample
    return z1_;
  }
  double estimate() const noexcept { return z1_; }
  /// Sticky: a non-finite input, an overflow restart or a step() while not set up.
  bool fault() const noexcept { return fault_; }

 private:
  void restart() noexcept {
    reset();
    fault_ = true;
  }

  double l_ = 0.0, sqrt_l_ = 0.0, ts_ = 0.0;
  double z0_ = 0.0, z1_ = 0.0;
  bool ok_ = false, started_ = false, fault_ = false;
};

}  // namespace smc::runtime
