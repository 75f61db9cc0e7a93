#pragma once
// What a constant slave disturbance torque τ allows (seed 002, Section 5 and the spec's
// corrections of (42)). At an equilibrium with the slave on target the contact must carry
// F = τ/r with ṽ = 0 (stiction), i.e. a bristle force z = τ/r that LuGre can hold:
//   |τ| <  r F_C          a stick equilibrium exists and gross slip recovers (in slip the
//                         contact still delivers at least F_C > |τ|/r against τ);
//   r F_C ≤ |τ| < r F_S   bistable: the stick equilibrium exists (z = τ/r < F_S = g(0)),
//                         but once the contact slips grossly (|ṽ| ≫ v_s, g → F_C) the
//                         friction cannot overcome τ and the slip persists;
//   |τ| ≥ r F_S           no equilibrium: the contact cannot hold τ, the slave runs away.
#include "smc/models/friction_drive/parameters.hpp"

namespace smc::models {

enum class FrictionDriveRegime {
  recovering,      ///< |τ| < r F_C
  bistable,        ///< r F_C ≤ |τ| < r F_S
  no_equilibrium,  ///< |τ| ≥ r F_S
};
const char* to_string(FrictionDriveRegime regime) noexcept;

/// The regime of a constant disturbance torque τ [N m].
FrictionDriveRegime friction_drive_regime(const FrictionDriveParameters& p, double disturbance) noexcept;

}  // namespace smc::models
