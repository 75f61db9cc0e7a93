#pragma once
// Parameters of the hydraulic road exciter of seed 003: Flayyih, Hamzah, Hassan, "Integral
// sliding mode control and nonstandard backstepping of a hydraulic exciter", Al-Qadisiyah J.
// Eng. Sci. 2020, Table 1, with the corrections of ../shared/spec/seed-003-hydraulic-exciter.md.
//
// A single-rod cylinder (areas A1, A2) lifts the 290 kg table against gravity; a servo valve
// with spool opening xv (first-order lag τv behind the input uh) meters the supply Ps into
// one chamber and the other to tank Pt. SI units; pressures absolute-gauge [Pa].
//
// **Assumed** or corrected values (named below):
//   V01 = V02 = 3.3e-4 m³  (A × 0.25 m): the printed 0.01311 m³ is A × 10 m of stroke
//                          (hydraulic natural frequency 5.7 Hz) — kept as the variant
//                          `seed-003-printed-volume`;
//   Pt = 0 Pa gauge;  τv = 0.5 ms valve lag (τv ≪ 1/k_e is required, the spec found 1 ms
//                          the limit at k_e = 200 s⁻¹);
//   kv = 1e-9 m³/(s·Pa) with the paper's linear-in-ΔP law: uh is then a normalised spool
//                          input (max |uh| ≈ 0.2 on the bump), |uh| ≤ 1; the orifice law
//                          uses kv_o = kv √(Ps/2) [m³/(s·√Pa)] (the same flow at ΔP = Ps/2);
//   leakage: internal C_L = 1e-13 m³/(s·Pa) across the piston, external C_E = 0
//                          (Table 1 gives none).
#include <string>

namespace smc::models {

namespace exciter_table1 {
inline constexpr double kMass = 290.0;               ///< m [kg]
inline constexpr double kDamping = 1000.0;           ///< c [N s/m]
inline constexpr double kValveGain = 1e-9;           ///< kv [m³/(s·Pa)] (linear law)
inline constexpr double kBulkModulus = 1.4e9;        ///< β [Pa]
inline constexpr double kArea = 0.001311;            ///< A1 = A2 [m²]
inline constexpr double kSupplyPressure = 10342502.0;  ///< Ps [Pa] (1500 psi)
inline constexpr double kPrintedVolume = 0.01311;    ///< V0 [m³] as printed (variant)
inline constexpr double kVolume = 3.3e-4;            ///< V0 [m³] **assumed** (A × 0.25 m)
inline constexpr double kTankPressure = 0.0;         ///< Pt [Pa] **assumed**
inline constexpr double kValveLag = 5e-4;            ///< τv [s] **assumed**
inline constexpr double kInternalLeakage = 1e-13;    ///< C_L [m³/(s·Pa)] **assumed**
inline constexpr double kGravity = 9.81;             ///< g [m/s²]
}  // namespace exciter_table1

/// Valve flow law: the paper's linear-in-ΔP form (4)-(5) or the physical orifice √ΔP.
enum class ValveFlowLaw { paper_linear = 0, orifice = 1 };
const char* to_string(ValveFlowLaw law) noexcept;

struct HydraulicExciterParameters {
  double mass = exciter_table1::kMass;                  ///< m > 0 [kg]
  double damping = exciter_table1::kDamping;            ///< c ≥ 0 [N s/m]
  double gravity = exciter_table1::kGravity;            ///< g ≥ 0 [m/s²]
  double area_1 = exciter_table1::kArea;                ///< A1 > 0 [m²] (cap side)
  double area_2 = exciter_table1::kArea;                ///< A2 > 0 [m²] (rod side)
  double volume_1 = exciter_table1::kVolume;            ///< V01 > 0 [m³] at z = 0
  double volume_2 = exciter_table1::kVolume;            ///< V02 > 0 [m³] at z = 0
  double bulk_modulus = exciter_table1::kBulkModulus;   ///< β > 0 [Pa]
  double valve_gain = exciter_table1::kValveGain;       ///< kv > 0 of the linear law [m³/(s·Pa)]
  ValveFlowLaw flow_law = ValveFlowLaw::paper_linear;
  double supply_pressure = exciter_table1::kSupplyPressure;  ///< Ps > Pt [Pa]
  double tank_pressure = exciter_table1::kTankPressure;      ///< Pt ≥ 0 [Pa]
  double valve_lag = exciter_table1::kValveLag;              ///< τv ≥ 0 [s] (0: xv = uh)
  double internal_leakage = exciter_table1::kInternalLeakage;  ///< C_L ≥ 0 [m³/(s·Pa)]
  double external_leakage = 0.0;                             ///< C_E ≥ 0 [m³/(s·Pa)]

  /// "seed-003" (defaults), "seed-003-printed-volume" (V0 = 0.01311 m³) or
  /// "seed-003-orifice" (orifice law). Throws std::invalid_argument listing the valid ones.
  static HydraulicExciterParameters named(const std::string& set);
  /// Throws std::invalid_argument "HydraulicExciterParameters.<field>: …".
  void validate() const;
  /// The orifice coefficient kv √(Ps/2) [m³/(s·√Pa)] (same flow as the linear law at Ps/2).
  double orifice_gain() const noexcept;
  /// Chamber volumes at position z [m]: V1 = V01 + A1 z, V2 = V02 − A2 z.
  double chamber_volume_1(double position) const noexcept;
  double chamber_volume_2(double position) const noexcept;
  /// Hydraulic natural frequency √(β (A1²/V1 + A2²/V2)/m) at z = 0 [rad/s].
  double hydraulic_frequency() const noexcept;
};

}  // namespace smc::models
