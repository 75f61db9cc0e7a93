#pragma once
// Parameters of the friction-driven master/slave system of seed 002: C. Canudas de Wit,
// "Control of friction-driven systems", Section 6 (digits partly lost in the extracted text;
// ../shared/spec/seed-002-friction-drive.md reconstructs them). Two wheels, the master
// (inertia J, radius ρ) and the slave (inertia I, radius r), pass power through a LuGre
// contact in the singularly perturbed form of the paper, eqs. (1)-(6):
//   ε ż = ṽ − (|ṽ| / g(ṽ)) z,   F = z + σ1 ż,   g(ṽ) = F_C + (F_S − F_C) e^{−(ṽ/v_s)²}
// with ε = 1/σ0: z is the bristle force [N] (σ0 times the deflection of
// models/friction/lugre.hpp) and σ1 is the rescaled damping [s] (σ1,orig / σ0).
//
// **Assumed** values (named below): J = 0.2 kg m² (value lost), σ0 = 1e5 N/m (printed value
// garbled), σ1 = 5e-3 s ≈ the critical contact damping 2 √(m_eff/σ0) with
// m_eff = (r²/I + ρ²/J)⁻¹, ω_d = 2 rad/s. The printed σ1 "0.797", read in seconds (an
// 80 kN·s/m damper), is kept as the stiff variant `seed-002-printed-damping`.
#include <string>

#include "smc/models/friction/lugre.hpp"

namespace smc::models {

namespace friction_drive_section6 {
inline constexpr double kMasterInertia = 0.2;      ///< J [kg m²] **assumed** (value lost)
inline constexpr double kSlaveInertia = 0.4;       ///< I [kg m²] (reconstructed)
inline constexpr double kMasterRadius = 0.3;       ///< ρ [m] (reconstructed)
inline constexpr double kSlaveRadius = 0.5;        ///< r [m] (F → τ/r = 2 N confirms)
inline constexpr double kCoulombLevel = 3.0;       ///< F_C [N]
inline constexpr double kStaticLevel = 4.0;        ///< F_S [N]
inline constexpr double kStribeckVelocity = 0.1;   ///< v_s [m/s]
inline constexpr double kContactStiffness = 1e5;   ///< σ0 = 1/ε [N/m] **assumed**
inline constexpr double kContactDamping = 5e-3;    ///< σ1 [s] **assumed** (≈ critical)
inline constexpr double kPrintedContactDamping = 0.797;  ///< σ1 [s] as printed (stiff variant)
inline constexpr double kDesiredSpeed = 2.0;       ///< ω_d [rad/s] **assumed**
}  // namespace friction_drive_section6

/// Physical parameters of the master/slave friction drive (defaults: Section 6 as above).
struct FrictionDriveParameters {
  double master_inertia = friction_drive_section6::kMasterInertia;  ///< J > 0 [kg m²]
  double slave_inertia = friction_drive_section6::kSlaveInertia;    ///< I > 0 [kg m²]
  double master_radius = friction_drive_section6::kMasterRadius;    ///< ρ > 0 [m]
  double slave_radius = friction_drive_section6::kSlaveRadius;      ///< r > 0 [m]
  double coulomb_level = friction_drive_section6::kCoulombLevel;    ///< F_C > 0 [N]
  double static_level = friction_drive_section6::kStaticLevel;      ///< F_S ≥ F_C [N]
  double stribeck_velocity = friction_drive_section6::kStribeckVelocity;  ///< v_s > 0 [m/s]
  double contact_stiffness = friction_drive_section6::kContactStiffness;  ///< σ0 > 0 [N/m]
  double contact_damping = friction_drive_section6::kContactDamping;      ///< σ1 ≥ 0 [s]

  /// "seed-002" (the defaults) or "seed-002-printed-damping" (σ1 = 0.797 s). Throws
  /// std::invalid_argument naming the set and the valid ones.
  static FrictionDriveParameters named(const std::string& set);

  /// Throws std::invalid_argument "FrictionDriveParameters.<field>: …" for a non-finite or
  /// non-positive inertia, radius, level, velocity or stiffness, F_S < F_C, or σ1 < 0.
  void validate() const;

  /// The same contact as models/friction/lugre.hpp parameters (deflection = z/σ0,
  /// bristle damping σ1 σ0, no viscous term).
  friction::LuGreParameters lugre() const noexcept;
  /// Effective contact mass m_eff = (r²/I + ρ²/J)⁻¹ [kg].
  double effective_contact_mass() const noexcept;
  /// Contact-mode frequency √(σ0 / m_eff) [rad/s] (≈ 390 rad/s for the defaults).
  double contact_frequency() const noexcept;
  /// The rescaled σ1 [s] of critical contact damping, 2 √(m_eff/σ0).
  double critical_contact_damping() const noexcept;
};

}  // namespace smc::models
