#pragma once
// A scalar time signal described as data: a piecewise-linear base (initial value, then
// steps and ramps in time order) plus a sum of sinusoids. Used for set points
// (e.g. 2 → 3 → 2 bar) and for disturbances of closed-loop scenarios.
//
//   base(t) = initial_value                                   before the first move
//           = target_k                                        after move k has ended
//           = v_{k-1} + (target_k − v_{k-1}) (t − t_k)/d_k    during a ramp (d_k > 0)
//   value(t) = base(t) + Σ_j A_j sin(2π f_j (t − t_j) + φ_j)   for t_j ≤ t < end_j
#include <limits>
#include <string>
#include <vector>

namespace smc::verify {

/// One change of the piecewise-linear base: at `time` the base starts moving to `target`
/// and reaches it after `duration` seconds (duration 0: a step).
struct SignalMove {
  double time = 0.0;      ///< start of the move [s]
  double target = 0.0;    ///< value after the move (signal units)
  double duration = 0.0;  ///< ramp duration [s]; 0 = instantaneous step
};

/// A sinusoid added to the base on [start_time, end_time).
struct SignalSine {
  double amplitude = 0.0;   ///< peak amplitude (signal units)
  double frequency = 0.0;   ///< [Hz], > 0
  double phase = 0.0;       ///< [rad] at start_time
  double start_time = 0.0;  ///< [s]
  double end_time = std::numeric_limits<double>::infinity();  ///< [s], > start_time
};

/// The signal itself. Plain data; call validate() after filling it by hand.
struct Signal {
  double initial_value = 0.0;
  std::vector<SignalMove> moves;  ///< in time order, not overlapping
  std::vector<SignalSine> sines;

  /// Throws std::invalid_argument naming the field (`what` prefixes the message) when a
  /// value is not finite, a duration is negative, moves are out of order or overlap, or a
  /// sine has frequency ≤ 0 or an empty interval.
  void validate(const std::string& what = "signal") const;

  double value(double t) const;
  /// Base value before any sinusoid.
  double base_value(double t) const;
  /// dvalue/dt at t (right derivative at ramp ends; steps contribute nothing: their
  /// impulses are not represented).
  double slope(double t) const;
  /// d²value/dt² at t away from breakpoints (the piecewise-linear base contributes 0).
  double curvature(double t) const;
  /// Smallest time > t at which the signal or its slope may jump (step times, ramp ends,
  /// sine start/end); +inf if none. The closed loop integrates up to these exactly.
  double next_breakpoint(double t) const;
  bool is_constant() const { return moves.empty() && sines.empty(); }

  /// A constant signal.
  static Signal constant(double value);
  /// Piecewise-constant steps: starts at `initial`, jumps to values[k] at times[k].
  static Signal steps(double initial, const std::vector<double>& times,
                      const std::vector<double>& values);
};

}  // namespace smc::verify
