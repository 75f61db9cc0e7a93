#pragma once
// The electropneumatic actuator of seed 004 (models/electropneumatic/) in the simulator's
// Plant interface: states (y, v, p_P, p_N), inputs the two servo-distributor openings
// (u_P, u_N) ∈ [−1, 1] through the ISO 6358 evaluation model, disturbance d(t) an external
// force on the load [N], outputs (y, v, p_P, p_N) — what the controller measures.
//
// Dry friction (38) with a stick phase, as a hybrid model with located events:
//   sliding± : M v̇ = F_a − F_f(v) with F_f = [F_C + (F_S − F_C) e^{−|v|/c_s}]·(±1),
//              F_a = S_P p_P − S_N p_N − b_v v − F_ext + d; event e = ±v (falling: v reached 0);
//              at v = 0 the mass sticks if |F_a| ≤ F_S, else it slides on in the direction of F_a;
//   stuck    : v = 0, ẏ = 0; event e = F_S − |F_a| (falling: breakaway in the direction of F_a).
// The pressures follow (40) in every mode.
//
// configure(parameter_set, overrides): parameter sets of ElectropneumaticParameters::named;
// override keys (SI): mass, area_p, area_n, dead_volume_p, dead_volume_n, polytropic_index,
// temperature, supply_pressure, static_friction, coulomb_friction, stribeck_velocity,
// viscous_friction, sonic_conductance, leakage_conductance, critical_pressure_ratio,
// opening_exponent; initial_position [m] and initial_pressure_p [Pa] (the run starts at rest,
// stuck, p_N balancing the forces; defaults y = 0, p_P = 3 bar), initial_load_force [N] (the
// disturbance at t0, included in that balance: the integrator only sees sign changes of the
// event functions, so a run must not start beyond breakaway; apply larger forces as steps).
#include "smc/models/electropneumatic/parameters.hpp"
#include "smc/verify/plant.hpp"

#include <map>
#include <string>
#include <vector>

namespace smc::verify {

class ElectropneumaticPlant final : public Plant {
 public:
  enum class Mode { stuck = 0, sliding_positive = 1, sliding_negative = 2 };

  explicit ElectropneumaticPlant(const models::ElectropneumaticParameters& parameters = {});
  std::size_t state_size() const override { return 4; }
  std::size_t input_size() const override { return 2; }
  std::size_t output_size() const override { return 4; }
  std::string state_name(std::size_t index) const override;
  std::string output_name(std::size_t index) const override;
  void configure(const std::string& parameter_set, const std::map<std::string, double>& overrides) override;
  void reset() override;
  Eigen::VectorXd initial_state() const override;
  void derivative(double t, const Eigen::VectorXd& x, const Eigen::VectorXd& u, double d, const PastStates& past,
                  Eigen::Ref<Eigen::VectorXd> dxdt) const override;
  void output(double t, const Eigen::VectorXd& x, const Eigen::VectorXd& u, double d, const PastStates& past,
              Eigen::Ref<Eigen::VectorXd> y) const override;
  std::size_t event_count() const override { return 1; }
  void event_functions(double t, const Eigen::VectorXd& x, const Eigen::VectorXd& u, double d,
                       const PastStates& past, Eigen::Ref<Eigen::VectorXd> values) const override;
  void on_event(const PlantEvent& event, Eigen::VectorXd& x, const Eigen::VectorXd& u, double d) override;

  const models::ElectropneumaticParameters& parameters() const { return parameters_; }
  Mode mode() const { return mode_; }
  std::size_t stick_count() const { return sticks_; }
  static std::vector<std::string> override_keys();

 private:
  double applied_force(const Eigen::VectorXd& x, double d) const;
  models::ElectropneumaticParameters base_;
  models::ElectropneumaticParameters parameters_;
  double initial_position_ = 0.0;
  double initial_pressure_p_ = 3e5;
  double initial_load_force_ = 0.0;
  Mode mode_ = Mode::stuck;
  std::size_t sticks_ = 0;
};

}  // namespace smc::verify
