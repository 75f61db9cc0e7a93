#include "smc/verify/hydraulic_exciter_controllers.hpp"

#include <stdexcept>
#include <string>

namespace smc::verify {

ExciterLoop::ExciterLoop(const runtime::IsmcBacksteppingGains& gains, models::RoadProfile profile)
    : profile_(std::move(profile)) {
  const auto status = controller_.setup(gains);
  if (status != runtime::IsmcBacksteppingStatus::ok) {
    throw std::invalid_argument(std::string("ISMC/backstepping gains: ") + runtime::to_string(status));
  }
}

void ExciterLoop::reset() {
  controller_.reset();
  xr_ = force_ = previous_u_ = u_dot_fd_ = 0.0;
  first_ = true;
  saturated_samples_ = 0;
}

Eigen::VectorXd ExciterLoop::step(const Eigen::VectorXd& y, double, double t) {
  if (y.size() < 4) throw std::invalid_argument("ExciterLoop: expected z, zdot, P1, P2");
  const models::ProfileSample r = profile_.at(t);
  xr_ = r.position;
  Eigen::VectorXd u(1);
  u(0) = controller_.step({y(0), y(1), y(2), y(3)}, {r.position, r.velocity, r.acceleration});
  const auto& g = controller_.gains();
  force_ = y(2) * g.area_1 - y(3) * g.area_2;
  const double ideal = controller_.ideal_force();
  u_dot_fd_ = first_ ? 0.0 : (ideal - previous_u_) / g.ts;
  previous_u_ = ideal;
  first_ = false;
  if (controller_.saturated()) ++saturated_samples_;
  return u;
}

std::vector<std::string> ExciterLoop::signal_names() const {
  return {"xr", "s", "u_ideal", "force", "ee", "u_dot", "u_dot_fd", "saturated"};
}

Eigen::VectorXd ExciterLoop::signals() const {
  Eigen::VectorXd s(8);
  s << xr_, controller_.sliding_variable(), controller_.ideal_force(), force_, controller_.force_error(),
      controller_.ideal_force_rate(), u_dot_fd_, controller_.saturated() ? 1.0 : 0.0;
  return s;
}

}  // namespace smc::verify
