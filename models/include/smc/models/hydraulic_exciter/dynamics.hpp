#pragma once
// Dynamics of the hydraulic exciter of seed 003 (paper (1)-(9), corrections of the spec).
//   m z̈ = F_h − m g − c ż + d                 (1), F_h = P1 A1 − P2 A2 (2: "+" is a typo)
//   (V1/β) Ṗ1 = −A1 ż + Q1 − Q_L − Q_E1,  V1 = V01 + A1 z          (3)
//   (V2/β) Ṗ2 =  A2 ż − Q2 + Q_L − Q_E2,  V2 = V02 − A2 z
//   Q1 = k xv [sg(xv) Δ(Ps − P1) + sg(−xv) Δ(P1 − Pt)]                 (4)-(5)
//   Q2 = k xv [sg(xv) Δ(P2 − Pt) + sg(−xv) Δ(Ps − P2)],  sg(x) = 1 if x ≥ 0 else 0
//   Δ(p) = p (paper_linear, k = kv) or sign(p) √|p| (orifice, k = kv √(Ps/2))
//   Q_L = C_L (P1 − P2), Q_Ei = C_E Pi;   τv ẋv = −xv + uh               (6)
// Control model (8)-(9), states x1 = z, x2 = ż, x3 = F_h, valve lag neglected (xv = uh):
//   ẋ3 = −a3 x2 + a4 uh,  a3 = β (A1²/V1 + A2²/V2),  a4 = k β (H1 A1/V1 + H2 A2/V2) > 0,
// H1, H2 the bracketed pressure terms of Q1, Q2 for the sign of uh (so a4 depends on sign(uh)).
#include "smc/models/hydraulic_exciter/parameters.hpp"

namespace smc::models {

/// Evaluation state: z [m], ż [m/s], P1, P2 [Pa], xv [-].
struct ExciterState {
  double position = 0.0, velocity = 0.0, pressure_1 = 0.0, pressure_2 = 0.0, spool = 0.0;
};

/// ẋ of the evaluation model for valve input uh and external force d [N] on the table.
ExciterState exciter_derivative(const HydraulicExciterParameters& p, const ExciterState& x, double valve_input,
                                double disturbance) noexcept;

/// F_h = P1 A1 − P2 A2 [N].
double exciter_force(const HydraulicExciterParameters& p, double pressure_1, double pressure_2) noexcept;

/// a3 and a4(sign) of the control model at position z and pressures P1, P2 (spool_sign ≥ 0
/// selects the sg(xv) = 1 branch).
struct ExciterForceGains {
  double a3 = 0.0;  ///< [N/m]
  double a4 = 0.0;  ///< [N/s per unit uh]
};
ExciterForceGains exciter_force_gains(const HydraulicExciterParameters& p, double position, double pressure_1,
                                      double pressure_2, double spool_sign) noexcept;

/// Chamber pressures that carry force F with P1 + P2 = Ps (the spec's preload).
struct ExciterPreload {
  double pressure_1 = 0.0, pressure_2 = 0.0;
};
ExciterPreload exciter_preload(const HydraulicExciterParameters& p, double force) noexcept;

}  // namespace smc::models
