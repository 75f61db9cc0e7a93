#pragma once
// The runtime friction-drive controller (runtime/friction_drive_control.hpp) as a sampled
// controller of the closed loop, for the plants of friction_drive_plant.hpp: it reads the
// slave and master speeds (outputs 0 and 1) and the reference ω_d(t) of the scenario.
// Recorded signals: e = ω − ω_d, e1, the integral η and `saturated` (1 if the command was
// clipped).
#include "smc/runtime/friction_drive_control.hpp"
#include "smc/verify/sampled_controller.hpp"

namespace smc::verify {

class FrictionDriveLoop : public SampledController {
 public:
  /// Throws std::invalid_argument with the runtime's status name if the gains are invalid.
  explicit FrictionDriveLoop(const runtime::FrictionDriveGains& gains);
  double sample_period() const override { return controller_.gains().ts; }
  std::size_t command_size() const override { return 1; }
  void reset() override { controller_.reset(); }
  Eigen::VectorXd step(const Eigen::VectorXd& measurement, double reference, double t) override;
  std::vector<std::string> signal_names() const override;
  Eigen::VectorXd signals() const override;
  const runtime::FrictionDriveControl& controller() const { return controller_; }

 private:
  runtime::FrictionDriveControl controller_;
};

}  // namespace smc::verify
