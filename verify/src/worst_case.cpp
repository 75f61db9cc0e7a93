#include "smc/verify/worst_case.hpp"

#include <nlopt.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace smc::verify {

void WorstCaseOptions::validate() const {
  if (global_evaluations == 0 && local_evaluations == 0) {
    throw std::invalid_argument("WorstCaseOptions.global_evaluations: both budgets are 0 (nothing would be searched)");
  }
  if (!(max_seconds > 0.0) || !std::isfinite(max_seconds)) {
    throw std::invalid_argument("WorstCaseOptions.max_seconds: expected a finite time > 0 [s]");
  }
}

const char* to_string(WorstCaseStatus status) noexcept {
  switch (status) {
    case WorstCaseStatus::not_run:
      return "not_run";
    case WorstCaseStatus::counterexample_found:
      return "counterexample_found";
    case WorstCaseStatus::no_counterexample:
      return "no_counterexample";
    case WorstCaseStatus::no_dimension:
      return "no_dimension";
  }
  return "unknown";
}

std::string WorstCaseResult::summary() const {
  std::ostringstream os;
  os << "worst case: " << to_string(status) << ", margin " << min_margin << " after " << evaluations
     << " evaluations (" << global_evaluations << " global) in " << seconds << " s";
  if (!pass && !failure.empty()) os << "; " << failure;
  return os.str();
}

namespace {

constexpr double kFailedSimulation = -1e3;
constexpr double kUndefinedMargin = 1e3;

/// The search state shared with the NLopt callback.
struct Search {
  const UncertaintySet* set = nullptr;
  const SampleEvaluator* evaluator = nullptr;
  const WorstCaseOptions* options = nullptr;
  std::chrono::steady_clock::time_point start;
  WorstCaseResult result;
  bool have_best = false;
  bool stop = false;

  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }

  double evaluate(const std::vector<double>& u) {
    std::vector<double> clamped(u);
    for (double& x : clamped) x = std::clamp(std::isfinite(x) ? x : 0.5, 0.0, 1.0);
    const std::map<std::string, double> p = from_unit(*set, clamped);
    const SampleOutcome o = (*evaluator)(result.evaluations, p);
    ++result.evaluations;
    const bool passes = o.ok && o.pass;
    double m = !o.ok ? kFailedSimulation : (std::isnan(o.min_margin) ? kUndefinedMargin : o.min_margin);
    if (!passes && m > 0.0) m = 0.0;  // a failing sample is never better than the boundary
    // Prefer a failing point over a passing one with the same margin, then the lower margin.
    const bool better = !have_best || (!passes && result.pass) || (passes == result.pass && m < result.min_margin);
    if (better) {
      have_best = true;
      result.parameters = p;
      result.min_margin = m;
      result.pass = passes;
      result.failure = o.failure;
      result.trace.emplace_back(result.evaluations, m);
    }
    if (!passes && options->stop_at_counterexample) stop = true;
    if (seconds() > options->max_seconds) stop = true;
    return m;
  }
};

double objective(unsigned n, const double* x, double* gradient, void* data) {
  (void)gradient;  // derivative-free algorithms only
  auto* s = static_cast<Search*>(data);
  if (s->stop) return s->have_best ? s->result.min_margin : 0.0;
  const double m = s->evaluate(std::vector<double>(x, x + n));
  return m;
}

/// One NLopt run from x (in/out); returns false if NLopt could not be set up.
bool run_nlopt(nlopt_algorithm algorithm, Search& s, std::vector<double>& x, std::size_t budget) {
  const auto n = static_cast<unsigned>(x.size());
  nlopt_opt opt = nlopt_create(algorithm, n);
  if (opt == nullptr) return false;
  const std::vector<double> lo(n, 0.0), hi(n, 1.0);
  nlopt_set_lower_bounds(opt, lo.data());
  nlopt_set_upper_bounds(opt, hi.data());
  nlopt_set_min_objective(opt, &objective, &s);
  nlopt_set_maxeval(opt, static_cast<int>(std::min<std::size_t>(budget, 1000000000)));
  nlopt_set_maxtime(opt, std::max(1e-3, s.options->max_seconds - s.seconds()));
  nlopt_set_xtol_rel(opt, 1e-6);
  if (algorithm == NLOPT_LN_BOBYQA) {
    const std::vector<double> step(n, 0.1);
    nlopt_set_initial_step(opt, step.data());
  }
  nlopt_set_stopval(opt, s.options->stop_at_counterexample ? -1e-12 : -HUGE_VAL);
  double value = 0.0;
  (void)nlopt_optimize(opt, x.data(), &value);  // any stop reason is fine: the best point is kept
  nlopt_destroy(opt);
  return true;
}

/// The unit-cube coordinates of a parameter map (inverse of from_unit for uniform parameters;
/// normal ones by bisection on from_unit).
std::vector<double> to_unit(const UncertaintySet& set, const std::map<std::string, double>& p) {
  const std::map<std::string, double> full = set.complete(p);
  std::vector<double> u;
  std::vector<double> probe(set.dimension(), 0.5);
  std::size_t k = 0;
  for (const auto& q : set.parameters) {
    if (q.distribution == UncertainParameter::Distribution::fixed) continue;
    const double target = full.at(q.name);
    double lo = 0.0, hi = 1.0;
    for (int it = 0; it < 60; ++it) {
      probe[k] = 0.5 * (lo + hi);
      if (from_unit(set, probe).at(q.name) < target) {
        lo = probe[k];
      } else {
        hi = probe[k];
      }
    }
    probe[k] = 0.5 * (lo + hi);
    u.push_back(probe[k]);
    ++k;
  }
  return u;
}

}  // namespace

WorstCaseResult find_worst_case(const UncertaintySet& set, const SampleEvaluator& evaluator,
                                const WorstCaseOptions& options) {
  set.validate();
  options.validate();
  Search s;
  s.set = &set;
  s.evaluator = &evaluator;
  s.options = &options;
  s.start = std::chrono::steady_clock::now();
  const std::size_t d = set.dimension();
  if (d == 0) {
    s.evaluate({});
    s.result.status = WorstCaseStatus::no_dimension;
    s.result.seconds = s.seconds();
    return s.result;
  }
  std::vector<double> best(d, 0.5);
  if (options.global_evaluations > 0) {
    run_nlopt(NLOPT_GN_DIRECT_L, s, best, options.global_evaluations);
    s.result.global_evaluations = s.result.evaluations;
  }
  if (options.local_evaluations > 0) {
    std::vector<std::vector<double>> starts;
    starts.push_back(s.have_best ? to_unit(set, s.result.parameters) : std::vector<double>(d, 0.5));
    for (const auto& p : options.starts) starts.push_back(to_unit(set, p));
    for (auto& x : starts) {
      if (s.stop) break;
      run_nlopt(NLOPT_LN_BOBYQA, s, x, options.local_evaluations);
    }
  }
  s.result.status = s.result.pass ? WorstCaseStatus::no_counterexample : WorstCaseStatus::counterexample_found;
  s.result.seconds = s.seconds();
  return s.result;
}

}  // namespace smc::verify
