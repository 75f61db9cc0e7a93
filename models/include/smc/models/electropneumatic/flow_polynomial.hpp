#pragma once
// The control model's servo-distributor flow map (paper (41)), affine in the opening u:
//
//   q_m(u, p) = φ(p) + ψ(p, sign u) u,   ψ(p, +) = ψ_fill(p),  ψ(p, −) = ψ_exhaust(p)
//
// φ, ψ_fill, ψ_exhaust are degree-5 polynomials in the normalised pressure
// ξ = (p − pressure_center) / pressure_half_range, ascending coefficients
// c0 + c1 ξ + … + c5 ξ⁵, in kg/s (ψ: kg/s per unit opening). The paper fits them to static
// measurements (≤ 10 % error); here smc::synth::fit_flow_model fits them to the ISO 6358
// evaluation valve. The runtime controller carries the same coefficient layout: keep it.
// Source: paper (41); ../shared/spec/seed-004-electropneumatic.md.
#include <array>

namespace smc::models {

struct FlowPolynomialModel {
  double pressure_center = 4e5;      ///< p at ξ = 0 [Pa abs]
  double pressure_half_range = 3e5;  ///< p − center at ξ = 1 [Pa] (> 0)
  std::array<double, 6> phi{};          ///< φ(ξ) coefficients [kg/s]
  std::array<double, 6> psi_fill{};     ///< ψ(ξ, u ≥ 0) coefficients [kg/s per unit u]
  std::array<double, 6> psi_exhaust{};  ///< ψ(ξ, u < 0) coefficients [kg/s per unit u]

  /// ξ = (p − center)/half_range [-].
  double normalised_pressure(double pressure) const noexcept;
  /// φ(p) [kg/s].
  double phi_at(double pressure) const noexcept;
  /// ψ(p, sign): psi_fill for opening_sign ≥ 0, psi_exhaust otherwise [kg/s].
  double psi_at(double pressure, double opening_sign) const noexcept;
  /// φ(p) + ψ(p, sign u) u [kg/s].
  double mass_flow(double opening, double pressure) const noexcept;
};

/// c0 + c1 ξ + … + c5 ξ⁵ by Horner's rule.
double evaluate_flow_polynomial(const std::array<double, 6>& coefficients, double xi) noexcept;

}  // namespace smc::models
