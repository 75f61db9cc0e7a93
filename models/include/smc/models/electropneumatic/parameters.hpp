#pragma once
// Parameters of the electropneumatic actuator of seed 004: Ayadi, Hamiche, Djennoune,
// "Adaptive sliding mode control with moving surface: experimental validation for
// electropneumatic system", Mech. Syst. Signal Process. 109 (2018) 27-44, Table 2 and the text,
// with the reconstructions of ../shared/spec/seed-004-electropneumatic.md.
//
// A double-acting cylinder (piston areas S_P, S_N, stroke l, dead volumes V_DP, V_DN) moves a
// mass M; each chamber is fed by its own three-way servo-distributor (supply P_S / exhaust)
// whose static characteristic is a standard ISO 6358 restriction. SI units; pressures are
// absolute [Pa]; y = 0 is mid-stroke, |y| ≤ l/2.
//
// **Assumed** values (the paper gives none; workable per the spec, docs/models/electropneumatic.md):
//   k = 1.2 (polytropic index), T_s = 293 K, P_S = 7 bar abs (supply);
//   F_S = 25 N, F_C = 18 N, c_s = 0.01 m/s, b_v = 40 N s/m (friction (38) and viscous term);
//   valve: C_max = 1e-8 m³/(s Pa), b = 0.3, leakage 1e-10 m³/(s Pa) per edge, C ∝ |u|;
//   Karnopp stick band Δv = 1e-4 m/s (simulation only).
#include <string>

namespace smc::models {

namespace electropneumatic_table2 {
inline constexpr double kMass = 17.0;                ///< M [kg]
inline constexpr double kAreaP = 7.2727e-4;          ///< S_P [m²] (as printed; πd²/4 = 8.042e-4 for d = 32 mm)
inline constexpr double kAreaN = 4.909e-4;           ///< S_N [m²] (the 32/20 mm annulus)
inline constexpr double kDeadVolumeP = 1e-5;         ///< V_DP [m³] (printed "m²")
inline constexpr double kDeadVolumeN = 1.2e-5;       ///< V_DN [m³] (printed "m²")
inline constexpr double kStroke = 0.5;               ///< l [m]
inline constexpr double kPolytropicIndex = 1.2;      ///< k [-] **assumed**
inline constexpr double kGasConstant = 287.0;        ///< r [J/(kg K)] (air)
inline constexpr double kTemperature = 293.0;        ///< T_s [K] **assumed**
inline constexpr double kSupplyPressure = 7e5;       ///< P_S [Pa abs] **assumed** (7 bar)
inline constexpr double kExhaustPressure = 1e5;      ///< exhaust [Pa abs] (1 bar)
inline constexpr double kAtmosphericPressure = 1e5;  ///< P_E [Pa abs] (1 bar)
inline constexpr double kStaticFriction = 25.0;      ///< F_S [N] **assumed**
inline constexpr double kCoulombFriction = 18.0;     ///< F_C [N] **assumed**
inline constexpr double kStribeckVelocity = 0.01;    ///< c_s [m/s] **assumed**
inline constexpr double kViscousFriction = 40.0;     ///< b_v [N s/m] **assumed**
inline constexpr double kFrictionVelocityBand = 1e-4;   ///< Karnopp Δv [m/s] **assumed** (simulation)
inline constexpr double kSonicConductance = 1e-8;       ///< C_max [m³/(s Pa)] **assumed**
inline constexpr double kCriticalPressureRatio = 0.3;   ///< b [-] **assumed**
inline constexpr double kLeakageConductance = 1e-10;    ///< per edge [m³/(s Pa)] **assumed**
inline constexpr double kOpeningExponent = 1.0;         ///< C ∝ |u|^e [-] **assumed**
inline constexpr double kNonlinearOpeningExponent = 1.3;  ///< the spec's robustness variant
inline constexpr double kReferenceDensity = 1.185;      ///< ρ0 [kg/m³] (ISO 6358 / ISO 8778)
inline constexpr double kReferenceTemperature = 293.15; ///< T0 [K] (ISO 6358 / ISO 8778)
}  // namespace electropneumatic_table2

/// Static characteristic of one three-way servo-distributor, as ISO 6358 restrictions.
/// The metering edge opened by the input u ∈ [−1, 1] has sonic conductance
/// C(u) = C_max |u|^e + C_leak, the closed edge C_leak.
struct Iso6358ValveParameters {
  double sonic_conductance = electropneumatic_table2::kSonicConductance;  ///< C_max > 0 [m³/(s Pa)] at |u| = 1
  double critical_pressure_ratio = electropneumatic_table2::kCriticalPressureRatio;  ///< b ∈ (0, 1) [-]
  double leakage_conductance = electropneumatic_table2::kLeakageConductance;  ///< C_leak ≥ 0 per edge [m³/(s Pa)]
  double opening_exponent = electropneumatic_table2::kOpeningExponent;        ///< e > 0 [-] (1: affine in u)
  double reference_density = electropneumatic_table2::kReferenceDensity;      ///< ρ0 > 0 [kg/m³]
  double reference_temperature = electropneumatic_table2::kReferenceTemperature;  ///< T0 > 0 [K]

  /// Throws std::invalid_argument "<name>.<field>: …" for a non-finite, non-positive C_max,
  /// ρ0, T0 or e, a b outside (0, 1) or a negative C_leak.
  void validate(const char* name = "Iso6358ValveParameters") const;
};

struct ElectropneumaticParameters {
  double mass = electropneumatic_table2::kMass;                  ///< M > 0 [kg]
  double area_p = electropneumatic_table2::kAreaP;               ///< S_P > 0 [m²]
  double area_n = electropneumatic_table2::kAreaN;               ///< S_N > 0 [m²]
  double dead_volume_p = electropneumatic_table2::kDeadVolumeP;  ///< V_DP > 0 [m³]
  double dead_volume_n = electropneumatic_table2::kDeadVolumeN;  ///< V_DN > 0 [m³]
  double stroke = electropneumatic_table2::kStroke;              ///< l > 0 [m], |y| ≤ l/2
  double polytropic_index = electropneumatic_table2::kPolytropicIndex;  ///< k ≥ 1 [-]
  double gas_constant = electropneumatic_table2::kGasConstant;          ///< r > 0 [J/(kg K)]
  double temperature = electropneumatic_table2::kTemperature;           ///< T_s > 0 [K]
  double supply_pressure = electropneumatic_table2::kSupplyPressure;    ///< P_S > exhaust [Pa abs]
  double exhaust_pressure = electropneumatic_table2::kExhaustPressure;  ///< > 0 [Pa abs]
  double atmospheric_pressure = electropneumatic_table2::kAtmosphericPressure;  ///< P_E ≥ 0 [Pa abs]
  double static_friction = electropneumatic_table2::kStaticFriction;    ///< F_S ≥ F_C [N]
  double coulomb_friction = electropneumatic_table2::kCoulombFriction;  ///< F_C ≥ 0 [N]
  double stribeck_velocity = electropneumatic_table2::kStribeckVelocity;  ///< c_s > 0 [m/s]
  double viscous_friction = electropneumatic_table2::kViscousFriction;    ///< b_v ≥ 0 [N s/m]
  double friction_velocity_band = electropneumatic_table2::kFrictionVelocityBand;  ///< Karnopp Δv > 0 [m/s]
  Iso6358ValveParameters valve;  ///< both servo-distributors (identical)

  /// "seed-004" (defaults) or "seed-004-nonlinear-opening" (valve.opening_exponent = 1.3, the
  /// spec's robustness variant). Throws std::invalid_argument listing the valid names.
  static ElectropneumaticParameters named(const std::string& set);
  /// Throws std::invalid_argument "ElectropneumaticParameters.<field>: …" (valve fields as
  /// "ElectropneumaticParameters.valve.<field>").
  void validate() const;
  /// V_P(y) = V_DP + S_P (l/2 + y) [m³] (paper (40)).
  double volume_p(double position) const noexcept;
  /// V_N(y) = V_DN + S_N (l/2 − y) [m³] (paper (40)).
  double volume_n(double position) const noexcept;
  /// F_ext = (S_P − S_N) P_E [N], the atmosphere on the rod side (paper (39)).
  double external_force() const noexcept;
};

}  // namespace smc::models
