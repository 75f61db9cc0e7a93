// Seed-001 controller adapters (eha_controllers.hpp).
#include "smc/verify/eha_controllers.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace smc::verify {

runtime::DiscreteSmcGains eha_discrete_smc_gains(const models::EhaParameters& p, const EhaSmcDesign& d) {
  p.validate();
  const double mv = p.mass * p.initial_volume;
  const double a1 = p.friction.quadratic_coefficient, a2 = p.friction.linear_coefficient,
               a3 = p.friction.coulomb_level;
  const double be = p.bulk_modulus, ct = p.leakage_coefficient, area = p.piston_area;
  runtime::DiscreteSmcGains g;
  g.c1 = d.c1;
  g.c2 = d.c2;
  g.ts = p.sample_period;
  const double b3 = 2.0 * area * p.pump_displacement * be / mv;
  const double ts = p.sample_period;
  g.g = d.exact_input_gain ? b3 * (ts + ts * ts * d.c2 / 2.0 + ts * ts * ts * d.c1 / 6.0) : ts * b3;
  g.f_x3 = -(a2 * p.initial_volume + p.mass * be * ct) / mv;
  g.f_x2 = -(2.0 * area * area + a2 * ct) * be / mv;
  g.f_x2x3 = -2.0 * a1 / p.mass;
  g.f_x2x2 = -be * ct * a1 / mv;
  g.f_0 = -be * ct * a3 / mv;
  g.beta = d.beta;
  g.sigma = d.sigma;
  g.epsilon = d.epsilon;
  g.gamma = d.gamma;
  g.u_max = d.u_max;
  g.phi_initial = d.phi_initial;
  return g;
}

EhaDiscreteSmcLoop::EhaDiscreteSmcLoop(const runtime::DiscreteSmcGains& gains, Signal reference)
    : reference_(std::move(reference)) {
  reference_.validate("EHA SMC reference");
  const auto status = controller_.setup(gains);
  if (status != runtime::DiscreteSmcStatus::ok) {
    throw std::invalid_argument(std::string("EHA discrete SMC gains: ") + runtime::to_string(status));
  }
}

Eigen::VectorXd EhaDiscreteSmcLoop::step(const Eigen::VectorXd& measurement, double, double t) {
  const double ts = controller_.gains().ts;
  const runtime::DiscreteSmc::Vector3 x{measurement(0), measurement(1), measurement(2)};
  const runtime::DiscreteSmc::Vector3 xd{reference_.value(t), reference_.slope(t), reference_.curvature(t)};
  const double tn = t + ts;
  const runtime::DiscreteSmc::Vector3 xn{reference_.value(tn), reference_.slope(tn), reference_.curvature(tn)};
  Eigen::VectorXd u(1);
  u(0) = controller_.step(x, xd, xn);
  if (controller_.saturated()) ++saturated_samples_;
  return u;
}

std::vector<std::string> EhaDiscreteSmcLoop::signal_names() const { return {"S", "phi", "p_hat", "saturated"}; }

Eigen::VectorXd EhaDiscreteSmcLoop::signals() const {
  Eigen::VectorXd v(4);
  v << controller_.surface_value(), controller_.layer_width_used(), controller_.equivalent_control(),
      controller_.saturated() ? 1.0 : 0.0;
  return v;
}

EhaSpcLoop::EhaSpcLoop(const runtime::ScheduledProportionalGains& gains, double sample_period) : ts_(sample_period) {
  if (!(sample_period > 0.0) || !std::isfinite(sample_period)) {
    throw std::invalid_argument("EHA SPC sample period: expected a finite number > 0");
  }
  const auto status = controller_.setup(gains);
  if (status != runtime::ScheduledProportionalStatus::ok) {
    throw std::invalid_argument(std::string("EHA SPC gains: ") + runtime::to_string(status));
  }
}

Eigen::VectorXd EhaSpcLoop::step(const Eigen::VectorXd& measurement, double reference, double) {
  Eigen::VectorXd u(1);
  u(0) = controller_.step(measurement(0), reference);
  return u;
}

}  // namespace smc::verify
