#include "smc/verify/electropneumatic_plant.hpp"

#include "smc/models/electropneumatic/dynamics.hpp"
#include "smc/models/electropneumatic/iso6358_valve.hpp"

#include <cmath>
#include <stdexcept>

namespace smc::verify {

namespace {

double* field(models::ElectropneumaticParameters& p, const std::string& key) {
  if (key == "mass") return &p.mass;
  if (key == "area_p") return &p.area_p;
  if (key == "area_n") return &p.area_n;
  if (key == "dead_volume_p") return &p.dead_volume_p;
  if (key == "dead_volume_n") return &p.dead_volume_n;
  if (key == "polytropic_index") return &p.polytropic_index;
  if (key == "temperature") return &p.temperature;
  if (key == "supply_pressure") return &p.supply_pressure;
  if (key == "static_friction") return &p.static_friction;
  if (key == "coulomb_friction") return &p.coulomb_friction;
  if (key == "stribeck_velocity") return &p.stribeck_velocity;
  if (key == "viscous_friction") return &p.viscous_friction;
  if (key == "sonic_conductance") return &p.valve.sonic_conductance;
  if (key == "leakage_conductance") return &p.valve.leakage_conductance;
  if (key == "critical_pressure_ratio") return &p.valve.critical_pressure_ratio;
  if (key == "opening_exponent") return &p.valve.opening_exponent;
  return nullptr;
}

models::ElectropneumaticState state_of(const Eigen::VectorXd& x) {
  models::ElectropneumaticState s;
  s.position = x(0);
  s.velocity = x(1);
  s.pressure_p = x(2);
  s.pressure_n = x(3);
  return s;
}

}  // namespace

ElectropneumaticPlant::ElectropneumaticPlant(const models::ElectropneumaticParameters& parameters)
    : base_(parameters), parameters_(parameters) {
  parameters_.validate();
}

std::vector<std::string> ElectropneumaticPlant::override_keys() {
  return {"mass",           "area_p",           "area_n",           "dead_volume_p",
          "dead_volume_n",  "polytropic_index", "temperature",      "supply_pressure",
          "static_friction", "coulomb_friction", "stribeck_velocity", "viscous_friction",
          "sonic_conductance", "leakage_conductance", "critical_pressure_ratio", "opening_exponent",
          "initial_position", "initial_pressure_p", "initial_load_force"};
}

std::string ElectropneumaticPlant::state_name(std::size_t index) const {
  static const char* names[] = {"position", "velocity", "pressure_p", "pressure_n"};
  return index < 4 ? names[index] : Plant::state_name(index);
}

std::string ElectropneumaticPlant::output_name(std::size_t index) const { return state_name(index); }

void ElectropneumaticPlant::configure(const std::string& parameter_set,
                                      const std::map<std::string, double>& overrides) {
  models::ElectropneumaticParameters p =
      parameter_set.empty() ? base_ : models::ElectropneumaticParameters::named(parameter_set);
  double position = 0.0, pressure = 3e5, load = 0.0;
  for (const auto& [key, value] : overrides) {
    if (!std::isfinite(value)) throw std::invalid_argument("override '" + key + "': must be finite");
    if (key == "initial_position") {
      position = value;
    } else if (key == "initial_pressure_p") {
      pressure = value;
    } else if (key == "initial_load_force") {
      load = value;
    } else if (double* f = field(p, key)) {
      *f = value;
    } else {
      std::string known;
      for (const std::string& k : override_keys()) known += (known.empty() ? "" : ", ") + k;
      throw std::invalid_argument("unknown electropneumatic override '" + key + "' (known: " + known + ")");
    }
  }
  p.validate();
  if (!(std::abs(position) < 0.5 * p.stroke)) {
    throw std::invalid_argument("override 'initial_position': must lie strictly inside ±stroke/2");
  }
  if (!(pressure > p.exhaust_pressure && pressure < p.supply_pressure)) {
    throw std::invalid_argument("override 'initial_pressure_p': must lie between the exhaust and supply pressures");
  }
  parameters_ = p;
  initial_position_ = position;
  initial_pressure_p_ = pressure;
  initial_load_force_ = load;
}

void ElectropneumaticPlant::reset() {
  mode_ = Mode::stuck;
  sticks_ = 0;
}

Eigen::VectorXd ElectropneumaticPlant::initial_state() const {
  const models::ElectropneumaticState s =
      models::electropneumatic_equilibrium(parameters_, initial_position_, initial_pressure_p_);
  Eigen::VectorXd x(4);
  // p_N also balances the load force d(t0): S_P p_P − S_N p_N − F_ext + d = 0.
  x << s.position, s.velocity, s.pressure_p, s.pressure_n + initial_load_force_ / parameters_.area_n;
  return x;
}

double ElectropneumaticPlant::applied_force(const Eigen::VectorXd& x, double d) const {
  return models::electropneumatic_applied_force(parameters_, state_of(x)) + d;
}

void ElectropneumaticPlant::derivative(double, const Eigen::VectorXd& x, const Eigen::VectorXd& u, double d,
                                       const PastStates&, Eigen::Ref<Eigen::VectorXd> dxdt) const {
  const models::ElectropneumaticState s = state_of(x);
  const double qp = models::servo_distributor_mass_flow(parameters_, u(0), s.pressure_p);
  const double qn = models::servo_distributor_mass_flow(parameters_, u(1), s.pressure_n);
  double friction = 0.0;
  if (mode_ == Mode::stuck) {
    friction = applied_force(x, d) - d;  // cancels F_a (d included below): net force 0
  } else {
    const double direction = mode_ == Mode::sliding_positive ? 1.0 : -1.0;
    friction = models::electropneumatic_friction_level(parameters_, s.velocity) * direction - d;  // the model's F_f plus the disturbance as a negative friction
  }
  const models::ElectropneumaticState dx = models::electropneumatic_derivative(parameters_, s, qp, qn, friction);
  dxdt(0) = mode_ == Mode::stuck ? 0.0 : dx.position;
  dxdt(1) = mode_ == Mode::stuck ? 0.0 : dx.velocity;
  dxdt(2) = dx.pressure_p;
  dxdt(3) = dx.pressure_n;
}

void ElectropneumaticPlant::output(double, const Eigen::VectorXd& x, const Eigen::VectorXd&, double,
                                   const PastStates&, Eigen::Ref<Eigen::VectorXd> y) const {
  y = x.head(4);
  if (mode_ == Mode::stuck) y(1) = 0.0;
}

void ElectropneumaticPlant::event_functions(double, const Eigen::VectorXd& x, const Eigen::VectorXd&, double d,
                                            const PastStates&, Eigen::Ref<Eigen::VectorXd> values) const {
  switch (mode_) {
    case Mode::stuck:
      values(0) = parameters_.static_friction - std::abs(applied_force(x, d));
      break;
    case Mode::sliding_positive:
      values(0) = x(1);
      break;
    case Mode::sliding_negative:
      values(0) = -x(1);
      break;
  }
}

void ElectropneumaticPlant::on_event(const PlantEvent& event, Eigen::VectorXd& x, const Eigen::VectorXd&, double d) {
  if (event.direction != CrossingDirection::falling) return;
  const double fa = applied_force(x, d);
  if (mode_ != Mode::stuck && std::abs(fa) <= parameters_.static_friction) {
    mode_ = Mode::stuck;
    x(1) = 0.0;
    ++sticks_;
    return;
  }
  mode_ = fa >= 0.0 ? Mode::sliding_positive : Mode::sliding_negative;
  x(1) = 0.0;
}

}  // namespace smc::verify
