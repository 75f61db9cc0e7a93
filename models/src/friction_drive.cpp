#include <cmath>
#include <sstream>
#include <stdexcept>

#include "smc/models/friction_drive/disturbance_regime.hpp"
#include "smc/models/friction_drive/dynamics.hpp"
#include "smc/models/friction_drive/parameters.hpp"

namespace smc::models {

FrictionDriveParameters FrictionDriveParameters::named(const std::string& set) {
  FrictionDriveParameters p;
  if (set == "seed-002" || set.empty()) return p;
  if (set == "seed-002-printed-damping") {
    p.contact_damping = friction_drive_section6::kPrintedContactDamping;
    return p;
  }
  throw std::invalid_argument("parameter set '" + set +
                              "': expected \"seed-002\" or \"seed-002-printed-damping\"");
}

void FrictionDriveParameters::validate() const {
  const auto fail = [](const char* field, const char* why, double value) {
    std::ostringstream os;
    os << "FrictionDriveParameters." << field << ": " << why << " (got " << value << ")";
    throw std::invalid_argument(os.str());
  };
  const auto positive = [&](const char* field, double value) {
    if (!std::isfinite(value) || !(value > 0.0)) fail(field, "must be finite and positive", value);
  };
  positive("master_inertia", master_inertia);
  positive("slave_inertia", slave_inertia);
  positive("master_radius", master_radius);
  positive("slave_radius", slave_radius);
  positive("coulomb_level", coulomb_level);
  if (!std::isfinite(static_level) || static_level < coulomb_level) {
    fail("static_level", "must be finite and at least coulomb_level (F_S >= F_C)", static_level);
  }
  positive("stribeck_velocity", stribeck_velocity);
  positive("contact_stiffness", contact_stiffness);
  if (!std::isfinite(contact_damping) || contact_damping < 0.0) {
    fail("contact_damping", "must be finite and non-negative (sigma1 >= 0, in s)", contact_damping);
  }
}

friction::LuGreParameters FrictionDriveParameters::lugre() const noexcept {
  friction::LuGreParameters l;
  l.coulomb_level = coulomb_level;
  l.static_level = static_level;
  l.stribeck_velocity = stribeck_velocity;
  l.bristle_stiffness = contact_stiffness;
  l.bristle_damping = contact_damping * contact_stiffness;
  l.viscous_coefficient = 0.0;
  return l;
}

double FrictionDriveParameters::effective_contact_mass() const noexcept {
  return 1.0 / (slave_radius * slave_radius / slave_inertia +
                master_radius * master_radius / master_inertia);
}

double FrictionDriveParameters::contact_frequency() const noexcept {
  return std::sqrt(contact_stiffness / effective_contact_mass());
}

double FrictionDriveParameters::critical_contact_damping() const noexcept {
  return 2.0 * std::sqrt(effective_contact_mass() / contact_stiffness);
}

double friction_drive_sliding_velocity(const FrictionDriveParameters& p, double slave_speed,
                                       double master_speed) noexcept {
  return p.slave_radius * slave_speed - p.master_radius * master_speed;
}

// Eqs. (3)-(6): ż = σ0 (ṽ − |ṽ| z / g(ṽ)) is σ0 times the LuGre deflection rate at deflection z/σ0.
FrictionDriveContact friction_drive_contact(const FrictionDriveParameters& p, double z,
                                            double sliding_velocity) noexcept {
  const friction::LuGreParameters l = p.lugre();
  FrictionDriveContact c;
  c.z_rate = p.contact_stiffness * friction::lugre_deflection_rate(z / p.contact_stiffness, sliding_velocity, l);
  c.force = z + p.contact_damping * c.z_rate;
  return c;
}

// Eqs. (1)-(2) with the spec's signs: I ω̇ = −r F + τ, J ω̇1 = ρ F + u.
void friction_drive_derivative(const FrictionDriveParameters& p, const double x[3], double torque,
                               double disturbance, double dxdt[3]) noexcept {
  const FrictionDriveContact c =
      friction_drive_contact(p, x[2], friction_drive_sliding_velocity(p, x[0], x[1]));
  dxdt[0] = (-p.slave_radius * c.force + disturbance) / p.slave_inertia;
  dxdt[1] = (p.master_radius * c.force + torque) / p.master_inertia;
  dxdt[2] = c.z_rate;
}

void friction_drive_kinematic_derivative(const FrictionDriveParameters& p, const double x[2],
                                         double master_speed, double disturbance,
                                         double dxdt[2]) noexcept {
  const FrictionDriveContact c =
      friction_drive_contact(p, x[1], friction_drive_sliding_velocity(p, x[0], master_speed));
  dxdt[0] = (-p.slave_radius * c.force + disturbance) / p.slave_inertia;
  dxdt[1] = c.z_rate;
}

const char* to_string(FrictionDriveRegime regime) noexcept {
  switch (regime) {
    case FrictionDriveRegime::recovering: return "recovering";
    case FrictionDriveRegime::bistable: return "bistable";
    case FrictionDriveRegime::no_equilibrium: return "no_equilibrium";
  }
  return "unknown";
}

FrictionDriveRegime friction_drive_regime(const FrictionDriveParameters& p, double disturbance) noexcept {
  const double load = std::abs(disturbance);
  if (!(load < p.slave_radius * p.static_level)) return FrictionDriveRegime::no_equilibrium;
  if (load < p.slave_radius * p.coulomb_level) return FrictionDriveRegime::recovering;
  return FrictionDriveRegime::bistable;
}

}  // namespace smc::models
