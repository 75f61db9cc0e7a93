#include "smc/verify/hydraulic_exciter_plant.hpp"

#include "smc/models/hydraulic_exciter/dynamics.hpp"

#include <cmath>
#include <optional>
#include <stdexcept>

namespace smc::verify {

namespace {

double* field(models::HydraulicExciterParameters& p, const std::string& key) {
  if (key == "mass") return &p.mass;
  if (key == "damping") return &p.damping;
  if (key == "area_1") return &p.area_1;
  if (key == "area_2") return &p.area_2;
  if (key == "volume_1") return &p.volume_1;
  if (key == "volume_2") return &p.volume_2;
  if (key == "bulk_modulus") return &p.bulk_modulus;
  if (key == "valve_gain") return &p.valve_gain;
  if (key == "supply_pressure") return &p.supply_pressure;
  if (key == "tank_pressure") return &p.tank_pressure;
  if (key == "valve_lag") return &p.valve_lag;
  if (key == "internal_leakage") return &p.internal_leakage;
  if (key == "external_leakage") return &p.external_leakage;
  return nullptr;
}

}  // namespace

HydraulicExciterPlant::HydraulicExciterPlant(const models::HydraulicExciterParameters& parameters)
    : base_(parameters), parameters_(parameters) {
  parameters_.validate();
  initial_force_ = parameters_.mass * parameters_.gravity;
}

std::vector<std::string> HydraulicExciterPlant::override_keys() {
  return {"mass",          "damping",         "area_1",        "area_2",           "volume_1",
          "volume_2",      "bulk_modulus",    "valve_gain",    "supply_pressure",  "tank_pressure",
          "valve_lag",     "internal_leakage", "external_leakage", "flow_law",     "initial_force",
          "initial_position"};
}

std::string HydraulicExciterPlant::state_name(std::size_t index) const {
  static const char* names[] = {"position", "velocity", "pressure_1", "pressure_2", "spool"};
  return index < 5 ? names[index] : Plant::state_name(index);
}

std::string HydraulicExciterPlant::output_name(std::size_t index) const {
  return index < 4 ? state_name(index) : Plant::output_name(index);
}

void HydraulicExciterPlant::configure(const std::string& parameter_set, const std::map<std::string, double>& overrides) {
  models::HydraulicExciterParameters p =
      parameter_set.empty() ? base_ : models::HydraulicExciterParameters::named(parameter_set);
  std::optional<double> force;
  double position = 0.0;
  for (const auto& [key, value] : overrides) {
    if (!std::isfinite(value)) throw std::invalid_argument("override '" + key + "': must be finite");
    if (double* f = field(p, key)) {
      *f = value;
    } else if (key == "flow_law") {
      if (value != 0.0 && value != 1.0) throw std::invalid_argument("override 'flow_law': expected 0 (paper_linear) or 1 (orifice)");
      p.flow_law = value == 0.0 ? models::ValveFlowLaw::paper_linear : models::ValveFlowLaw::orifice;
    } else if (key == "initial_force") {
      force = value;
    } else if (key == "initial_position") {
      position = value;
    } else {
      std::string known;
      for (const std::string& k : override_keys()) known += (known.empty() ? "" : ", ") + k;
      throw std::invalid_argument("override '" + key + "': unknown for the hydraulic exciter (known: " + known + ")");
    }
  }
  p.validate();
  if (!(p.chamber_volume_1(position) > 0.0) || !(p.chamber_volume_2(position) > 0.0)) {
    throw std::invalid_argument("override 'initial_position': a chamber volume is not positive there");
  }
  parameters_ = p;
  initial_force_ = force.value_or(p.mass * p.gravity);
  initial_position_ = position;
}

Eigen::VectorXd HydraulicExciterPlant::initial_state() const {
  const models::ExciterPreload pre = models::exciter_preload(parameters_, initial_force_);
  Eigen::VectorXd x(5);
  x << initial_position_, 0.0, pre.pressure_1, pre.pressure_2, 0.0;
  return x;
}

void HydraulicExciterPlant::derivative(double, const Eigen::VectorXd& x, const Eigen::VectorXd& u, double d,
                                       const PastStates&, Eigen::Ref<Eigen::VectorXd> dxdt) const {
  const models::ExciterState s{x(0), x(1), x(2), x(3), x(4)};
  const models::ExciterState r = models::exciter_derivative(parameters_, s, u(0), d);
  dxdt << r.position, r.velocity, r.pressure_1, r.pressure_2, r.spool;
}

void HydraulicExciterPlant::output(double, const Eigen::VectorXd& x, const Eigen::VectorXd&, double, const PastStates&,
                                   Eigen::Ref<Eigen::VectorXd> y) const {
  y << x(0), x(1), x(2), x(3);
}

}  // namespace smc::verify
