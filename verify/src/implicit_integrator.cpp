#include "smc/verify/implicit_integrator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace smc::verify {

namespace {

// TR-BDF2 coefficients (Hosea & Shampine 1996, §2).
const double kGamma = 2.0 - std::sqrt(2.0);
const double kD = kGamma / 2.0;
const double kW = std::sqrt(2.0) / 4.0;
// b − b̂ with b̂ = ((1 − w)/3, (3w + 1)/3, d/3).
const double kE0 = kW - (1.0 - kW) / 3.0;
const double kE1 = kW - (3.0 * kW + 1.0) / 3.0;
const double kE2 = kD - kD / 3.0;
constexpr double kNewtonTolerance = 0.03;  // weighted RMS of the last Newton correction

}  // namespace

TrBdf2Integrator::TrBdf2Integrator(Plant& plant, IntegratorOptions options)
    : plant_(&plant), options_(options) {
  options_.validate();
  if (plant.max_delay() != 0.0) {
    throw std::invalid_argument(
        "integrator.method = tr_bdf2: the plant has delayed terms (max_delay() > 0); use dormand_prince");
  }
  if (plant.event_count() != 0) {
    throw std::invalid_argument(
        "integrator.method = tr_bdf2: the plant has event functions; use dormand_prince");
  }
}

void TrBdf2Integrator::initialize(double t0, const Eigen::VectorXd& x0, double extra_retention) {
  const auto n = static_cast<Eigen::Index>(plant_->state_size());
  if (n == 0) throw std::invalid_argument("plant: state_size() must be > 0");
  if (x0.size() != n) {
    throw std::invalid_argument("x0: expected " + std::to_string(n) + " states, got " +
                                std::to_string(x0.size()));
  }
  if (!x0.allFinite()) throw std::invalid_argument("x0: must be finite");
  if (!std::isfinite(t0)) throw std::invalid_argument("t0: must be finite");
  if (!(extra_retention >= 0.0) || !std::isfinite(extra_retention)) {
    throw std::invalid_argument("extra_retention: expected a finite value >= 0");
  }
  const Plant* plant = plant_;
  history_.reset(t0, x0, [plant](std::size_t j, double t) { return plant->initial_history(j, t); }, 0.0);
  t_ = t0;
  x_ = x0;
  h_ = options_.initial_step;
  stats_ = IntegrationStats{};
  events_.clear();
  for (Eigen::VectorXd* v : {&f0_, &f1_, &f2_, &z1_, &x_new_, &base_, &residual_, &err_, &fd_}) v->resize(n);
  jacobian_.resize(n, n);
  initialized_ = true;
}

void TrBdf2Integrator::derivative(double t, const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> dxdt) {
  const PastStates past(history_, t, x);
  plant_->derivative(t, x, u_, disturbance_->value(t), past, dxdt);
  ++stats_.derivative_evaluations;
}

double TrBdf2Integrator::weighted_rms(const Eigen::VectorXd& v, const Eigen::VectorXd& a,
                                      const Eigen::VectorXd& b) const {
  const Eigen::ArrayXd scale =
      options_.absolute_tolerance + options_.relative_tolerance * a.array().abs().max(b.array().abs());
  return std::sqrt((v.array() / scale).square().mean());
}

bool TrBdf2Integrator::solve_stage(double t, const Eigen::VectorXd& base, Eigen::VectorXd& y,
                                   Eigen::VectorXd& fy) {
  double previous = std::numeric_limits<double>::infinity();
  for (int iteration = 0; iteration < kMaxNewtonIterations; ++iteration) {
    derivative(t, y, fy);
    if (!fy.allFinite()) return false;
    residual_ = y - base - kD * h_stage_ * fy;
    const Eigen::VectorXd delta = lu_.solve(residual_);
    if (!delta.allFinite()) return false;
    y -= delta;
    const double size = weighted_rms(delta, y, base);
    if (size <= kNewtonTolerance) {
      derivative(t, y, fy);
      return fy.allFinite();
    }
    if (iteration > 0 && size > previous) return false;  // diverging
    previous = size;
  }
  return false;
}

bool TrBdf2Integrator::take_step(double h, double& error_norm) {
  const auto n = x_.size();
  h_stage_ = h;
  // Forward-difference Jacobian at (t, x); f0 = f(t, x) is already in f0_.
  for (Eigen::Index j = 0; j < n; ++j) {
    const double delta = std::sqrt(std::numeric_limits<double>::epsilon()) * std::max(std::abs(x_(j)), 1e-3);
    base_ = x_;
    base_(j) += delta;
    derivative(t_, base_, fd_);
    jacobian_.col(j) = (fd_ - f0_) / delta;
  }
  if (!jacobian_.allFinite()) return false;
  lu_.compute(Eigen::MatrixXd::Identity(n, n) - kD * h * jacobian_);
  // Stage 1: trapezoidal rule to t + γh.
  base_ = x_ + kD * h * f0_;
  z1_ = x_ + kGamma * h * f0_;
  if (!solve_stage(t_ + kGamma * h, base_, z1_, f1_)) return false;
  // Stage 2: BDF2 to t + h.
  base_ = x_ + kW * h * (f0_ + f1_);
  x_new_ = z1_ + (1.0 - kGamma) * h * f1_;
  if (!solve_stage(t_ + h, base_, x_new_, f2_)) return false;
  err_ = lu_.solve(h * (kE0 * f0_ + kE1 * f1_ + kE2 * f2_));
  if (!err_.allFinite()) return false;
  error_norm = weighted_rms(err_, x_, x_new_);
  return true;
}

IntegrationStatus TrBdf2Integrator::advance_to(double t_end, const Eigen::VectorXd& u,
                                               const Signal& disturbance) {
  if (!initialized_) throw std::invalid_argument("TrBdf2Integrator: initialize() first");
  if (u.size() != static_cast<Eigen::Index>(plant_->input_size())) {
    throw std::invalid_argument("u: expected " + std::to_string(plant_->input_size()) + " entries");
  }
  if (!(t_end >= t_)) throw std::invalid_argument("t_end: must not be before time()");
  u_ = u;
  disturbance_ = &disturbance;
  std::size_t steps = 0;
  derivative(t_, x_, f0_);
  if (!f0_.allFinite()) return IntegrationStatus::non_finite_state;
  if (!(h_ > 0.0)) {
    // Starting step: 1 % of the time scale ‖x‖/‖ẋ‖ in the weighted norm.
    const double d0 = weighted_rms(x_, x_, x_);
    const double d1 = weighted_rms(f0_, x_, x_);
    h_ = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
  }
  while (t_ < t_end) {
    if (++steps > options_.max_steps_per_interval) return IntegrationStatus::too_many_steps;
    const double span = t_end - t_;
    double h = std::min({h_, options_.max_step, span});
    const bool to_end = h >= span * (1.0 - 1e-12) || span - h < 1e-12 * std::max(1.0, std::abs(t_end));
    if (to_end) h = span;
    if (h < options_.min_step && !to_end) return IntegrationStatus::step_size_too_small;
    double error_norm = 0.0;
    const bool solved = take_step(h, error_norm);
    if (!solved || !(error_norm <= 1.0)) {
      ++stats_.rejected_steps;
      h_ = solved ? h * std::clamp(0.9 * std::pow(error_norm, -1.0 / 3.0), 0.2, 1.0) : h * 0.25;
      if (h_ < options_.min_step) {
        return solved ? IntegrationStatus::step_size_too_small : IntegrationStatus::non_finite_state;
      }
      continue;
    }
    const double factor =
        error_norm > 0.0 ? std::clamp(0.9 * std::pow(error_norm, -1.0 / 3.0), 0.2, 5.0) : 5.0;
    if (!to_end || h * factor > h_) h_ = h * factor;
    t_ = to_end ? t_end : t_ + h;
    x_ = x_new_;
    f0_ = f2_;  // stiffly accurate: the last stage's derivative is f(t_{n+1}, x_{n+1})
    ++stats_.accepted_steps;
    stats_.smallest_step = std::min(stats_.smallest_step, h);
    stats_.largest_step = std::max(stats_.largest_step, h);
    history_.set_present(t_, x_);
    if (observer_) observer_(t_, x_);
  }
  return IntegrationStatus::success;
}

}  // namespace smc::verify
