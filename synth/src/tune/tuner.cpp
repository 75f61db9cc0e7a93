#include "smc/synth/tune/tuner.hpp"

#include <nlopt.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace smc::synth::tune {

void TuningOptions::validate() const {
  if (global_evaluations == 0 && local_evaluations == 0) {
    throw std::invalid_argument("TuningOptions.global_evaluations: both budgets are 0 (nothing would be searched)");
  }
  if (!(max_seconds > 0.0) || !std::isfinite(max_seconds)) {
    throw std::invalid_argument("TuningOptions.max_seconds: expected a finite time > 0 [s]");
  }
}

const char* to_string(TuningStatus status) noexcept {
  switch (status) {
    case TuningStatus::not_run:
      return "not_run";
    case TuningStatus::improved:
      return "improved";
    case TuningStatus::no_improvement:
      return "no_improvement";
    case TuningStatus::infeasible_start:
      return "infeasible_start";
    case TuningStatus::no_feasible_point:
      return "no_feasible_point";
  }
  return "unknown";
}

std::string TuningResult::summary() const {
  std::ostringstream os;
  os << "tuning: " << to_string(status) << ", objective " << initial_evaluation.objective << " -> "
     << best_evaluation.objective << " after " << evaluations << " evaluations (" << infeasible_evaluations
     << " infeasible) in " << seconds << " s";
  return os.str();
}

namespace {

constexpr double kBarrier = 1e300;  // an infeasible point: never the best

struct State {
  const std::vector<TunableParameter>* parameters = nullptr;
  const TuningObjective* objective = nullptr;
  const TuningOptions* options = nullptr;
  std::chrono::steady_clock::time_point start;
  TuningResult result;
  bool have_best = false;

  double seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); }

  std::vector<double> to_gains(const double* u) const {
    std::vector<double> x;
    for (std::size_t i = 0; i < parameters->size(); ++i) {
      const auto& p = (*parameters)[i];
      const double v = std::clamp(std::isfinite(u[i]) ? u[i] : 0.5, 0.0, 1.0);
      x.push_back(p.low + v * (p.high - p.low));
    }
    return x;
  }

  double evaluate(const std::vector<double>& x) {
    const TuningEvaluation e = (*objective)(x);
    ++result.evaluations;
    if (!e.feasible || !std::isfinite(e.objective)) {
      ++result.infeasible_evaluations;
      return kBarrier;
    }
    if (!have_best || e.objective < result.best_evaluation.objective) {
      have_best = true;
      result.best = x;
      result.best_evaluation = e;
      result.trace.emplace_back(result.evaluations, e.objective);
    }
    return e.objective;
  }
};

double callback(unsigned n, const double* u, double* gradient, void* data) {
  (void)gradient;
  (void)n;
  auto* s = static_cast<State*>(data);
  return s->evaluate(s->to_gains(u));
}

void run(nlopt_algorithm algorithm, State& s, std::vector<double>& u, std::size_t budget) {
  const auto n = static_cast<unsigned>(u.size());
  nlopt_opt opt = nlopt_create(algorithm, n);
  if (opt == nullptr) return;
  const std::vector<double> lo(n, 0.0), hi(n, 1.0);
  nlopt_set_lower_bounds(opt, lo.data());
  nlopt_set_upper_bounds(opt, hi.data());
  nlopt_set_min_objective(opt, &callback, &s);
  nlopt_set_maxeval(opt, static_cast<int>(std::min<std::size_t>(budget, 1000000000)));
  nlopt_set_maxtime(opt, std::max(1e-3, s.options->max_seconds - s.seconds()));
  nlopt_set_xtol_rel(opt, 1e-4);
  if (algorithm == NLOPT_LN_BOBYQA) {
    const std::vector<double> step(n, 0.05);
    nlopt_set_initial_step(opt, step.data());
  }
  double value = 0.0;
  (void)nlopt_optimize(opt, u.data(), &value);  // the best feasible point is kept by the state
  nlopt_destroy(opt);
}

}  // namespace

TuningResult tune(const std::vector<TunableParameter>& parameters, const TuningObjective& objective,
                  const TuningOptions& options) {
  options.validate();
  if (parameters.empty()) throw std::invalid_argument("tune: no free parameter");
  for (const auto& p : parameters) {
    if (!std::isfinite(p.low) || !std::isfinite(p.high) || !(p.low < p.high)) {
      throw std::invalid_argument("tuning parameter '" + p.name + "': expected finite bounds low < high");
    }
    if (!(p.initial >= p.low && p.initial <= p.high)) {
      throw std::invalid_argument("tuning parameter '" + p.name + "': the design's value lies outside [low, high]");
    }
  }
  State s;
  s.parameters = &parameters;
  s.objective = &objective;
  s.options = &options;
  s.start = std::chrono::steady_clock::now();
  for (const auto& p : parameters) s.result.initial.push_back(p.initial);
  s.result.initial_evaluation = objective(s.result.initial);
  ++s.result.evaluations;
  const bool start_ok = s.result.initial_evaluation.feasible && std::isfinite(s.result.initial_evaluation.objective);
  if (start_ok) {
    s.have_best = true;
    s.result.best = s.result.initial;
    s.result.best_evaluation = s.result.initial_evaluation;
    s.result.trace.emplace_back(1, s.result.initial_evaluation.objective);
  } else {
    ++s.result.infeasible_evaluations;
  }
  std::vector<double> u;
  for (const auto& p : parameters) u.push_back((p.initial - p.low) / (p.high - p.low));
  if (options.global_evaluations > 0) {
    std::vector<double> g(parameters.size(), 0.5);
    run(NLOPT_GN_DIRECT_L, s, g, options.global_evaluations);
  }
  if (options.local_evaluations > 0 && s.have_best) {
    std::vector<double> from;
    for (std::size_t i = 0; i < parameters.size(); ++i) {
      from.push_back((s.result.best[i] - parameters[i].low) / (parameters[i].high - parameters[i].low));
    }
    run(NLOPT_LN_BOBYQA, s, from, options.local_evaluations);
  }
  if (!s.have_best) {
    s.result.status = TuningStatus::no_feasible_point;
  } else if (!start_ok) {
    s.result.status = TuningStatus::infeasible_start;
  } else {
    s.result.status = s.result.best_evaluation.objective < s.result.initial_evaluation.objective
                          ? TuningStatus::improved
                          : TuningStatus::no_improvement;
  }
  s.result.seconds = s.seconds();
  return s.result;
}

}  // namespace smc::synth::tune
