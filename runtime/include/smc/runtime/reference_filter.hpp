#pragma once
// Smooth references for controllers that need derivatives of the reference (the seed 004
// MIMO SMC needs y_d, ẏ_d, ÿ_d, y_d''' and p_Pd, ṗ_Pd; Assumption 2 of Ayadi et al. 2018:
// references bounded with bounded derivatives).
//
// A cascade of n ≤ 4 identical first-order lags of bandwidth ω fed by a raw target r held
// constant over each sample (a set point, a step sequence, a sampled sine):
//   ẋ1 = ω (r − x1),  ẋ_k = ω (x_{k−1} − x_k),  reference = x_n,
// whose output is n − 1 times differentiable with derivatives exact functions of the states
// (n = 4: ẋ4 = ω(x3 − x4), ẍ4 = ω²(x2 − 2x3 + x4), x4''' = ω³(x1 − 3x2 + 3x3 − x4)).
// The update is the exact zero-order-hold discretisation: with δ_k = x_k − r,
//   δ_k(t + T) = e^{−ωT} Σ_{j ≤ k} δ_j(t) (ωT)^{k−j}/(k−j)!.
// No heap, no exceptions, constant time. A non-finite target holds the previous one; a finite
// target so far from the states that the update (or a derivative of the new states)
// overflows is rejected the same way: the states do not move, so the output and its
// derivatives are always finite. Either event (and a step() before a successful setup())
// sets a sticky fault flag that reset() clears.
#include "smc/runtime/numeric.hpp"

#include <cmath>

namespace smc::runtime {

/// The reference and its derivatives up to order − 1 (higher ones 0).
struct ReferenceSample {
  double value = 0.0, rate = 0.0, acceleration = 0.0, jerk = 0.0;
};

class LagCascadeReference {
 public:
  /// order ∈ [1, 4], bandwidth ω > 0 [rad/s], ts > 0 [s]; false (and not set up) otherwise.
  bool setup(int order, double bandwidth, double ts) noexcept {
    ok_ = order >= 1 && order <= 4 && is_finite(bandwidth) && bandwidth > 0.0 && is_finite(ts) && ts > 0.0;
    if (!ok_) return false;
    order_ = order;
    omega_ = bandwidth;
    const double wt = bandwidth * ts;
    const double decay = std::exp(-wt);
    coefficient_[0] = decay;
    coefficient_[1] = decay * wt;
    coefficient_[2] = decay * wt * wt / 2.0;
    coefficient_[3] = decay * wt * wt * wt / 6.0;
    reset(0.0);
    return true;
  }
  bool is_set_up() const noexcept { return ok_; }

  /// All states at rest at `value` (and the held target); clears the fault flag.
  void reset(double value) noexcept {
    const double v = is_finite(value) ? value : 0.0;
    for (double& x : x_) x = v;
    target_ = v;
    fault_ = false;
  }

  /// Takes the new target (held for the coming period), returns the reference at the current
  /// time and advances the states by one period.
  ReferenceSample step(double target) noexcept {
    if (!ok_) {
      fault_ = true;
      return sample();
    }
    const double previous_target = target_;
    if (is_finite(target)) {
      target_ = target;
    } else {
      fault_ = true;
    }
    ReferenceSample now = sample();
    if (!finite(now)) {  // the new target overflows the rate of a single lag: reject it
      target_ = previous_target;
      fault_ = true;
      now = sample();
    }
    double delta[4];
    double next[4] = {x_[0], x_[1], x_[2], x_[3]};
    bool overflow = false;
    for (int k = 0; k < order_; ++k) delta[k] = x_[k] - target_;
    for (int k = 0; k < order_; ++k) {
      double sum = 0.0;
      for (int j = 0; j <= k; ++j) sum += coefficient_[k - j] * delta[j];
      next[k] = target_ + sum;
      overflow = overflow || !is_finite(delta[k]) || !is_finite(next[k]);
    }
    const double held[4] = {x_[0], x_[1], x_[2], x_[3]};
    for (int k = 0; k < 4; ++k) x_[k] = next[k];
    if (overflow || !finite(sample())) {  // keep the states (and the target) that were finite
      for (int k = 0; k < 4; ++k) x_[k] = held[k];
      target_ = previous_target;
      fault_ = true;
      now = sample();  // the rate of a single lag must not see the rejected target
    }
    return now;
  }

  /// Sticky: a non-finite or overflowing target was rejected, or step() ran while not set up.
  bool fault() const noexcept { return fault_; }

  /// The current output and its derivatives, from the states (and the held target for the
  /// rate of a single lag).
  ReferenceSample sample() const noexcept {
    ReferenceSample s;
    if (!ok_) return s;
    const double w = omega_;
    const int n = order_;
    const double r = target_;
    const double x1 = x_[0], x2 = n >= 2 ? x_[1] : 0.0, x3 = n >= 3 ? x_[2] : 0.0, x4 = n >= 4 ? x_[3] : 0.0;
    switch (n) {
      case 1:
        s.value = x1;
        s.rate = w * (r - x1);
        break;
      case 2:
        s.value = x2;
        s.rate = w * (x1 - x2);
        break;
      case 3:
        s.value = x3;
        s.rate = w * (x2 - x3);
        s.acceleration = w * w * (x1 - 2.0 * x2 + x3);
        break;
      default:
        s.value = x4;
        s.rate = w * (x3 - x4);
        s.acceleration = w * w * (x2 - 2.0 * x3 + x4);
        s.jerk = w * w * w * (x1 - 3.0 * x2 + 3.0 * x3 - x4);
        break;
    }
    return s;
  }

 private:
  static bool finite(const ReferenceSample& s) noexcept {
    return is_finite(s.value) && is_finite(s.rate) && is_finite(s.acceleration) && is_finite(s.jerk);
  }

  double x_[4] = {0.0, 0.0, 0.0, 0.0};
  double coefficient_[4] = {1.0, 0.0, 0.0, 0.0};
  double omega_ = 1.0;
  double target_ = 0.0;
  int order_ = 1;
  bool ok_ = false;
  bool fault_ = false;
};

}  // namespace smc::runtime
