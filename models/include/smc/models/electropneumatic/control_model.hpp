#pragma once
// The control model of seed 004 (paper (42)-(51)) for input–output linearisation: dry friction
// neglected (Assumption 3), mass flows from the affine polynomial model (41),
// outputs h = [y, p_P] (44), diffeomorphism z = [y, v, a, p_P] (45) with
//   a = (S_P p_P − S_N p_N − b_v v − F_ext)/M,
// relative degrees 3 and 1, and
//   y''' = L_f³h1 + L_g1 L_f²h1 u_P + L_g2 L_f²h1 u_N,    ṗ_P = L_f h2 + L_g1 h2 u_P,
//   L_f³h1    = [S_P (k r T φ_P − k S_P p_P v)/V_P − S_N (k r T φ_N + k S_N p_N v)/V_N − b_v a]/M
//   L_g1L_f²h1 = S_P k r T ψ_P(p_P, sign u_P)/(M V_P) > 0
//   L_g2L_f²h1 = −S_N k r T ψ_N(p_N, sign u_N)/(M V_N) < 0     ((49): its minus sign was lost in extraction)
//   L_f h2    = (k r T φ_P − k S_P p_P v)/V_P,   L_g1 h2 = k r T ψ_P/V_P > 0,   L_g2 h2 = 0
// G = [[L_g1L_f²h1, L_g2L_f²h1], [L_g1h2, 0]], det G = −L_g2L_f²h1 · L_g1h2 > 0 while ψ > 0,
// which holds for P_E < p < P_S (G is singular where a valve's ψ vanishes).
// The runtime controller (runtime/electropneumatic_smc.hpp) carries its own copy of these
// formulas (it may not depend on models/); tests check that both agree.
#include "smc/models/electropneumatic/dynamics.hpp"
#include "smc/models/electropneumatic/flow_polynomial.hpp"
#include "smc/models/electropneumatic/parameters.hpp"

namespace smc::models {

/// z = [y, v, a, p_P] of (45).
struct PneumaticLinearisingCoordinates {
  double position = 0.0, velocity = 0.0, acceleration = 0.0, pressure_p = 0.0;
};

/// z(x) (45) (a from the pressures: there is no accelerometer).
PneumaticLinearisingCoordinates linearising_coordinates(const ElectropneumaticParameters& p,
                                                        const ElectropneumaticState& x) noexcept;
/// x(z): the inverse diffeomorphism, p_N = (S_P p_P − b_v v − F_ext − M a)/S_N.
ElectropneumaticState state_from_linearising_coordinates(const ElectropneumaticParameters& p,
                                                         const PneumaticLinearisingCoordinates& z) noexcept;

/// The Lie derivatives of (46)-(51) at x for the signs of the openings (ψ branch).
struct PneumaticLieDerivatives {
  double lf3_h1 = 0.0;      ///< [m/s³]
  double lg1_lf2_h1 = 0.0;  ///< [m/s³ per unit u_P]
  double lg2_lf2_h1 = 0.0;  ///< [m/s³ per unit u_N]
  double lf_h2 = 0.0;       ///< [Pa/s]
  double lg1_h2 = 0.0;      ///< [Pa/s per unit u_P]
  double lg2_h2 = 0.0;      ///< 0: u_N does not act on p_P
  /// det G = lg1_lf2_h1 · lg2_h2 − lg2_lf2_h1 · lg1_h2.
  double determinant() const noexcept { return lg1_lf2_h1 * lg2_h2 - lg2_lf2_h1 * lg1_h2; }
};
PneumaticLieDerivatives pneumatic_lie_derivatives(const ElectropneumaticParameters& p, const FlowPolynomialModel& flow,
                                                  const ElectropneumaticState& x, double sign_p,
                                                  double sign_n) noexcept;

}  // namespace smc::models
