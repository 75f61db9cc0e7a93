#pragma once
// Closed-loop plant adapters of the friction drive of seed 002 (Canudas de Wit, "Control of
// friction-driven systems"; models/friction_drive/dynamics.hpp) in the simulator's Plant
// interface (plant.hpp). The LuGre bristle state is stiff: run these with
// IntegratorOptions::method = tr_bdf2 (the adapters have no events and no delays).
//
//   FrictionDrivePlant          full dynamics, states (ω, ω1, z), input master torque u [N m];
//   FrictionDriveKinematicPlant master speed ω1 [rad/s] is the input, states (ω, z).
// The scenario disturbance d(t) is the slave torque τ [N m]. Outputs of both: slave speed ω,
// master speed ω1 (the held input for the kinematic plant), friction force F [N], sliding
// velocity ṽ [m/s].
//
// configure(parameter_set, overrides): parameter_set "", "seed-002" or
// "seed-002-printed-damping"; override keys (SI, absolute values):
//   master_inertia, slave_inertia, master_radius, slave_radius, coulomb_level, static_level,
//   stribeck_velocity, contact_stiffness, contact_damping   replace the parameters;
//   initial_slave_speed, initial_master_speed [rad/s], initial_bristle_force [N]  the start
//   (default at rest, z = 0).
// Unknown keys throw std::invalid_argument naming the key and listing the known ones.
#include "smc/models/friction_drive/parameters.hpp"
#include "smc/verify/plant.hpp"

#include <map>
#include <string>
#include <vector>

namespace smc::verify {

/// Shared parameter handling of both adapters.
class FrictionDrivePlantBase : public Plant {
 public:
  std::size_t input_size() const override { return 1; }
  std::size_t output_size() const override { return 4; }
  std::string output_name(std::size_t index) const override;
  void configure(const std::string& parameter_set, const std::map<std::string, double>& overrides) override;
  const models::FrictionDriveParameters& parameters() const { return parameters_; }
  static std::vector<std::string> override_keys();

 protected:
  explicit FrictionDrivePlantBase(const models::FrictionDriveParameters& parameters);
  models::FrictionDriveParameters base_;
  models::FrictionDriveParameters parameters_;
  double initial_slave_speed_ = 0.0;
  double initial_master_speed_ = 0.0;
  double initial_bristle_force_ = 0.0;
};

class FrictionDrivePlant final : public FrictionDrivePlantBase {
 public:
  explicit FrictionDrivePlant(const models::FrictionDriveParameters& parameters = {});
  std::size_t state_size() const override { return 3; }
  std::string state_name(std::size_t index) const override;
  Eigen::VectorXd initial_state() const override;
  void derivative(double t, const Eigen::VectorXd& x, const Eigen::VectorXd& u, double d,
                  const PastStates& past, Eigen::Ref<Eigen::VectorXd> dxdt) const override;
  void output(double t, const Eigen::VectorXd& x, const Eigen::VectorXd& u, double d,
              const PastStates& past, Eigen::Ref<Eigen::VectorXd> y) const override;
};

class FrictionDriveKinematicPlant final : public FrictionDrivePlantBase {
 public:
  explicit FrictionDriveKinematicPlant(const models::FrictionDriveParameters& parameters = {});
  std::size_t state_size() const override { return 2; }
  std::string state_name(std::size_t index) const override;
  Eigen::VectorXd initial_state() const override;
  void derivative(double t, const Eigen::VectorXd& x, const Eigen::VectorXd& u, double d,
                  const PastStates& past, Eigen::Ref<Eigen::VectorXd> dxdt) const override;
  void output(double t, const Eigen::VectorXd& x, const Eigen::VectorXd& u, double d,
              const PastStates& past, Eigen::Ref<Eigen::VectorXd> y) const override;
};

/// Lyapunov function of Thm 1 (kinematic law, as corrected in the spec):
///   V = I e²/2 + (ε r / (2k)) z²,  e = ω − ω_d, ε = 1/σ0   [J].
double friction_drive_kinematic_lyapunov(const models::FrictionDriveParameters& p, double k, double slave_speed,
                                         double desired_speed, double bristle_force);
/// Lyapunov function of Thm 2 (master–slave P law):
///   V = I e²/2 + J e1²/2 + ε z²/2,  e1 = ω1 − (r/ρ) ω_d   [J].
double friction_drive_master_slave_lyapunov(const models::FrictionDriveParameters& p, double slave_speed,
                                            double master_speed, double desired_speed, double bristle_force);

/// Whether a sampled V(t) is non-increasing: the largest rise of V above its running
/// minimum, relative to V(0) (0 if it never rises).
struct LyapunovCheck {
  double initial = 0.0;        ///< V(t0)
  double final = 0.0;          ///< V at the end
  double largest_rise = 0.0;   ///< max over k of V_k − min_{j<k} V_j, relative to V(t0)
  double rise_time = 0.0;      ///< where it happened [s]
  bool holds(double tolerance) const { return largest_rise <= tolerance; }
};
LyapunovCheck check_lyapunov_non_increasing(const std::vector<double>& time, const std::vector<double>& values);

}  // namespace smc::verify
