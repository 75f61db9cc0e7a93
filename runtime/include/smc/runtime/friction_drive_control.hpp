#pragma once
// Speed control of a friction-driven slave wheel (seed 002: C. Canudas de Wit, "Control of
// friction-driven systems"), three laws. Errors: e = ω − ω_d (slave), e1 = ω1 − (r/ρ) ω_d
// (master), integral η = ∫ e dt.
//   kinematic    (Thm 1, master speed is the input):  u = ω1 = (r ω − k e − kI η) / ρ,
//                so ṽ = r ω − ρ ω1 = k e + kI η and the friction pushes e → 0 (k > 0,
//                kI ≥ 0: kI = 0 is the theorem's law);
//   master_slave (Thm 2, master torque):               u = −k e1            (k > 0);
//   robust       ((31)-(33), slave disturbance τ):     u = −k e1 − kP e − kI η
//                (k > 0, kP ≥ 0, kI > 0); at the stick equilibrium e = 0, F = τ/r and
//                u = −ρ τ / r.
// Discretisation at Ts: u_k from the samples, η_{k+1} = η_k + Ts e_k (forward Euler).
// Saturation |u| ≤ u_max (torque [N m] or master speed [rad/s]). Anti-windup by conditional
// integration: while the unsaturated command v_k is beyond a limit, η is not integrated in
// the direction that pushes v_k further out; and |kI η| ≤ u_max (ρ u_max for the kinematic
// law) always, so the integral alone can never demand more than the command range.
//
// Runtime guarantees: no heap, no exceptions, no I/O, constant time, never NaN out. A
// non-finite input (or an update that overflows) gives a hold sample: the safe command 0, η
// kept, and a sticky fault flag until reset(). The kinematic law does not read ω1.
#include "smc/runtime/numeric.hpp"

namespace smc::runtime {

/// The control law. The numeric values are part of the C API (SMC_FRICTION_DRIVE_LAW_*).
enum class FrictionDriveLaw { kinematic = 0, master_slave = 1, robust = 2 };

constexpr const char* to_string(FrictionDriveLaw law) noexcept {
  switch (law) {
    case FrictionDriveLaw::kinematic:
      return "kinematic";
    case FrictionDriveLaw::master_slave:
      return "master_slave";
    case FrictionDriveLaw::robust:
      return "robust";
  }
  return "unknown";
}

/// Gains of the friction-drive speed controller (plain data).
struct FrictionDriveGains {
  FrictionDriveLaw law = FrictionDriveLaw::master_slave;
  double k = 0.0;              ///< k > 0: [m] (kinematic) or [N m s/rad] (torque laws)
  double kp = 0.0;             ///< kP ≥ 0 [N m s/rad] (robust only; 0 otherwise)
  double ki = 0.0;             ///< kI [N m/rad] (robust: > 0; kinematic: ≥ 0 [m/s]; else 0)
  double master_radius = 0.0;  ///< ρ > 0 [m]
  double slave_radius = 0.0;   ///< r > 0 [m]
  double ts = 0.0;             ///< sample period [s], > 0
  double u_max = 0.0;          ///< |u| ≤ u_max, > 0
};

/// Outcome of FrictionDriveControl::setup. Values are part of the C API.
enum class FrictionDriveStatus {
  ok = 0,
  not_set_up = 1,
  invalid_law = 2,            ///< not one of the enum values
  invalid_k = 3,              ///< k not finite or ≤ 0
  invalid_kp = 4,             ///< kP not finite, < 0, or ≠ 0 outside the robust law
  invalid_ki = 5,             ///< kI not finite, < 0, 0 for the robust law, ≠ 0 for master_slave
  invalid_radius = 6,         ///< ρ or r not finite or ≤ 0
  invalid_sample_period = 7,  ///< ts not finite or ≤ 0
  invalid_output_limit = 8,   ///< u_max not finite or ≤ 0
};

constexpr const char* to_string(FrictionDriveStatus status) noexcept {
  switch (status) {
    case FrictionDriveStatus::ok:
      return "ok";
    case FrictionDriveStatus::not_set_up:
      return "not_set_up";
    case FrictionDriveStatus::invalid_law:
      return "invalid_law";
    case FrictionDriveStatus::invalid_k:
      return "invalid_k";
    case FrictionDriveStatus::invalid_kp:
      return "invalid_kp";
    case FrictionDriveStatus::invalid_ki:
      return "invalid_ki";
    case FrictionDriveStatus::invalid_radius:
      return "invalid_radius";
    case FrictionDriveStatus::invalid_sample_period:
      return "invalid_sample_period";
    case FrictionDriveStatus::invalid_output_limit:
      return "invalid_output_limit";
  }
  return "unknown";
}

/// Checks a gain set; returns what FrictionDriveControl::setup would return.
constexpr FrictionDriveStatus validate(const FrictionDriveGains& g) noexcept {
  const bool known = g.law == FrictionDriveLaw::kinematic || g.law == FrictionDriveLaw::master_slave ||
                     g.law == FrictionDriveLaw::robust;
  if (!known) {
    return FrictionDriveStatus::invalid_law;
  }
  if (!is_finite(g.k) || !(g.k > 0.0)) {
    return FrictionDriveStatus::invalid_k;
  }
  if (!is_finite(g.kp) || g.kp < 0.0 || (g.law != FrictionDriveLaw::robust && g.kp != 0.0)) {
    return FrictionDriveStatus::invalid_kp;
  }
  if (!is_finite(g.ki) || g.ki < 0.0 || (g.law == FrictionDriveLaw::robust && !(g.ki > 0.0)) ||
      (g.law == FrictionDriveLaw::master_slave && g.ki != 0.0)) {
    return FrictionDriveStatus::invalid_ki;
  }
  if (!is_finite(g.master_radius) || !(g.master_radius > 0.0) || !is_finite(g.slave_radius) ||
      !(g.slave_radius > 0.0)) {
    return FrictionDriveStatus::invalid_radius;
  }
  if (!is_finite(g.ts) || !(g.ts > 0.0)) {
    return FrictionDriveStatus::invalid_sample_period;
  }
  if (!is_finite(g.u_max) || !(g.u_max > 0.0)) {
    return FrictionDriveStatus::invalid_output_limit;
  }
  return FrictionDriveStatus::ok;
}

/// The controller. Usage: setup(gains), then step(ω, ω1, ω_d) every Ts; reset() restarts.
class FrictionDriveControl {
 public:
  FrictionDriveStatus setup(const FrictionDriveGains& gains) noexcept {
    status_ = validate(gains);
    gains_ = status_ == FrictionDriveStatus::ok ? gains : FrictionDriveGains{};
    integral_limit_ = 0.0;
    if (status_ == FrictionDriveStatus::ok && gains.ki > 0.0) {
      const double range = gains.law == FrictionDriveLaw::kinematic ? gains.master_radius * gains.u_max : gains.u_max;
      integral_limit_ = range / gains.ki;
    }
    reset();
    return status_;
  }

  /// One sample: slave speed ω, master speed ω1 (unused by the kinematic law), desired slave
  /// speed ω_d [rad/s] → command u ∈ [−u_max, u_max].
  double step(double slave_speed, double master_speed, double desired_speed) noexcept {
    if (status_ != FrictionDriveStatus::ok) {
      fault_ = true;
      return 0.0;
    }
    const bool kinematic = gains_.law == FrictionDriveLaw::kinematic;
    if (!is_finite(slave_speed) || !is_finite(desired_speed) || (!kinematic && !is_finite(master_speed))) {
      return hold();
    }
    const double e = slave_speed - desired_speed;
    double v = 0.0;
    if (kinematic) {
      v = (gains_.slave_radius * slave_speed - gains_.k * e - gains_.ki * integral_) / gains_.master_radius;
      master_error_ = 0.0;
    } else {
      master_error_ = master_speed - (gains_.slave_radius / gains_.master_radius) * desired_speed;
      v = -gains_.k * master_error_ - gains_.kp * e - gains_.ki * integral_;
    }
    if (!is_finite(v) || !is_finite(e)) {
      return hold();
    }
    const double u = saturate(v, -gains_.u_max, gains_.u_max);
    saturated_ = u != v;
    // Conditional integration: η grows with e and v falls with η (−kI η in every law).
    if (gains_.ki > 0.0) {
      const bool winds_up = (v > gains_.u_max && e < 0.0) || (v < -gains_.u_max && e > 0.0);
      if (!winds_up) {
        integral_ = saturate(integral_ + gains_.ts * e, -integral_limit_, integral_limit_);
      }
    }
    error_ = e;
    last_command_ = u;
    return u;
  }

  void reset() noexcept {
    integral_ = 0.0;
    error_ = 0.0;
    master_error_ = 0.0;
    last_command_ = 0.0;
    saturated_ = false;
    fault_ = status_ != FrictionDriveStatus::ok;
  }

  FrictionDriveStatus status() const noexcept { return status_; }
  bool fault() const noexcept { return fault_; }
  const FrictionDriveGains& gains() const noexcept { return gains_; }
  double integral() const noexcept { return integral_; }          ///< η for the next sample
  double integral_limit() const noexcept { return integral_limit_; }  ///< |η| ≤ this (0: no integral)
  double speed_error() const noexcept { return error_; }          ///< e of the last valid sample
  double master_error() const noexcept { return master_error_; }  ///< e1 of the last valid sample
  bool saturated() const noexcept { return saturated_; }          ///< the last command was clipped
  double last_command() const noexcept { return last_command_; }

 private:
  double hold() noexcept {
    fault_ = true;
    saturated_ = false;
    last_command_ = 0.0;
    return 0.0;
  }

  FrictionDriveGains gains_{};
  FrictionDriveStatus status_ = FrictionDriveStatus::not_set_up;
  double integral_limit_ = 0.0;
  double integral_ = 0.0;
  double error_ = 0.0;
  double master_error_ = 0.0;
  double last_command_ = 0.0;
  bool saturated_ = false;
  bool fault_ = true;
};

}  // namespace smc::runtime
