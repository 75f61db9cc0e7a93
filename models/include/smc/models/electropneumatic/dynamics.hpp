#pragma once
// Dynamics of the electropneumatic actuator of seed 004 (paper (36)-(40)).
//   ẏ = v                                                            (36)
//   M v̇ = S_P p_P − S_N p_N − b_v v − F_f − F_ext                     (37)
//   F_f(v) = [F_C + (F_S − F_C) exp(−|v|/c_s)] sign(v)                (38)
//   F_ext = (S_P − S_N) P_E                                           (39)
//   ṗ_P = (k r T_s / V_P(y)) [q_P − (S_P/(r T_s)) p_P v],  V_P = V_DP + S_P (l/2 + y)   (40)
//   ṗ_N = (k r T_s / V_N(y)) [q_N + (S_N/(r T_s)) p_N v],  V_N = V_DN + S_N (l/2 − y)
// q_P, q_N: mass flows into the chambers (servo_distributor_mass_flow for the evaluation model,
// FlowPolynomialModel for the control model (41)). The stick/slip treatment of F_f at v = 0
// (Karnopp band friction_velocity_band) belongs to the simulator adapter: the derivative takes
// the friction force as an argument.
#include "smc/models/electropneumatic/parameters.hpp"

namespace smc::models {

/// y [m] (0 = mid-stroke), v [m/s], p_P, p_N [Pa abs].
struct ElectropneumaticState {
  double position = 0.0, velocity = 0.0, pressure_p = 0.0, pressure_n = 0.0;
};

/// The dry friction (38) [N]: [F_C + (F_S − F_C) exp(−|v|/c_s)] sign(v), sign(0) = 0; it tends
/// to ±F_S for v → 0± and to ±F_C for |v| ≫ c_s.
double electropneumatic_dry_friction(const ElectropneumaticParameters& p, double velocity) noexcept;

/// The magnitude of (38), F_C + (F_S − F_C) exp(−|v|/c_s) [N] (F_S at v = 0): the level a
/// sliding mode's friction opposes the motion with.
double electropneumatic_friction_level(const ElectropneumaticParameters& p, double velocity) noexcept;

/// Every force on the piston except dry friction [N]: S_P p_P − S_N p_N − b_v v − F_ext.
double electropneumatic_applied_force(const ElectropneumaticParameters& p, const ElectropneumaticState& x) noexcept;

/// ẋ of (36)-(40) for mass flows q_P, q_N into the chambers [kg/s] and the friction force F_f
/// [N] chosen by the caller. Requires V_P(y), V_N(y) > 0 (true for |y| ≤ l/2).
ElectropneumaticState electropneumatic_derivative(const ElectropneumaticParameters& p, const ElectropneumaticState& x,
                                                  double mass_flow_p, double mass_flow_n,
                                                  double friction_force) noexcept;

/// Rest state at position y with chamber P pressure p_P and the p_N that balances the forces
/// without friction: S_P p_P − S_N p_N − F_ext = 0. Throws std::invalid_argument
/// "electropneumatic_equilibrium.<argument>: …" if |y| > l/2 or p_P is not finite and positive.
ElectropneumaticState electropneumatic_equilibrium(const ElectropneumaticParameters& p, double position,
                                                   double pressure_p);

}  // namespace smc::models
