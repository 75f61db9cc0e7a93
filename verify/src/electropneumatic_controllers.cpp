#include "smc/verify/electropneumatic_controllers.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace smc::verify {

void PneumaticTarget::validate() const {
  const auto positive = [](double x) { return std::isfinite(x) && x > 0.0; };
  if (shape != Shape::sine && shape != Shape::square) throw std::invalid_argument("PneumaticTarget.shape: sine or square");
  if (!std::isfinite(amplitude) || amplitude < 0.0) {
    throw std::invalid_argument("PneumaticTarget.amplitude: expected a finite value ≥ 0 [m]");
  }
  if (!positive(frequency)) throw std::invalid_argument("PneumaticTarget.frequency: expected > 0 [Hz]");
  if (!std::isfinite(offset)) throw std::invalid_argument("PneumaticTarget.offset: expected a finite value [m]");
  if (!std::isfinite(fade_in) || fade_in < 0.0) throw std::invalid_argument("PneumaticTarget.fade_in: expected >= 0 [s]");
  if (!positive(pressure)) throw std::invalid_argument("PneumaticTarget.pressure: expected > 0 [Pa]");
  if (!positive(position_bandwidth)) {
    throw std::invalid_argument("PneumaticTarget.position_bandwidth: expected > 0 [rad/s]");
  }
  if (!positive(pressure_bandwidth)) {
    throw std::invalid_argument("PneumaticTarget.pressure_bandwidth: expected > 0 [rad/s]");
  }
}

double PneumaticTarget::position_at(double t) const {
  constexpr double kTwoPi = 6.283185307179586476925;
  const double phase = kTwoPi * frequency * t;
  const double a = fade_in > 0.0 && t < fade_in ? amplitude * std::max(t, 0.0) / fade_in : amplitude;
  if (shape == Shape::sine) return offset + a * std::sin(phase);
  return offset + (std::sin(phase) >= 0.0 ? a : -a);
}

PneumaticLoop::PneumaticLoop(const runtime::ElectropneumaticSmcGains& gains, const PneumaticTarget& target,
                             double initial_pressure_p, double pressure_noise, std::uint64_t seed)
    : target_(target), initial_pressure_p_(initial_pressure_p), pressure_noise_(pressure_noise), seed_(seed) {
  target_.validate();
  if (!std::isfinite(pressure_noise) || pressure_noise < 0.0) {
    throw std::invalid_argument("PneumaticLoop: pressure_noise must be finite and >= 0 [Pa]");
  }
  const auto status = controller_.setup(gains);
  if (status != runtime::ElectropneumaticSmcStatus::ok) {
    throw std::invalid_argument(std::string("electropneumatic SMC gains: ") + runtime::to_string(status));
  }
  if (!position_reference_.setup(4, target_.position_bandwidth, gains.ts) ||
      !pressure_reference_.setup(2, target_.pressure_bandwidth, gains.ts)) {
    throw std::invalid_argument("PneumaticLoop: reference filters rejected the bandwidths");
  }
  reset();
}

void PneumaticLoop::reset() {
  controller_.reset();
  position_reference_.reset(target_.offset);
  pressure_reference_.reset(initial_pressure_p_);
  yd_ = pd_ = runtime::ReferenceSample{};
  ey_ = ep_ = det_g_ = 0.0;
  min_det_g_ = std::numeric_limits<double>::infinity();
  u_ = runtime::PneumaticCommand{0.0, 0.0};
  saturated_samples_ = singular_samples_ = 0;
  rng_.seed(seed_);
}

Eigen::VectorXd PneumaticLoop::step(const Eigen::VectorXd& y, double, double t) {
  if (y.size() < 4) throw std::invalid_argument("PneumaticLoop: expected y, v, p_P, p_N");
  yd_ = position_reference_.step(target_.position_at(t));
  pd_ = pressure_reference_.step(target_.pressure);
  double noise_p = 0.0, noise_n = 0.0;
  if (pressure_noise_ > 0.0) {
    std::normal_distribution<double> normal(0.0, pressure_noise_);
    noise_p = normal(rng_);
    noise_n = normal(rng_);
  }
  const runtime::PneumaticMeasurement x{y(0), y(1), y(2) + noise_p, y(3) + noise_n};
  u_ = controller_.step(x, {yd_.value, yd_.rate, yd_.acceleration, yd_.jerk, pd_.value, pd_.rate});
  ey_ = y(0) - yd_.value;
  ep_ = y(2) - pd_.value;
  det_g_ = controller_.decoupling(x, u_.u_p, u_.u_n).determinant();
  if (det_g_ < min_det_g_) min_det_g_ = det_g_;
  if (controller_.saturated()) ++saturated_samples_;
  if (!controller_.invertible()) ++singular_samples_;
  Eigen::VectorXd u(2);
  u << u_.u_p, u_.u_n;
  return u;
}

std::vector<std::string> PneumaticLoop::signal_names() const {
  return {"y_d", "p_Pd", "e_y", "e_p", "s1", "s2", "u_P", "u_N", "kp1", "kd1", "kp2", "kd2",
          "c1", "c2", "det_g", "invertible", "saturated"};
}

Eigen::VectorXd PneumaticLoop::signals() const {
  Eigen::VectorXd s(17);
  const runtime::ElectropneumaticSmc& c = controller_;
  s << yd_.value, pd_.value, ey_, ep_, c.s1(), c.s2(), u_.u_p, u_.u_n, c.kp1(), c.kd1(), c.kp2(), c.kd2(), c.c1_hat(),
      c.c2_hat(), det_g_, c.invertible() ? 1.0 : 0.0, c.saturated() ? 1.0 : 0.0;
  return s;
}

}  // namespace smc::verify
