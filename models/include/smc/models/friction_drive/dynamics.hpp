#pragma once
// Dynamics of the friction drive of seed 002 (Canudas de Wit, "Control of friction-driven
// systems", eqs. (1)-(6), signs as checked in ../shared/spec/seed-002-friction-drive.md):
//   I ω̇  = −r F + τ               (slave, disturbance torque τ)
//   J ω̇1 =  ρ F + u               (master, torque u)
//   ṽ = r ω − ρ ω1                (sliding velocity)
//   ż  = σ0 (ṽ − |ṽ| z / g(ṽ)),   F = z + σ1 ż
// The contact is dissipative: the power −F ṽ it takes is ≤ 0 on average, and |z(0)| ≤ F_S
// implies |z(t)| ≤ F_S. The kinematic variant (piezoelectric/ultrasonic motors) takes the
// master speed ω1 as the input instead of u; its state is (ω, z).
// The bristle state is stiff: its pole is ≈ −σ0 |ṽ| / g in slip (≈ −7e3 s⁻¹ at ṽ = 0.2 m/s),
// the contact mode √(σ0/m_eff) ≈ 390 rad/s; integrate it with an L-stable method
// (verify/implicit_integrator.hpp).
#include "smc/models/friction_drive/parameters.hpp"

namespace smc::models {

/// ṽ = r ω − ρ ω1 [m/s].
double friction_drive_sliding_velocity(const FrictionDriveParameters& p, double slave_speed,
                                       double master_speed) noexcept;

/// The contact at bristle force z [N] and sliding velocity ṽ: ż [N/s] and F [N].
struct FrictionDriveContact {
  double z_rate = 0.0;  ///< ż = σ0 (ṽ − |ṽ| z / g(ṽ))
  double force = 0.0;   ///< F = z + σ1 ż
};
FrictionDriveContact friction_drive_contact(const FrictionDriveParameters& p, double z,
                                            double sliding_velocity) noexcept;

/// Full dynamics, state x = (ω, ω1, z): writes (ω̇, ω̇1, ż) for master torque u [N m] and
/// slave disturbance τ [N m].
void friction_drive_derivative(const FrictionDriveParameters& p, const double x[3], double torque,
                               double disturbance, double dxdt[3]) noexcept;

/// Kinematic variant, state x = (ω, z): writes (ω̇, ż) for master speed ω1 [rad/s].
void friction_drive_kinematic_derivative(const FrictionDriveParameters& p, const double x[2],
                                         double master_speed, double disturbance,
                                         double dxdt[2]) noexcept;

}  // namespace smc::models
