#include "smc/verify/friction_drive_controllers.hpp"

#include <stdexcept>
#include <string>

namespace smc::verify {

FrictionDriveLoop::FrictionDriveLoop(const runtime::FrictionDriveGains& gains) {
  const runtime::FrictionDriveStatus status = controller_.setup(gains);
  if (status != runtime::FrictionDriveStatus::ok) {
    throw std::invalid_argument(std::string("friction-drive gains: ") + runtime::to_string(status));
  }
}

Eigen::VectorXd FrictionDriveLoop::step(const Eigen::VectorXd& measurement, double reference, double) {
  if (measurement.size() < 2) throw std::invalid_argument("FrictionDriveLoop: expected slave and master speeds");
  Eigen::VectorXd u(1);
  u(0) = controller_.step(measurement(0), measurement(1), reference);
  return u;
}

std::vector<std::string> FrictionDriveLoop::signal_names() const { return {"e", "e1", "eta", "saturated"}; }

Eigen::VectorXd FrictionDriveLoop::signals() const {
  Eigen::VectorXd s(4);
  s << controller_.speed_error(), controller_.master_error(), controller_.integral(),
      controller_.saturated() ? 1.0 : 0.0;
  return s;
}

}  // namespace smc::verify
