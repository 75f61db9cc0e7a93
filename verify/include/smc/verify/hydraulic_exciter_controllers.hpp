#pragma once
// The runtime ISMC + backstepping controller (runtime/ismc_backstepping.hpp) as a sampled
// controller for HydraulicExciterPlant, tracking a road profile (models/hydraulic_exciter/
// road_profile.hpp) that it evaluates itself (xr, ẋr, ẍr at the sample time).
// Recorded signals: xr, "s", the ideal force "u_ideal", the hydraulic force "force",
// "ee" = force − u_ideal, the differentiator's "u_dot" and the backward difference of u
// "u_dot_fd" (its reference), "saturated".
#include "smc/models/hydraulic_exciter/road_profile.hpp"
#include "smc/runtime/ismc_backstepping.hpp"
#include "smc/verify/sampled_controller.hpp"

namespace smc::verify {

class ExciterLoop : public SampledController {
 public:
  /// Throws std::invalid_argument with the runtime's status name if the gains are invalid.
  ExciterLoop(const runtime::IsmcBacksteppingGains& gains, models::RoadProfile profile);
  double sample_period() const override { return controller_.gains().ts; }
  std::size_t command_size() const override { return 1; }
  void reset() override;
  Eigen::VectorXd step(const Eigen::VectorXd& measurement, double reference, double t) override;
  std::vector<std::string> signal_names() const override;
  Eigen::VectorXd signals() const override;
  const runtime::IsmcBackstepping& controller() const { return controller_; }
  std::size_t saturated_samples() const { return saturated_samples_; }

 private:
  runtime::IsmcBackstepping controller_;
  models::RoadProfile profile_;
  double xr_ = 0.0, force_ = 0.0, previous_u_ = 0.0, u_dot_fd_ = 0.0;
  bool first_ = true;
  std::size_t saturated_samples_ = 0;
};

}  // namespace smc::verify
