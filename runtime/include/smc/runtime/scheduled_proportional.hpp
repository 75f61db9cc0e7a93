#pragma once
// Gain-scheduled proportional controller (SPC), the baseline of seed 001 (Wang, Habibi,
// Burton, Sampson, ACC 2006, Section V):
//
//   e = r − y,   u = sat(P(e) · e),   P(e) = gain_far  if |e| > band
//                                          = gain_near otherwise
//
// Paper values: gain_far = 6980, gain_near = 42800 [(rad/s)/m], band = 5e-4 m; Case II
// multiplies both by 100 (unstable on the EHA model: the recipe reports it as such).
// Runtime guarantees: no heap, no exceptions, no I/O, constant time, never NaN out; a
// non-finite input gives the command 0 and a sticky fault flag until reset().
#include "smc/runtime/numeric.hpp"

namespace smc::runtime {

struct ScheduledProportionalGains {
  double gain_far = 0.0;   ///< P for |e| > band; finite, ≥ 0
  double gain_near = 0.0;  ///< P for |e| ≤ band; finite, ≥ 0
  double band = 0.0;       ///< switching half-width [unit of e]; finite, ≥ 0
  double u_max = 0.0;      ///< |u| ≤ u_max; finite, > 0
};

enum class ScheduledProportionalStatus {
  ok = 0,
  not_set_up = 1,
  invalid_gain = 2,          ///< a gain not finite or negative
  invalid_band = 3,          ///< band not finite or negative
  invalid_output_limit = 4,  ///< u_max not finite or ≤ 0
};

constexpr const char* to_string(ScheduledProportionalStatus s) noexcept {
  switch (s) {
    case ScheduledProportionalStatus::ok: return "ok";
    case ScheduledProportionalStatus::not_set_up: return "not_set_up";
    case ScheduledProportionalStatus::invalid_gain: return "invalid_gain";
    case ScheduledProportionalStatus::invalid_band: return "invalid_band";
    case ScheduledProportionalStatus::invalid_output_limit: return "invalid_output_limit";
  }
  return "unknown";
}

constexpr ScheduledProportionalStatus validate(const ScheduledProportionalGains& g) noexcept {
  if (!is_finite(g.gain_far) || g.gain_far < 0.0 || !is_finite(g.gain_near) || g.gain_near < 0.0) {
    return ScheduledProportionalStatus::invalid_gain;
  }
  if (!is_finite(g.band) || g.band < 0.0) return ScheduledProportionalStatus::invalid_band;
  if (!is_finite(g.u_max) || !(g.u_max > 0.0)) return ScheduledProportionalStatus::invalid_output_limit;
  return ScheduledProportionalStatus::ok;
}

class ScheduledProportional {
 public:
  ScheduledProportionalStatus setup(const ScheduledProportionalGains& gains) noexcept {
    status_ = validate(gains);
    gains_ = status_ == ScheduledProportionalStatus::ok ? gains : ScheduledProportionalGains{};
    reset();
    return status_;
  }

  /// Measurement y, reference r → u ∈ [−u_max, u_max].
  double step(double measurement, double reference) noexcept {
    if (status_ != ScheduledProportionalStatus::ok || !is_finite(measurement) || !is_finite(reference)) {
      fault_ = true;
      command_ = 0.0;
      return 0.0;
    }
    const double e = reference - measurement;
    const double abs_e = e < 0.0 ? -e : e;
    const double p = abs_e > gains_.band ? gains_.gain_far : gains_.gain_near;
    command_ = saturate(p * e, -gains_.u_max, gains_.u_max);  // p·e = ±inf on overflow: clamped
    return command_;
  }

  void reset() noexcept {
    command_ = 0.0;
    fault_ = false;
  }

  ScheduledProportionalStatus status() const noexcept { return status_; }
  const ScheduledProportionalGains& gains() const noexcept { return gains_; }
  bool fault() const noexcept { return fault_; }
  double last_command() const noexcept { return command_; }

 private:
  ScheduledProportionalGains gains_{};
  ScheduledProportionalStatus status_ = ScheduledProportionalStatus::not_set_up;
  double command_ = 0.0;
  bool fault_ = false;
};

}  // namespace smc::runtime
