#include "smc/verify/friction_drive_plant.hpp"

#include "smc/models/friction_drive/dynamics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace smc::verify {

namespace {

double* field(models::FrictionDriveParameters& p, const std::string& key) {
  if (key == "master_inertia") return &p.master_inertia;
  if (key == "slave_inertia") return &p.slave_inertia;
  if (key == "master_radius") return &p.master_radius;
  if (key == "slave_radius") return &p.slave_radius;
  if (key == "coulomb_level") return &p.coulomb_level;
  if (key == "static_level") return &p.static_level;
  if (key == "stribeck_velocity") return &p.stribeck_velocity;
  if (key == "contact_stiffness") return &p.contact_stiffness;
  if (key == "contact_damping") return &p.contact_damping;
  return nullptr;
}

}  // namespace

FrictionDrivePlantBase::FrictionDrivePlantBase(const models::FrictionDriveParameters& parameters)
    : base_(parameters), parameters_(parameters) {
  parameters_.validate();
}

std::vector<std::string> FrictionDrivePlantBase::override_keys() {
  return {"master_inertia",    "slave_inertia",     "master_radius",       "slave_radius",
          "coulomb_level",     "static_level",      "stribeck_velocity",   "contact_stiffness",
          "contact_damping",   "initial_slave_speed", "initial_master_speed", "initial_bristle_force"};
}

std::string FrictionDrivePlantBase::output_name(std::size_t index) const {
  static const char* names[] = {"slave_speed", "master_speed", "friction_force", "sliding_velocity"};
  return index < 4 ? names[index] : Plant::output_name(index);
}

void FrictionDrivePlantBase::configure(const std::string& parameter_set,
                                       const std::map<std::string, double>& overrides) {
  models::FrictionDriveParameters p = parameter_set.empty() ? base_ : models::FrictionDriveParameters::named(parameter_set);
  double slave = 0.0, master = 0.0, bristle = 0.0;
  for (const auto& [key, value] : overrides) {
    if (!std::isfinite(value)) throw std::invalid_argument("override '" + key + "': must be finite");
    if (double* f = field(p, key)) {
      *f = value;
    } else if (key == "initial_slave_speed") {
      slave = value;
    } else if (key == "initial_master_speed") {
      master = value;
    } else if (key == "initial_bristle_force") {
      bristle = value;
    } else {
      std::string known;
      for (const std::string& k : override_keys()) known += (known.empty() ? "" : ", ") + k;
      throw std::invalid_argument("override '" + key + "': unknown for the friction drive (known: " + known + ")");
    }
  }
  p.validate();
  if (std::abs(bristle) > p.static_level) {
    throw std::invalid_argument("override 'initial_bristle_force': |z(0)| must not exceed static_level (F_S)");
  }
  parameters_ = p;
  initial_slave_speed_ = slave;
  initial_master_speed_ = master;
  initial_bristle_force_ = bristle;
}

FrictionDrivePlant::FrictionDrivePlant(const models::FrictionDriveParameters& parameters)
    : FrictionDrivePlantBase(parameters) {}

std::string FrictionDrivePlant::state_name(std::size_t index) const {
  static const char* names[] = {"slave_speed", "master_speed", "bristle_force"};
  return index < 3 ? names[index] : Plant::state_name(index);
}

Eigen::VectorXd FrictionDrivePlant::initial_state() const {
  return Eigen::Vector3d(initial_slave_speed_, initial_master_speed_, initial_bristle_force_);
}

void FrictionDrivePlant::derivative(double, const Eigen::VectorXd& x, const Eigen::VectorXd& u, double d,
                                    const PastStates&, Eigen::Ref<Eigen::VectorXd> dxdt) const {
  const double state[3] = {x(0), x(1), x(2)};
  double rate[3];
  models::friction_drive_derivative(parameters_, state, u(0), d, rate);
  dxdt << rate[0], rate[1], rate[2];
}

void FrictionDrivePlant::output(double, const Eigen::VectorXd& x, const Eigen::VectorXd&, double,
                                const PastStates&, Eigen::Ref<Eigen::VectorXd> y) const {
  const double v = models::friction_drive_sliding_velocity(parameters_, x(0), x(1));
  y << x(0), x(1), models::friction_drive_contact(parameters_, x(2), v).force, v;
}

FrictionDriveKinematicPlant::FrictionDriveKinematicPlant(const models::FrictionDriveParameters& parameters)
    : FrictionDrivePlantBase(parameters) {}

std::string FrictionDriveKinematicPlant::state_name(std::size_t index) const {
  static const char* names[] = {"slave_speed", "bristle_force"};
  return index < 2 ? names[index] : Plant::state_name(index);
}

Eigen::VectorXd FrictionDriveKinematicPlant::initial_state() const {
  return Eigen::Vector2d(initial_slave_speed_, initial_bristle_force_);
}

void FrictionDriveKinematicPlant::derivative(double, const Eigen::VectorXd& x, const Eigen::VectorXd& u, double d,
                                             const PastStates&, Eigen::Ref<Eigen::VectorXd> dxdt) const {
  const double state[2] = {x(0), x(1)};
  double rate[2];
  models::friction_drive_kinematic_derivative(parameters_, state, u(0), d, rate);
  dxdt << rate[0], rate[1];
}

void FrictionDriveKinematicPlant::output(double, const Eigen::VectorXd& x, const Eigen::VectorXd& u, double,
                                         const PastStates&, Eigen::Ref<Eigen::VectorXd> y) const {
  const double v = models::friction_drive_sliding_velocity(parameters_, x(0), u(0));
  y << x(0), u(0), models::friction_drive_contact(parameters_, x(1), v).force, v;
}

double friction_drive_kinematic_lyapunov(const models::FrictionDriveParameters& p, double k, double slave_speed,
                                         double desired_speed, double bristle_force) {
  const double e = slave_speed - desired_speed;
  return 0.5 * p.slave_inertia * e * e +
         p.slave_radius / (2.0 * k * p.contact_stiffness) * bristle_force * bristle_force;
}

double friction_drive_master_slave_lyapunov(const models::FrictionDriveParameters& p, double slave_speed,
                                            double master_speed, double desired_speed, double bristle_force) {
  const double e = slave_speed - desired_speed;
  const double e1 = master_speed - p.slave_radius / p.master_radius * desired_speed;
  return 0.5 * p.slave_inertia * e * e + 0.5 * p.master_inertia * e1 * e1 +
         0.5 * bristle_force * bristle_force / p.contact_stiffness;
}

LyapunovCheck check_lyapunov_non_increasing(const std::vector<double>& time, const std::vector<double>& values) {
  if (values.empty() || time.size() != values.size()) {
    throw std::invalid_argument("check_lyapunov_non_increasing: time and values must be non-empty and of equal size");
  }
  LyapunovCheck c;
  c.initial = values.front();
  c.final = values.back();
  const double scale = std::max(std::abs(c.initial), 1e-300);
  double running_min = values.front();
  for (std::size_t k = 1; k < values.size(); ++k) {
    const double rise = (values[k] - running_min) / scale;
    if (!std::isfinite(values[k])) {
      c.largest_rise = std::numeric_limits<double>::infinity();
      c.rise_time = time[k];
      return c;
    }
    if (rise > c.largest_rise) {
      c.largest_rise = rise;
      c.rise_time = time[k];
    }
    running_min = std::min(running_min, values[k]);
  }
  return c;
}

}  // namespace smc::verify
