#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "smc/models/electropneumatic/dynamics.hpp"
#include "smc/models/electropneumatic/flow_polynomial.hpp"
#include "smc/models/electropneumatic/iso6358_valve.hpp"
#include "smc/models/electropneumatic/parameters.hpp"

namespace smc::models {

namespace {

[[noreturn]] void fail_field(const std::string& prefix, const char* field, const char* why, double value) {
  std::ostringstream os;
  os << prefix << "." << field << ": " << why << " (got " << value << ")";
  throw std::invalid_argument(os.str());
}

void require_positive(const std::string& prefix, const char* field, double v) {
  if (!std::isfinite(v) || !(v > 0.0)) fail_field(prefix, field, "must be finite and positive", v);
}

void require_non_negative(const std::string& prefix, const char* field, double v) {
  if (!std::isfinite(v) || v < 0.0) fail_field(prefix, field, "must be finite and non-negative", v);
}

}  // namespace

// ------------------------------------------------------------------ parameters

void Iso6358ValveParameters::validate(const char* name) const {
  const std::string prefix = name != nullptr ? name : "Iso6358ValveParameters";
  require_positive(prefix, "sonic_conductance", sonic_conductance);
  if (!std::isfinite(critical_pressure_ratio) || !(critical_pressure_ratio > 0.0) || !(critical_pressure_ratio < 1.0)) {
    fail_field(prefix, "critical_pressure_ratio", "must lie in (0, 1)", critical_pressure_ratio);
  }
  require_non_negative(prefix, "leakage_conductance", leakage_conductance);
  require_positive(prefix, "opening_exponent", opening_exponent);
  require_positive(prefix, "reference_density", reference_density);
  require_positive(prefix, "reference_temperature", reference_temperature);
}

ElectropneumaticParameters ElectropneumaticParameters::named(const std::string& set) {
  ElectropneumaticParameters p;
  if (set.empty() || set == "seed-004") return p;
  if (set == "seed-004-nonlinear-opening") {
    p.valve.opening_exponent = electropneumatic_table2::kNonlinearOpeningExponent;
    return p;
  }
  throw std::invalid_argument("parameter set '" + set +
                              "': expected \"seed-004\" or \"seed-004-nonlinear-opening\"");
}

void ElectropneumaticParameters::validate() const {
  const std::string prefix = "ElectropneumaticParameters";
  require_positive(prefix, "mass", mass);
  require_positive(prefix, "area_p", area_p);
  require_positive(prefix, "area_n", area_n);
  require_positive(prefix, "dead_volume_p", dead_volume_p);
  require_positive(prefix, "dead_volume_n", dead_volume_n);
  require_positive(prefix, "stroke", stroke);
  if (!std::isfinite(polytropic_index) || polytropic_index < 1.0) {
    fail_field(prefix, "polytropic_index", "must be finite and ≥ 1 (1: isothermal, 1.4: adiabatic)", polytropic_index);
  }
  require_positive(prefix, "gas_constant", gas_constant);
  require_positive(prefix, "temperature", temperature);
  require_positive(prefix, "exhaust_pressure", exhaust_pressure);
  if (!std::isfinite(supply_pressure) || !(supply_pressure > exhaust_pressure)) {
    fail_field(prefix, "supply_pressure", "must be finite and above exhaust_pressure", supply_pressure);
  }
  require_non_negative(prefix, "atmospheric_pressure", atmospheric_pressure);
  require_non_negative(prefix, "coulomb_friction", coulomb_friction);
  if (!std::isfinite(static_friction) || static_friction < coulomb_friction) {
    fail_field(prefix, "static_friction", "must be finite and ≥ coulomb_friction", static_friction);
  }
  require_positive(prefix, "stribeck_velocity", stribeck_velocity);
  require_non_negative(prefix, "viscous_friction", viscous_friction);
  require_positive(prefix, "friction_velocity_band", friction_velocity_band);
  valve.validate("ElectropneumaticParameters.valve");
}

double ElectropneumaticParameters::volume_p(double y) const noexcept {
  return dead_volume_p + area_p * (0.5 * stroke + y);
}
double ElectropneumaticParameters::volume_n(double y) const noexcept {
  return dead_volume_n + area_n * (0.5 * stroke - y);
}
double ElectropneumaticParameters::external_force() const noexcept {
  return (area_p - area_n) * atmospheric_pressure;
}

// ------------------------------------------------------------------ ISO 6358 valve

double iso6358_mass_flow(double c, double p_up, double p_down, double b, double t, double rho0,
                         double t0) noexcept {
  if (!(p_up > 0.0) || !(p_down < p_up) || !(c > 0.0)) return 0.0;
  const double ratio = std::max(p_down, 0.0) / p_up;
  const double choked = c * rho0 * p_up * std::sqrt(t0 / t);
  if (ratio <= b) return choked;
  const double z = (ratio - b) / (1.0 - b);
  return choked * std::sqrt(std::max(0.0, 1.0 - z * z));
}

double iso6358_edge_mass_flow(const ElectropneumaticParameters& p, double c, double pa, double pb) noexcept {
  const Iso6358ValveParameters& v = p.valve;
  return iso6358_mass_flow(c, pa, pb, v.critical_pressure_ratio, p.temperature, v.reference_density,
                           v.reference_temperature) -
         iso6358_mass_flow(c, pb, pa, v.critical_pressure_ratio, p.temperature, v.reference_density,
                           v.reference_temperature);
}

ServoDistributorConductances servo_distributor_conductances(const Iso6358ValveParameters& valve,
                                                            double opening) noexcept {
  const double u = std::isnan(opening) ? 0.0 : std::clamp(opening, -1.0, 1.0);
  const double metered = u == 0.0 ? 0.0 : valve.sonic_conductance * std::pow(std::abs(u), valve.opening_exponent);
  ServoDistributorConductances c;
  c.supply = valve.leakage_conductance + (u > 0.0 ? metered : 0.0);
  c.exhaust = valve.leakage_conductance + (u < 0.0 ? metered : 0.0);
  return c;
}

double servo_distributor_mass_flow(const ElectropneumaticParameters& p, double opening, double pc) noexcept {
  const ServoDistributorConductances c = servo_distributor_conductances(p.valve, opening);
  return iso6358_edge_mass_flow(p, c.supply, p.supply_pressure, pc) -
         iso6358_edge_mass_flow(p, c.exhaust, pc, p.exhaust_pressure);
}

// ------------------------------------------------------------------ dynamics (36)-(40)

double electropneumatic_friction_level(const ElectropneumaticParameters& p, double v) noexcept {
  return p.coulomb_friction + (p.static_friction - p.coulomb_friction) * std::exp(-std::abs(v) / p.stribeck_velocity);
}

double electropneumatic_dry_friction(const ElectropneumaticParameters& p, double v) noexcept {
  if (v == 0.0 || std::isnan(v)) return 0.0;
  const double level = electropneumatic_friction_level(p, v);
  return v > 0.0 ? level : -level;
}

double electropneumatic_applied_force(const ElectropneumaticParameters& p, const ElectropneumaticState& x) noexcept {
  return p.area_p * x.pressure_p - p.area_n * x.pressure_n - p.viscous_friction * x.velocity - p.external_force();
}

ElectropneumaticState electropneumatic_derivative(const ElectropneumaticParameters& p, const ElectropneumaticState& x,
                                                  double q_p, double q_n, double friction) noexcept {
  const double rt = p.gas_constant * p.temperature;
  const double krt = p.polytropic_index * rt;
  ElectropneumaticState d;
  d.position = x.velocity;
  d.velocity = (electropneumatic_applied_force(p, x) - friction) / p.mass;
  d.pressure_p = krt / p.volume_p(x.position) * (q_p - p.area_p / rt * x.pressure_p * x.velocity);
  d.pressure_n = krt / p.volume_n(x.position) * (q_n + p.area_n / rt * x.pressure_n * x.velocity);
  return d;
}

ElectropneumaticState electropneumatic_equilibrium(const ElectropneumaticParameters& p, double position,
                                                   double pressure_p) {
  if (!std::isfinite(position) || std::abs(position) > 0.5 * p.stroke) {
    fail_field("electropneumatic_equilibrium", "position", "must lie within ±stroke/2", position);
  }
  if (!std::isfinite(pressure_p) || !(pressure_p > 0.0)) {
    fail_field("electropneumatic_equilibrium", "pressure_p", "must be finite and positive [Pa abs]", pressure_p);
  }
  ElectropneumaticState x;
  x.position = position;
  x.pressure_p = pressure_p;
  x.pressure_n = (p.area_p * pressure_p - p.external_force()) / p.area_n;
  return x;
}

// ------------------------------------------------------------------ control-model flow map (41)

double evaluate_flow_polynomial(const std::array<double, 6>& c, double xi) noexcept {
  double r = c[5];
  for (std::size_t i = 5; i-- > 0;) r = r * xi + c[i];
  return r;
}

double FlowPolynomialModel::normalised_pressure(double pressure) const noexcept {
  return (pressure - pressure_center) / pressure_half_range;
}
double FlowPolynomialModel::phi_at(double pressure) const noexcept {
  return evaluate_flow_polynomial(phi, normalised_pressure(pressure));
}
double FlowPolynomialModel::psi_at(double pressure, double opening_sign) const noexcept {
  return evaluate_flow_polynomial(opening_sign >= 0.0 ? psi_fill : psi_exhaust, normalised_pressure(pressure));
}
double FlowPolynomialModel::mass_flow(double opening, double pressure) const noexcept {
  return phi_at(pressure) + psi_at(pressure, opening) * opening;
}

}  // namespace smc::models
