#pragma once
// The hydraulic exciter of seed 003 (models/hydraulic_exciter/dynamics.hpp) in the
// simulator's Plant interface: states (z, ż, P1, P2, xv), input the valve command uh,
// disturbance d(t) an external force on the table [N], outputs (z, ż, P1, P2) — what the
// controller measures. Integrated by Dormand–Prince (the valve lag 0.5 ms and the hydraulic
// mode ≈ 224 rad/s are resolved by the 0.1 ms sample period).
//
// configure(parameter_set, overrides): parameter sets of HydraulicExciterParameters::named;
// override keys (SI): mass, damping, area_1, area_2, volume_1, volume_2, bulk_modulus,
// valve_gain, supply_pressure, tank_pressure, valve_lag, internal_leakage, external_leakage,
// flow_law (0 = paper_linear, 1 = orifice); initial_force [N] preloads the chambers
// (P1 + P2 = Ps, A1 P1 − A2 P2 = F, the spec's preload; default m g); initial_position [m].
#include "smc/models/hydraulic_exciter/parameters.hpp"
#include "smc/verify/plant.hpp"

#include <map>
#include <string>
#include <vector>

namespace smc::verify {

class HydraulicExciterPlant final : public Plant {
 public:
  explicit HydraulicExciterPlant(const models::HydraulicExciterParameters& parameters = {});
  std::size_t state_size() const override { return 5; }
  std::size_t input_size() const override { return 1; }
  std::size_t output_size() const override { return 4; }
  std::string state_name(std::size_t index) const override;
  std::string output_name(std::size_t index) const override;
  void configure(const std::string& parameter_set, const std::map<std::string, double>& overrides) override;
  Eigen::VectorXd initial_state() const override;
  void derivative(double t, const Eigen::VectorXd& x, const Eigen::VectorXd& u, double d, const PastStates& past,
                  Eigen::Ref<Eigen::VectorXd> dxdt) const override;
  void output(double t, const Eigen::VectorXd& x, const Eigen::VectorXd& u, double d, const PastStates& past,
              Eigen::Ref<Eigen::VectorXd> y) const override;
  const models::HydraulicExciterParameters& parameters() const { return parameters_; }
  static std::vector<std::string> override_keys();

 private:
  models::HydraulicExciterParameters base_;
  models::HydraulicExciterParameters parameters_;
  double initial_force_ = 0.0;
  double initial_position_ = 0.0;
};

}  // namespace smc::verify
