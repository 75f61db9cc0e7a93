#include "smc/verify/integrator.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace smc::verify {

namespace {

// Dormand–Prince 5(4) tableau (Hairer–Nørsett–Wanner I, Table II.5.2).
constexpr double c2 = 1.0 / 5.0, c3 = 3.0 / 10.0, c4 = 4.0 / 5.0, c5 = 8.0 / 9.0;
constexpr double a21 = 1.0 / 5.0;
constexpr double a31 = 3.0 / 40.0, a32 = 9.0 / 40.0;
constexpr double a41 = 44.0 / 45.0, a42 = -56.0 / 15.0, a43 = 32.0 / 9.0;
constexpr double a51 = 19372.0 / 6561.0, a52 = -25360.0 / 2187.0, a53 = 64448.0 / 6561.0,
                 a54 = -212.0 / 729.0;
constexpr double a61 = 9017.0 / 3168.0, a62 = -355.0 / 33.0, a63 = 46732.0 / 5247.0,
                 a64 = 49.0 / 176.0, a65 = -5103.0 / 18656.0;
constexpr double a71 = 35.0 / 384.0, a73 = 500.0 / 1113.0, a74 = 125.0 / 192.0,
                 a75 = -2187.0 / 6784.0, a76 = 11.0 / 84.0;
// Error coefficients e = b5 − b4.
constexpr double e1 = 71.0 / 57600.0, e3 = -71.0 / 16695.0, e4 = 71.0 / 1920.0,
                 e5 = -17253.0 / 339200.0, e6 = 22.0 / 525.0, e7 = -1.0 / 40.0;
// Dense output (Hairer's DOPRI5 contd5 coefficients).
constexpr double d1 = -12715105075.0 / 11282082432.0, d3 = 87487479700.0 / 32700410799.0,
                 d4 = -10690763975.0 / 1880347072.0, d5 = 701980252875.0 / 199316789632.0,
                 d6 = -1453857185.0 / 822651844.0, d7 = 69997945.0 / 29380423.0;

inline int sign_of(double v) { return v > 0.0 ? 1 : (v < 0.0 ? -1 : 0); }

}  // namespace

const char* to_string(IntegrationMethod method) {
  switch (method) {
    case IntegrationMethod::dormand_prince: return "dormand_prince";
    case IntegrationMethod::tr_bdf2: return "tr_bdf2";
  }
  return "unknown";
}

const char* to_string(IntegrationStatus status) {
  switch (status) {
    case IntegrationStatus::not_started: return "not_started";
    case IntegrationStatus::success: return "success";
    case IntegrationStatus::step_size_too_small: return "step_size_too_small";
    case IntegrationStatus::too_many_steps: return "too_many_steps";
    case IntegrationStatus::too_many_events: return "too_many_events";
    case IntegrationStatus::non_finite_state: return "non_finite_state";
  }
  return "unknown";
}

void IntegratorOptions::validate() const {
  if (!(relative_tolerance > 0.0) || !(relative_tolerance < 1.0)) {
    throw std::invalid_argument("relative_tolerance: expected 0 < rtol < 1");
  }
  if (!(absolute_tolerance > 0.0) || !std::isfinite(absolute_tolerance)) {
    throw std::invalid_argument("absolute_tolerance: expected a finite value > 0");
  }
  if (!(initial_step >= 0.0) || !std::isfinite(initial_step)) {
    throw std::invalid_argument("initial_step: expected a finite value >= 0 (0 = automatic)");
  }
  if (!(min_step > 0.0) || !std::isfinite(min_step)) {
    throw std::invalid_argument("min_step: expected a finite value > 0");
  }
  if (!(max_step > min_step)) throw std::invalid_argument("max_step: expected > min_step");
  if (!(event_time_tolerance > 0.0) || !std::isfinite(event_time_tolerance)) {
    throw std::invalid_argument("event_time_tolerance: expected a finite value > 0");
  }
  if (max_steps_per_interval == 0) throw std::invalid_argument("max_steps_per_interval: expected > 0");
  if (event_probes_per_step == 0) throw std::invalid_argument("event_probes_per_step: expected > 0");
  if (max_events_per_interval == 0) throw std::invalid_argument("max_events_per_interval: expected > 0");
}

std::string IntegrationStats::summary() const {
  std::ostringstream os;
  os << accepted_steps << " steps (" << rejected_steps << " rejected), " << derivative_evaluations
     << " derivative evaluations, " << events << " events";
  if (accepted_steps > 0) os << ", step in [" << smallest_step << ", " << largest_step << "] s";
  return os.str();
}

DormandPrinceIntegrator::DormandPrinceIntegrator(Plant& plant, IntegratorOptions options)
    : plant_(&plant), options_(options) {
  options_.validate();
}

void DormandPrinceIntegrator::initialize(double t0, const Eigen::VectorXd& x0,
                                         double extra_retention) {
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
  const double max_delay = plant_->max_delay();
  if (!(max_delay >= 0.0) || !std::isfinite(max_delay)) {
    throw std::invalid_argument("plant: max_delay() must be finite and >= 0");
  }
  const Plant* plant = plant_;
  history_.reset(t0, x0,
                 [plant](std::size_t j, double t) { return plant->initial_history(j, t); },
                 max_delay + extra_retention);
  t_ = t0;
  x_ = x0;
  h_ = options_.initial_step;
  stats_ = IntegrationStats{};
  events_.clear();
  initialized_ = true;
  signs_known_ = false;
  k_.resize(n, 7);
  x_stage_.resize(n);
  x_new_.resize(n);
  err_.resize(n);
  x_probe_.resize(n);
  const auto m = static_cast<Eigen::Index>(plant_->event_count());
  g_now_.resize(m);
  g_new_.resize(m);
  g_probe_.resize(m);
  sign_ref_ = Eigen::VectorXi::Zero(m);
  u_.resize(0);
  tracked_delays_ = plant_->tracked_delays();
  for (double tau : tracked_delays_) {
    if (!(tau > 0.0) || !(tau <= max_delay)) {
      throw std::invalid_argument("plant: tracked_delays() must lie in (0, max_delay()]");
    }
  }
  breakpoints_.clear();
  add_breakpoint_source(t0);
}

void DormandPrinceIntegrator::add_breakpoint_source(double t) {
  for (double tau : tracked_delays_) {
    for (std::size_t k = 1; k <= options_.breakpoint_levels; ++k) {
      breakpoints_.insert(t + static_cast<double>(k) * tau);
    }
  }
}

void DormandPrinceIntegrator::derivative(double t, const Eigen::VectorXd& x,
                                         Eigen::Ref<Eigen::VectorXd> dxdt) {
  const PastStates past(history_, t, x);
  plant_->derivative(t, x, u_, disturbance_->value(t), past, dxdt);
  ++stats_.derivative_evaluations;
}

void DormandPrinceIntegrator::event_values(double t, const Eigen::VectorXd& x,
                                           Eigen::Ref<Eigen::VectorXd> g) {
  if (g.size() == 0) return;
  const PastStates past(history_, t, x);
  plant_->event_functions(t, x, u_, disturbance_->value(t), past, g);
  ++stats_.event_function_evaluations;
}

void DormandPrinceIntegrator::refresh_signs() {
  if (g_now_.size() == 0) return;
  event_values(t_, x_, g_now_);
  for (Eigen::Index i = 0; i < g_now_.size(); ++i) sign_ref_(i) = sign_of(g_now_(i));
  signs_known_ = true;
}

void DormandPrinceIntegrator::fire(std::size_t index, CrossingDirection direction) {
  const PlantEvent event{index, direction, t_};
  events_.push_back({t_, index, direction});
  ++stats_.events;
  ++events_this_interval_;
  plant_->on_event(event, x_, u_, disturbance_->value(t_));
  add_breakpoint_source(t_);
  if (x_.size() != k_.rows() || !x_.allFinite()) {
    throw std::invalid_argument("plant: on_event left the state with a wrong size or non-finite");
  }
  history_.set_present(t_, x_);
}

bool DormandPrinceIntegrator::check_input_jump_events() {
  if (g_now_.size() == 0) return false;
  if (!signs_known_) {
    refresh_signs();
    return false;
  }
  event_values(t_, x_, g_now_);
  bool fired = false;
  for (Eigen::Index i = 0; i < g_now_.size(); ++i) {
    const int s = sign_of(g_now_(i));
    if (sign_ref_(i) != 0 && s == -sign_ref_(i)) {
      fire(static_cast<std::size_t>(i),
           sign_ref_(i) > 0 ? CrossingDirection::falling : CrossingDirection::rising);
      fired = true;
    }
  }
  refresh_signs();
  if (fired && observer_) observer_(t_, x_);
  return fired;
}

double DormandPrinceIntegrator::initial_step_size(double t_end) {
  // Hairer–Nørsett–Wanner I, §II.4 starting step size, with the first derivative in k_.col(0).
  const auto scale = [&](const Eigen::VectorXd& v) {
    return (v.array() / (options_.absolute_tolerance +
                         options_.relative_tolerance * x_.array().abs()))
        .matrix()
        .norm() / std::sqrt(static_cast<double>(v.size()));
  };
  const double d0 = scale(x_);
  const Eigen::VectorXd f0 = k_.col(0);
  const double d1n = scale(f0);
  double h0 = (d0 < 1e-5 || d1n < 1e-5) ? 1e-6 : 0.01 * d0 / d1n;
  h0 = std::min(h0, t_end - t_);
  x_probe_ = x_ + h0 * f0;
  Eigen::VectorXd f1(x_.size());
  derivative(t_ + h0, x_probe_, f1);
  const double d2 = scale(f1 - f0) / h0;
  const double dmax = std::max(d1n, d2);
  const double h1 = dmax <= 1e-15 ? std::max(1e-6, h0 * 1e-3) : std::pow(0.01 / dmax, 0.2);
  return std::max(options_.min_step * 10.0, std::min(100.0 * h0, h1));
}

bool DormandPrinceIntegrator::take_step(double h, double& error_norm) {
  const double t = t_;
  auto k = [&](int i) { return k_.col(i); };
  x_stage_ = x_ + h * a21 * k(0);
  derivative(t + c2 * h, x_stage_, k(1));
  x_stage_ = x_ + h * (a31 * k(0) + a32 * k(1));
  derivative(t + c3 * h, x_stage_, k(2));
  x_stage_ = x_ + h * (a41 * k(0) + a42 * k(1) + a43 * k(2));
  derivative(t + c4 * h, x_stage_, k(3));
  x_stage_ = x_ + h * (a51 * k(0) + a52 * k(1) + a53 * k(2) + a54 * k(3));
  derivative(t + c5 * h, x_stage_, k(4));
  x_stage_ = x_ + h * (a61 * k(0) + a62 * k(1) + a63 * k(2) + a64 * k(3) + a65 * k(4));
  derivative(t + h, x_stage_, k(5));
  x_new_ = x_ + h * (a71 * k(0) + a73 * k(2) + a74 * k(3) + a75 * k(4) + a76 * k(5));
  derivative(t + h, x_new_, k(6));
  err_ = h * (e1 * k(0) + e3 * k(2) + e4 * k(3) + e5 * k(4) + e6 * k(5) + e7 * k(6));
  const Eigen::ArrayXd sc = options_.absolute_tolerance +
                            options_.relative_tolerance * x_.array().abs().max(x_new_.array().abs());
  error_norm = std::sqrt((err_.array() / sc).square().mean());
  return x_new_.allFinite() && k_.allFinite() && std::isfinite(error_norm);
}

bool DormandPrinceIntegrator::locate_events(double t_step_end) {
  if (g_now_.size() == 0) return false;
  const auto probe_all = [&](double tau, Eigen::VectorXd& g) {
    if (tau >= t_step_end) {
      event_values(t_step_end, x_new_, g);
    } else {
      history_.state(tau, x_probe_);
      event_values(tau, x_probe_, g);
    }
  };
  const auto probe = [&](double tau, Eigen::Index i) {
    probe_all(tau, g_probe_);
    return g_probe_(i);
  };
  // Scan the step's dense output at event_probes_per_step points: a sign change of e_i
  // against its reference sign brackets a root in [lo_i, hi_i]. Interior probes catch
  // pairs of crossings inside one long step (e.g. a whole flight of a bouncing ball).
  const double t_start = t_;
  const auto m = g_now_.size();
  const std::size_t probes = options_.event_probes_per_step;
  std::vector<double> lo(static_cast<std::size_t>(m), t_start), hi(static_cast<std::size_t>(m), 0.0);
  std::vector<bool> crossed(static_cast<std::size_t>(m), false);
  Eigen::VectorXi running = sign_ref_;
  double previous_tau = t_start;
  bool any = false;
  for (std::size_t k = 1; k <= probes; ++k) {
    const double tau = k == probes ? t_step_end
                                   : t_start + (t_step_end - t_start) * static_cast<double>(k) /
                                                   static_cast<double>(probes);
    probe_all(tau, g_new_);
    for (Eigen::Index i = 0; i < m; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      if (crossed[ui]) continue;
      const int s = sign_of(g_new_(i));
      if (running(i) != 0 && s == -running(i)) {
        crossed[ui] = true;
        lo[ui] = previous_tau;
        hi[ui] = tau;
        any = true;
      } else if (s != 0) {
        running(i) = s;
      }
    }
    if (any) break;  // the earliest bracketed crossing ends the step
    previous_tau = tau;
  }
  if (!any) {
    for (Eigen::Index i = 0; i < m; ++i) {
      if (running(i) != 0) sign_ref_(i) = running(i);
    }
    return false;
  }
  std::vector<double> right(static_cast<std::size_t>(m), std::numeric_limits<double>::infinity());
  double earliest = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < m; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    if (!crossed[ui]) continue;
    const int ref = running(i);
    sign_ref_(i) = ref;
    double a = lo[ui], b = hi[ui];
    double fa = probe(a, i), fb = probe(b, i);
    if (sign_of(fa) != ref) {
      b = a;  // already on zero at the bracket start
    } else {
      int side = 0;
      double previous_width = b - a;
      int slow = 0;
      for (int iter = 0; iter < 200 && b - a > options_.event_time_tolerance; ++iter) {
        double c;
        if (slow >= 3) {
          c = 0.5 * (a + b);
          slow = 0;
        } else {
          c = b - fb * (b - a) / (fb - fa);
          if (!(c > a && c < b)) c = 0.5 * (a + b);
        }
        const double fc = probe(c, i);
        if (sign_of(fc) == ref) {
          a = c;
          fa = fc;
          if (side == -1) fb *= 0.5;  // Illinois: halve the retained end's value
          side = -1;
        } else {
          b = c;
          fb = fc;
          if (side == 1) fa *= 0.5;
          side = 1;
          if (fc == 0.0) break;
        }
        const double width = b - a;
        slow = width > 0.5 * previous_width ? slow + 1 : 0;
        previous_width = width;
      }
    }
    right[ui] = b;
    earliest = std::min(earliest, b);
  }
  // Move to the event time (the side after the sign change) and fire all crossings there.
  if (earliest > t_start) {
    history_.state(earliest, x_probe_);
    history_.truncate_last(earliest);
    t_ = earliest;
    x_ = x_probe_;
  } else {
    history_.truncate_last(t_start);  // the crossing sits at the step start: drop the step
  }
  history_.set_present(t_, x_);
  for (Eigen::Index i = 0; i < g_new_.size(); ++i) {
    if (right[static_cast<std::size_t>(i)] <= earliest + options_.event_time_tolerance) {
      fire(static_cast<std::size_t>(i),
           sign_ref_(i) > 0 ? CrossingDirection::falling : CrossingDirection::rising);
    }
  }
  refresh_signs();
  return true;
}

IntegrationStatus DormandPrinceIntegrator::advance_to(double t_end, const Eigen::VectorXd& u,
                                                      const Signal& disturbance) {
  if (!initialized_) throw std::invalid_argument("DormandPrinceIntegrator: initialize() first");
  if (u.size() != static_cast<Eigen::Index>(plant_->input_size())) {
    throw std::invalid_argument("u: expected " + std::to_string(plant_->input_size()) +
                                " inputs, got " + std::to_string(u.size()));
  }
  if (!std::isfinite(t_end) || t_end < t_) {
    throw std::invalid_argument("t_end: expected a finite time >= the present time");
  }
  const bool input_changed =
      u_.size() != u.size() || !(u_.array() == u.array()).all() ||
      disturbance.next_breakpoint(std::nextafter(t_, -std::numeric_limits<double>::infinity())) <= t_;
  if (input_changed && t_ > history_.start_time()) add_breakpoint_source(t_);
  u_ = u;
  disturbance_ = &disturbance;
  events_this_interval_ = 0;
  history_.trim();

  check_input_jump_events();
  if (t_end == t_) return IntegrationStatus::success;
  derivative(t_, x_, k_.col(0));
  if (!k_.col(0).allFinite()) return IntegrationStatus::non_finite_state;
  if (h_ <= 0.0) h_ = initial_step_size(t_end);

  double cap = options_.max_step;
  const double min_delay = plant_->min_delay();
  if (min_delay > 0.0) cap = std::min(cap, min_delay);

  std::size_t steps = 0;
  while (t_ < t_end) {
    if (++steps > options_.max_steps_per_interval) return IntegrationStatus::too_many_steps;
    if (events_this_interval_ > options_.max_events_per_interval) {
      return IntegrationStatus::too_many_events;
    }
    double h = std::min(h_, cap);
    while (!breakpoints_.empty() && *breakpoints_.begin() <= t_ + 1e-13 * std::max(1.0, std::abs(t_))) {
      breakpoints_.erase(breakpoints_.begin());
    }
    // Land exactly on the interval end or on the next propagated breakpoint.
    double landing = t_end;
    if (!breakpoints_.empty() && *breakpoints_.begin() < t_end) landing = *breakpoints_.begin();
    const double remaining = landing - t_;
    bool last = false;
    if (h >= remaining * (1.0 - 1e-12)) {
      h = remaining;
      last = true;
    }
    double error_norm = 0.0;
    const bool finite = take_step(h, error_norm);
    if (!finite) {
      ++stats_.rejected_steps;
      h_ = 0.25 * h;
      if (h_ < options_.min_step) return IntegrationStatus::non_finite_state;
      continue;
    }
    if (error_norm > 1.0) {
      ++stats_.rejected_steps;
      h_ = h * std::max(0.2, 0.9 * std::pow(error_norm, -0.2));
      if (h_ < options_.min_step) return IntegrationStatus::step_size_too_small;
      continue;
    }
    // Accept.
    const double t_new = last ? landing : t_ + h;
    ++stats_.accepted_steps;
    stats_.smallest_step = std::min(stats_.smallest_step, h);
    stats_.largest_step = std::max(stats_.largest_step, h);
    const double factor = error_norm == 0.0 ? 5.0 : std::clamp(0.9 * std::pow(error_norm, -0.2), 0.2, 5.0);
    h_ = last ? std::max(h_, h * factor) : h * factor;

    DenseStep step;
    step.t_start = t_;
    step.t_end = t_new;
    step.h = h;
    step.coefficients.resize(x_.size(), 5);
    step.coefficients.col(0) = x_;
    step.coefficients.col(1) = x_new_ - x_;
    step.coefficients.col(2) = h * k_.col(0) - step.coefficients.col(1);
    step.coefficients.col(3) = step.coefficients.col(1) - h * k_.col(6) - step.coefficients.col(2);
    step.coefficients.col(4) =
        h * (d1 * k_.col(0) + d3 * k_.col(2) + d4 * k_.col(3) + d5 * k_.col(4) +
             d6 * k_.col(5) + d7 * k_.col(6));
    history_.push(std::move(step));
    history_.set_present(t_new, x_new_);

    if (locate_events(t_new)) {
      derivative(t_, x_, k_.col(0));
      if (!k_.col(0).allFinite()) return IntegrationStatus::non_finite_state;
    } else {
      t_ = t_new;
      x_ = x_new_;
      k_.col(0) = k_.col(6);
    }
    history_.trim();
    if (observer_) observer_(t_, x_);
  }
  return IntegrationStatus::success;
}

}  // namespace smc::verify
