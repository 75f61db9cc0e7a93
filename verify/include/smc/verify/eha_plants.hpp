#pragma once
// Closed-loop plant adapters of the electrohydraulic actuator of seed 001 (Wang, Habibi,
// Burton, Sampson, ACC 2006) in the simulator's Plant interface (plant.hpp):
//
//   EhaP1Plant — the paper's continuous model (11) as written (models/eha/continuous_model.hpp),
//                states (x, ẋ, ẍ). sign(ẋ) is held as a discrete mode (+1/−1) switched at the
//                located zero crossing of ẋ (event e0 = ẋ), so that the integrator never
//                steps across the jump of ẋ3; (11) has no stick phase.
//   EhaP2Plant — the physical stick-slip model (models/eha/stick_slip_model.hpp), states
//                (x, v, P_L), modes stuck / sliding±, switched at the model's exit function
//                (event e0); v is set to exactly 0 when the mass sticks.
//
// Input u = pump speed [rad/s]. The scenario disturbance d(t) [m/s³] is the w3 of the
// paper's Case III: P1 ẋ3 += d; P2 Ṗ_L += (M/A) d, which adds exactly d to d/dt v̇ while
// sliding (and builds pressure against static friction while stuck).
// Outputs (what the SMC measures): position [m], velocity [m/s], acceleration [m/s²]; for
// P2 the acceleration is the mode's v̇ (0 while stuck).
//
// configure(parameter_set, overrides): parameter_set "" or "seed-001"; override keys
//   mass, piston_area, pump_displacement, bulk_modulus, leakage_coefficient,
//   initial_volume, a1, a2, a3        absolute values (SI) replacing Table 1's
//   initial_position [m]              the run starts at rest there (default 0)
// Unknown keys throw std::invalid_argument naming the key and listing the known ones.
#include "smc/models/eha/continuous_model.hpp"
#include "smc/models/eha/parameters.hpp"
#include "smc/models/eha/stick_slip_model.hpp"
#include "smc/verify/plant.hpp"

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace smc::verify {

/// Shared parameter handling of both adapters.
class EhaPlantBase : public Plant {
 public:
  std::size_t state_size() const override { return 3; }
  std::size_t input_size() const override { return 1; }
  std::size_t output_size() const override { return 3; }
  std::string output_name(std::size_t index) const override;
  void configure(const std::string& parameter_set, const std::map<std::string, double>& overrides) override;
  const models::EhaParameters& parameters() const { return parameters_; }
  double initial_position() const { return initial_position_; }
  /// The override keys configure() accepts.
  static std::vector<std::string> override_keys();

 protected:
  explicit EhaPlantBase(const models::EhaParameters& parameters);
  /// Called after the parameters changed.
  virtual void rebuild() = 0;
  models::EhaParameters base_;
  models::EhaParameters parameters_;
  double initial_position_ = 0.0;
};

class EhaP1Plant : public EhaPlantBase {
 public:
  explicit EhaP1Plant(const models::EhaParameters& parameters = models::EhaParameters{});
  std::string state_name(std::size_t index) const override;
  void reset() override;
  Eigen::VectorXd initial_state() const override;
  void derivative(double t, const Eigen::VectorXd& x, const Eigen::VectorXd& u, double d,
                  const PastStates& past, Eigen::Ref<Eigen::VectorXd> dxdt) const override;
  void output(double t, const Eigen::VectorXd& x, const Eigen::VectorXd& u, double d,
              const PastStates& past, Eigen::Ref<Eigen::VectorXd> y) const override;
  std::size_t event_count() const override { return 1; }
  void event_functions(double t, const Eigen::VectorXd& x, const Eigen::VectorXd& u, double d,
                       const PastStates& past, Eigen::Ref<Eigen::VectorXd> values) const override;
  void on_event(const PlantEvent& event, Eigen::VectorXd& x, const Eigen::VectorXd& u, double d) override;
  const models::EhaContinuousModel& model() const { return *model_; }
  /// sign(ẋ) currently used by the vector field (0 before the first motion).
  double velocity_sign() const { return sign_; }

 protected:
  void rebuild() override;

 private:
  std::unique_ptr<models::EhaContinuousModel> model_;
  double sign_ = 0.0;
};

class EhaP2Plant : public EhaPlantBase {
 public:
  explicit EhaP2Plant(const models::EhaParameters& parameters = models::EhaParameters{});
  std::string state_name(std::size_t index) const override;
  void reset() override;
  Eigen::VectorXd initial_state() const override;
  void derivative(double t, const Eigen::VectorXd& x, const Eigen::VectorXd& u, double d,
                  const PastStates& past, Eigen::Ref<Eigen::VectorXd> dxdt) const override;
  void output(double t, const Eigen::VectorXd& x, const Eigen::VectorXd& u, double d,
              const PastStates& past, Eigen::Ref<Eigen::VectorXd> y) const override;
  std::size_t event_count() const override { return 1; }
  void event_functions(double t, const Eigen::VectorXd& x, const Eigen::VectorXd& u, double d,
                       const PastStates& past, Eigen::Ref<Eigen::VectorXd> values) const override;
  void on_event(const PlantEvent& event, Eigen::VectorXd& x, const Eigen::VectorXd& u, double d) override;
  const models::EhaStickSlipModel& model() const { return *model_; }
  models::EhaMotionMode mode() const { return mode_; }
  /// Number of transitions into the stuck mode since reset() (stick-slip counter).
  std::size_t stick_count() const { return sticks_; }

 protected:
  void rebuild() override;

 private:
  std::unique_ptr<models::EhaStickSlipModel> model_;
  models::EhaMotionMode mode_ = models::EhaMotionMode::stuck;
  std::size_t sticks_ = 0;
};

}  // namespace smc::verify
