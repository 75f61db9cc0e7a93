#pragma once
// ISO 6358 flow through a pneumatic restriction, and the three-way servo-distributor of seed 004
// built from two such restrictions (the spec's assumed evaluation model of paper (41)).
//
//   q = C ρ0 p_up √(T0/T_up) · 1                                   if p_down/p_up ≤ b (choked)
//   q = C ρ0 p_up √(T0/T_up) · √(1 − ((p_down/p_up − b)/(1 − b))²)   if b < p_down/p_up < 1
//   q = 0                                                           if p_down ≥ p_up
//
// C: sonic conductance [m³/(s Pa)], b: critical pressure ratio, ρ0, T0: the standard reference
// atmosphere of ISO 8778 (1.185 kg/m³, 293.15 K). The subsonic branch is the elliptic law of
// ISO 6358:1989; it joins the choked branch continuously at p_down/p_up = b and goes to zero at
// p_down = p_up with infinite slope.
// Source: ISO 6358:1989 "Pneumatic fluid power — Components using compressible fluids —
// Determination of flow-rate characteristics"; ../shared/spec/seed-004-electropneumatic.md.
#include "smc/models/electropneumatic/parameters.hpp"

namespace smc::models {

/// Mass flow [kg/s] from p_up to p_down through a restriction of sonic conductance C ≥ 0 at
/// upstream temperature T > 0 (ISO 6358, see above). Zero if p_down ≥ p_up or p_up ≤ 0; a
/// negative p_down is treated as 0 (choked). Not validated here (hot path).
double iso6358_mass_flow(double conductance, double upstream_pressure, double downstream_pressure,
                         double critical_ratio, double temperature, double reference_density,
                         double reference_temperature) noexcept;

/// Net mass flow [kg/s] from node a to node b through one restriction, with flow reversal:
/// iso6358_mass_flow(a → b) − iso6358_mass_flow(b → a), both at the plant temperature T_s.
double iso6358_edge_mass_flow(const ElectropneumaticParameters& p, double conductance, double pressure_a,
                              double pressure_b) noexcept;

/// Sonic conductances of the two edges of a servo-distributor at opening u (clamped to [−1, 1]):
/// u > 0 opens supply → chamber (C_max u^e + C_leak) and leaves chamber → exhaust at C_leak;
/// u < 0 the other way round; u = 0 both at C_leak.
struct ServoDistributorConductances {
  double supply = 0.0;   ///< supply → chamber [m³/(s Pa)]
  double exhaust = 0.0;  ///< chamber → exhaust [m³/(s Pa)]
};
ServoDistributorConductances servo_distributor_conductances(const Iso6358ValveParameters& valve,
                                                            double opening) noexcept;

/// Mass flow INTO the chamber [kg/s] of a three-way servo-distributor at opening u ∈ [−1, 1]
/// (clamped) and chamber pressure p:
///   q = q_edge(C_supply(u); P_S → p) − q_edge(C_exhaust(u); p → P_exh).
/// For P_exh ≤ p ≤ P_S this is q(supply → chamber) − q(chamber → exhaust); outside that range
/// the edge flows reverse (iso6358_edge_mass_flow). With valve.opening_exponent = 1 it is exactly
/// affine in u on each side of 0: q = φ(p) + ψ(p, sign u) u with
///   φ(p) = C_leak [g(P_S, p) − g(p, P_exh)],  ψ_fill = C_max g(P_S, p),  ψ_exhaust = C_max g(p, P_exh),
/// g(up, down) the ISO 6358 flow per unit conductance (paper (41)). Not validated here.
double servo_distributor_mass_flow(const ElectropneumaticParameters& p, double opening,
                                   double chamber_pressure) noexcept;

}  // namespace smc::models
