// EHA plant adapters (eha_plants.hpp).
#include "smc/verify/eha_plants.hpp"

#include <cmath>
#include <stdexcept>

namespace smc::verify {
namespace {

std::string join(const std::vector<std::string>& keys) {
  std::string s;
  for (const auto& k : keys) s += (s.empty() ? "" : ", ") + k;
  return s;
}

}  // namespace

EhaPlantBase::EhaPlantBase(const models::EhaParameters& parameters) : base_(parameters), parameters_(parameters) {
  parameters_.validate();
}

std::string EhaPlantBase::output_name(std::size_t index) const {
  static const char* names[] = {"position", "velocity", "acceleration"};
  return index < 3 ? names[index] : Plant::output_name(index);
}

std::vector<std::string> EhaPlantBase::override_keys() {
  return {"mass", "piston_area", "pump_displacement", "bulk_modulus", "leakage_coefficient",
          "initial_volume", "a1", "a2", "a3", "initial_position"};
}

void EhaPlantBase::configure(const std::string& parameter_set, const std::map<std::string, double>& overrides) {
  if (!parameter_set.empty() && parameter_set != "seed-001") {
    throw std::invalid_argument("EHA plant: unknown parameter set '" + parameter_set +
                                "' (expected \"\" or \"seed-001\")");
  }
  models::EhaParameters p = base_;
  double x0 = 0.0;
  for (const auto& [key, value] : overrides) {
    if (!std::isfinite(value)) throw std::invalid_argument("EHA plant override " + key + ": must be finite");
    if (key == "mass") p.mass = value;
    else if (key == "piston_area") p.piston_area = value;
    else if (key == "pump_displacement") p.pump_displacement = value;
    else if (key == "bulk_modulus") p.bulk_modulus = value;
    else if (key == "leakage_coefficient") p.leakage_coefficient = value;
    else if (key == "initial_volume") p.initial_volume = value;
    else if (key == "a1") p.friction.quadratic_coefficient = value;
    else if (key == "a2") p.friction.linear_coefficient = value;
    else if (key == "a3") p.friction.coulomb_level = value;
    else if (key == "initial_position") x0 = value;
    else {
      throw std::invalid_argument("EHA plant: unknown override '" + key + "' (known: " + join(override_keys()) + ")");
    }
  }
  p.validate();
  parameters_ = p;
  initial_position_ = x0;
  rebuild();
}

// ------------------------------------------------------------------ P1

EhaP1Plant::EhaP1Plant(const models::EhaParameters& parameters) : EhaPlantBase(parameters) { rebuild(); }

void EhaP1Plant::rebuild() { model_ = std::make_unique<models::EhaContinuousModel>(parameters_); }

std::string EhaP1Plant::state_name(std::size_t index) const {
  static const char* names[] = {"position", "velocity", "acceleration"};
  return index < 3 ? names[index] : Plant::state_name(index);
}

void EhaP1Plant::reset() { sign_ = 0.0; }

Eigen::VectorXd EhaP1Plant::initial_state() const { return Eigen::Vector3d(initial_position_, 0.0, 0.0); }

void EhaP1Plant::derivative(double, const Eigen::VectorXd& x, const Eigen::VectorXd& u, double d,
                            const PastStates&, Eigen::Ref<Eigen::VectorXd> dxdt) const {
  // (11) with sign(x2) := the mode's sign, so the field is smooth until the located crossing
  // switches it; before the first located crossing (sign_ = 0) the live sign(x2), sign(0) = 0.
  const double sgn = sign_ != 0.0 ? sign_ : (x(1) > 0.0 ? 1.0 : (x(1) < 0.0 ? -1.0 : 0.0));
  const auto& p = parameters_;
  const double a1 = p.friction.quadratic_coefficient;
  const double a3 = p.friction.coulomb_level;
  const Eigen::Vector3d xs(x(0), x(1), x(2));
  dxdt = model_->linear_matrix() * xs + model_->input_vector() * u(0);
  dxdt(2) -= (2.0 * a1 * p.initial_volume * x(1) * x(2) + p.bulk_modulus * p.leakage_coefficient * (a1 * x(1) * x(1) + a3)) *
             sgn / (p.mass * p.initial_volume);
  dxdt(2) += d;
}

void EhaP1Plant::output(double, const Eigen::VectorXd& x, const Eigen::VectorXd&, double, const PastStates&,
                        Eigen::Ref<Eigen::VectorXd> y) const {
  y = x.head(3);
}

void EhaP1Plant::event_functions(double, const Eigen::VectorXd& x, const Eigen::VectorXd&, double, const PastStates&,
                                 Eigen::Ref<Eigen::VectorXd> values) const {
  values(0) = x(1);
}

void EhaP1Plant::on_event(const PlantEvent& event, Eigen::VectorXd&, const Eigen::VectorXd&, double) {
  sign_ = event.direction == CrossingDirection::rising ? 1.0 : -1.0;
}

// ------------------------------------------------------------------ P2

EhaP2Plant::EhaP2Plant(const models::EhaParameters& parameters) : EhaPlantBase(parameters) { rebuild(); }

void EhaP2Plant::rebuild() { model_ = std::make_unique<models::EhaStickSlipModel>(parameters_); }

std::string EhaP2Plant::state_name(std::size_t index) const {
  static const char* names[] = {"position", "velocity", "load_pressure"};
  return index < 3 ? names[index] : Plant::state_name(index);
}

void EhaP2Plant::reset() {
  mode_ = models::EhaMotionMode::stuck;
  sticks_ = 0;
}

Eigen::VectorXd EhaP2Plant::initial_state() const { return Eigen::Vector3d(initial_position_, 0.0, 0.0); }

void EhaP2Plant::derivative(double, const Eigen::VectorXd& x, const Eigen::VectorXd& u, double d, const PastStates&,
                            Eigen::Ref<Eigen::VectorXd> dxdt) const {
  const Eigen::Vector3d xs(x(0), x(1), x(2));
  dxdt = model_->derivative(xs, u(0), mode_);
  // d [m/s³] as a load-pressure rate (M/A) d: while sliding, d/dt v̇ gains exactly d, as in P1.
  dxdt(2) += parameters_.mass / parameters_.piston_area * d;
}

void EhaP2Plant::output(double, const Eigen::VectorXd& x, const Eigen::VectorXd&, double, const PastStates&,
                        Eigen::Ref<Eigen::VectorXd> y) const {
  const Eigen::Vector3d xs(x(0), x(1), x(2));
  y(0) = x(0);
  y(1) = mode_ == models::EhaMotionMode::stuck ? 0.0 : x(1);
  y(2) = model_->acceleration(xs, mode_);
}

void EhaP2Plant::event_functions(double, const Eigen::VectorXd& x, const Eigen::VectorXd&, double,
                                 const PastStates&, Eigen::Ref<Eigen::VectorXd> values) const {
  const Eigen::Vector3d xs(x(0), x(1), x(2));
  values(0) = model_->mode_exit_function(xs, mode_);
}

void EhaP2Plant::on_event(const PlantEvent& event, Eigen::VectorXd& x, const Eigen::VectorXd&, double) {
  if (event.direction != CrossingDirection::falling) return;  // only the exit (positive → negative) ends a mode
  const Eigen::Vector3d xs(x(0), x(1), x(2));
  const models::EhaMotionMode next = model_->mode_after_event(xs, mode_);
  const Eigen::Vector3d entered = model_->enter_mode(xs, next);
  x.head(3) = entered;
  if (next == models::EhaMotionMode::stuck && mode_ != models::EhaMotionMode::stuck) ++sticks_;
  mode_ = next;
}

}  // namespace smc::verify
