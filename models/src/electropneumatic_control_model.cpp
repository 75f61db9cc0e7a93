#include "smc/models/electropneumatic/control_model.hpp"

namespace smc::models {

PneumaticLinearisingCoordinates linearising_coordinates(const ElectropneumaticParameters& p,
                                                        const ElectropneumaticState& x) noexcept {
  PneumaticLinearisingCoordinates z;
  z.position = x.position;
  z.velocity = x.velocity;
  z.acceleration = electropneumatic_applied_force(p, x) / p.mass;
  z.pressure_p = x.pressure_p;
  return z;
}

ElectropneumaticState state_from_linearising_coordinates(const ElectropneumaticParameters& p,
                                                         const PneumaticLinearisingCoordinates& z) noexcept {
  ElectropneumaticState x;
  x.position = z.position;
  x.velocity = z.velocity;
  x.pressure_p = z.pressure_p;
  x.pressure_n = (p.area_p * z.pressure_p - p.viscous_friction * z.velocity - p.external_force() -
                  p.mass * z.acceleration) / p.area_n;
  return x;
}

PneumaticLieDerivatives pneumatic_lie_derivatives(const ElectropneumaticParameters& p, const FlowPolynomialModel& flow,
                                                  const ElectropneumaticState& x, double sign_p,
                                                  double sign_n) noexcept {
  const double k = p.polytropic_index, krt = k * p.gas_constant * p.temperature;
  const double vp = p.volume_p(x.position), vn = p.volume_n(x.position);
  const double a = electropneumatic_applied_force(p, x) / p.mass;
  const double drift_p = (krt * flow.phi_at(x.pressure_p) - k * p.area_p * x.pressure_p * x.velocity) / vp;
  const double drift_n = (krt * flow.phi_at(x.pressure_n) + k * p.area_n * x.pressure_n * x.velocity) / vn;
  const double psi_p = flow.psi_at(x.pressure_p, sign_p), psi_n = flow.psi_at(x.pressure_n, sign_n);
  PneumaticLieDerivatives l;
  l.lf3_h1 = (p.area_p * drift_p - p.area_n * drift_n - p.viscous_friction * a) / p.mass;
  l.lg1_lf2_h1 = p.area_p * krt * psi_p / (p.mass * vp);
  l.lg2_lf2_h1 = -p.area_n * krt * psi_n / (p.mass * vn);
  l.lf_h2 = drift_p;
  l.lg1_h2 = krt * psi_p / vp;
  l.lg2_h2 = 0.0;
  return l;
}

}  // namespace smc::models
