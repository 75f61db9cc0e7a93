#include "smc/verify/worst_case.hpp"

#include <nlopt.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <exception>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "byte_codec.hpp"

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
  if (processes > 1) os << " on " << processes << " processes";
  if (!pass && !failure.empty()) os << "; " << failure;
  return os.str();
}

namespace {

constexpr double kFailedSimulation = -1e3;
constexpr double kUndefinedMargin = 1e3;

/// Whether a point (pass, margin) is worse for the system than the best so far: a failing
/// point beats a passing one, then the lower margin wins (ties keep the earlier point).
bool worse_than(bool pass, double margin, const WorstCaseResult& best) {
  return (!pass && best.pass) || (pass == best.pass && margin < best.min_margin);
}

/// The search state shared with the NLopt callback.
struct Search {
  const UncertaintySet* set = nullptr;
  const SampleEvaluator* evaluator = nullptr;
  const WorstCaseOptions* options = nullptr;
  std::chrono::steady_clock::time_point start;
  std::uint64_t index_base = 0;  ///< evaluations made on this process before this search
  WorstCaseResult result;
  bool have_best = false;
  bool stop = false;
  std::exception_ptr error;  ///< the evaluator's exception, which ends the search
  nlopt_opt running = nullptr;

  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }

  double evaluate(const std::vector<double>& u) {
    std::vector<double> clamped(u);
    for (double& x : clamped) x = std::clamp(std::isfinite(x) ? x : 0.5, 0.0, 1.0);
    const std::map<std::string, double> p = from_unit(*set, clamped);
    const SampleOutcome o = (*evaluator)(index_base + result.evaluations, p);
    ++result.evaluations;
    const bool passes = o.ok && o.pass;
    double m = !o.ok ? kFailedSimulation : (std::isnan(o.min_margin) ? kUndefinedMargin : o.min_margin);
    if (!passes && m > 0.0) m = 0.0;  // a failing sample is never better than the boundary
    if (!have_best || worse_than(passes, m, result)) {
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
  if (!s->stop) {
    try {
      return s->evaluate(std::vector<double>(x, x + n));
    } catch (...) {
      // No exception may cross NLopt's C frames: keep it, stop, rethrow after nlopt_optimize.
      s->error = std::current_exception();
      s->stop = true;
    }
  }
  if (s->running != nullptr) nlopt_force_stop(s->running);
  return s->have_best ? s->result.min_margin : 0.0;
}

/// One NLopt run from x (in/out) on the box [lo, hi]; returns false if NLopt could not be set up.
bool run_nlopt(nlopt_algorithm algorithm, Search& s, std::vector<double>& x, std::size_t budget,
               const std::vector<double>& lo, const std::vector<double>& hi) {
  const auto n = static_cast<unsigned>(x.size());
  nlopt_opt opt = nlopt_create(algorithm, n);
  if (opt == nullptr) return false;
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
  s.running = opt;
  (void)nlopt_optimize(opt, x.data(), &value);  // any stop reason is fine: the best point is kept
  s.running = nullptr;
  nlopt_destroy(opt);
  return true;
}

bool run_nlopt(nlopt_algorithm algorithm, Search& s, std::vector<double>& x, std::size_t budget) {
  return run_nlopt(algorithm, s, x, budget, std::vector<double>(x.size(), 0.0), std::vector<double>(x.size(), 1.0));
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

/// The search on this process alone (no exchange, or an exchange of one process).
WorstCaseResult search_alone(const UncertaintySet& set, const SampleEvaluator& evaluator,
                             const WorstCaseOptions& options) {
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
  if (options.local_evaluations > 0 && !s.error) {
    std::vector<std::vector<double>> starts;
    starts.push_back(s.have_best ? to_unit(set, s.result.parameters) : std::vector<double>(d, 0.5));
    for (const auto& p : options.starts) starts.push_back(to_unit(set, p));
    for (auto& x : starts) {
      if (s.stop) break;
      run_nlopt(NLOPT_LN_BOBYQA, s, x, options.local_evaluations);
    }
  }
  if (s.error) std::rethrow_exception(s.error);
  s.result.status = s.result.pass ? WorstCaseStatus::no_counterexample : WorstCaseStatus::counterexample_found;
  s.result.seconds = s.seconds();
  return s.result;
}

// ------------------------------------------------------------------ shared among processes

enum class ErrorKind : std::uint8_t { none = 0, invalid_argument = 1, other = 2 };

/// An error as it travels between processes: its kind and what().
struct TravellingError {
  ErrorKind kind = ErrorKind::none;
  std::string message;

  static TravellingError of(const std::exception_ptr& e) {
    TravellingError t;
    try {
      std::rethrow_exception(e);
    } catch (const std::invalid_argument& x) {
      t = {ErrorKind::invalid_argument, x.what()};
    } catch (const std::exception& x) {
      t = {ErrorKind::other, x.what()};
    } catch (...) {
      t = {ErrorKind::other, "worst-case search: an evaluator threw a non-standard exception"};
    }
    return t;
  }
  void write(detail::ByteWriter& w) const {
    w.u8(static_cast<std::uint8_t>(kind));
    w.text(message);
  }
  static TravellingError read(detail::ByteReader& r) {
    TravellingError t;
    const std::uint8_t k = r.u8();
    if (k > static_cast<std::uint8_t>(ErrorKind::other)) r.fail("unknown error kind " + std::to_string(k));
    t.kind = static_cast<ErrorKind>(k);
    t.message = r.text();
    return t;
  }
  [[noreturn]] void raise() const {
    if (kind == ErrorKind::invalid_argument) throw std::invalid_argument(message);
    throw std::runtime_error(message);
  }
};

/// What rank 0 decides for every process: the budgets and limits (its options), or an error.
struct Plan {
  TravellingError error;
  std::size_t global_evaluations = 0;
  std::size_t local_evaluations = 0;
  double max_seconds = 0.0;
  bool stop_at_counterexample = false;

  std::vector<char> encode() const {
    detail::ByteWriter w;
    error.write(w);
    w.u64(global_evaluations);
    w.u64(local_evaluations);
    w.f64(max_seconds);
    w.u8(stop_at_counterexample ? 1 : 0);
    return w.take();
  }
  static Plan decode(const std::vector<char>& b) {
    detail::ByteReader r(b.data(), b.size(), "worst-case plan");
    Plan p;
    p.error = TravellingError::read(r);
    p.global_evaluations = static_cast<std::size_t>(r.u64());
    p.local_evaluations = static_cast<std::size_t>(r.u64());
    p.max_seconds = r.f64();
    p.stop_at_counterexample = r.u8() != 0;
    r.finish();
    return p;
  }
};

/// One process's share of one phase: its best point, counts and trace, or its error.
struct Share {
  TravellingError error;
  bool have_best = false;
  WorstCaseResult result;

  std::vector<char> encode() const {
    detail::ByteWriter w;
    error.write(w);
    w.u8(have_best ? 1 : 0);
    w.u64(result.parameters.size());
    for (const auto& [name, value] : result.parameters) {
      w.text(name);
      w.f64(value);
    }
    w.f64(result.min_margin);
    w.u8(result.pass ? 1 : 0);
    w.text(result.failure);
    w.u64(result.evaluations);
    w.u64(result.trace.size());
    for (const auto& [at, margin] : result.trace) {
      w.u64(at);
      w.f64(margin);
    }
    return w.take();
  }
  static Share decode(const std::vector<char>& b) {
    detail::ByteReader r(b.data(), b.size(), "worst-case share");
    Share s;
    s.error = TravellingError::read(r);
    s.have_best = r.u8() != 0;
    const std::size_t n = r.count(16);
    for (std::size_t i = 0; i < n; ++i) {
      std::string name = r.text();
      s.result.parameters[name] = r.f64();
    }
    s.result.min_margin = r.f64();
    s.result.pass = r.u8() != 0;
    s.result.failure = r.text();
    s.result.evaluations = static_cast<std::size_t>(r.u64());
    s.result.trace.resize(r.count(16));
    for (auto& [at, margin] : s.result.trace) {
      at = static_cast<std::size_t>(r.u64());
      margin = r.f64();
    }
    r.finish();
    return s;
  }
};

/// After a phase, from rank 0: go on with these local starts, stop, or an error.
struct Control {
  TravellingError error;
  bool stop = false;
  std::vector<std::vector<double>> starts;  ///< unit-cube points, dimension d each

  std::vector<char> encode() const {
    detail::ByteWriter w;
    error.write(w);
    w.u8(stop ? 1 : 0);
    w.u64(starts.size());
    for (const auto& x : starts) {
      w.u64(x.size());
      for (double v : x) w.f64(v);
    }
    return w.take();
  }
  static Control decode(const std::vector<char>& b) {
    detail::ByteReader r(b.data(), b.size(), "worst-case control");
    Control c;
    c.error = TravellingError::read(r);
    c.stop = r.u8() != 0;
    c.starts.resize(r.count(8));
    for (auto& x : c.starts) {
      x.resize(r.count(8));
      for (double& v : x) v = r.f64();
    }
    r.finish();
    return c;
  }
};

/// Rank 0's running merge of the shares, phase by phase and rank by rank.
struct Merge {
  WorstCaseResult result;
  bool have_best = false;
  TravellingError error;  ///< the first share's error, in phase and rank order

  void absorb(const Share& s) {
    if (s.error.kind != ErrorKind::none && error.kind == ErrorKind::none) error = s.error;
    const std::size_t offset = result.evaluations;
    for (const auto& [at, margin] : s.result.trace) {
      if (result.trace.empty() || margin < result.trace.back().second) result.trace.emplace_back(offset + at, margin);
    }
    result.evaluations += s.result.evaluations;
    if (s.have_best && (!have_best || worse_than(s.result.pass, s.result.min_margin, result))) {
      have_best = true;
      result.parameters = s.result.parameters;
      result.min_margin = s.result.min_margin;
      result.pass = s.result.pass;
      result.failure = s.result.failure;
    }
  }
  void absorb_all(const std::vector<std::vector<char>>& shares) {
    for (const auto& b : shares) absorb(Share::decode(b));
  }
};

Share share_of(const Search& s) {
  Share share;
  if (s.error) share.error = TravellingError::of(s.error);
  share.have_best = s.have_best;
  share.result = s.result;
  return share;
}

/// Rank 0 broadcasts `control` (ignored elsewhere); every rank gets it, and stops with the
/// error it carries (rank 0 rethrows it, the others throw StoppedByRoot).
Control exchange_control(SampleExchange& exchange, const Control& control) {
  Control c = Control::decode(exchange.broadcast_bytes(exchange.rank() == 0 ? control.encode() : std::vector<char>{}));
  if (c.error.kind != ErrorKind::none) {
    if (exchange.rank() == 0) c.error.raise();
    throw StoppedByRoot();
  }
  return c;
}

WorstCaseResult search_shared(const UncertaintySet& set, const SampleEvaluator& evaluator,
                              const WorstCaseOptions& options, SampleExchange& exchange) {
  const auto start = std::chrono::steady_clock::now();
  const unsigned K = exchange.size();
  const unsigned me = exchange.rank();
  const bool root = me == 0;

  // Plan: rank 0's options (validated there) and its starts in unit coordinates.
  Plan plan;
  std::vector<std::vector<double>> extra_starts;
  if (root) {
    try {
      set.validate();
      options.validate();
      plan.global_evaluations = options.global_evaluations;
      plan.local_evaluations = options.local_evaluations;
      plan.max_seconds = options.max_seconds;
      plan.stop_at_counterexample = options.stop_at_counterexample;
      for (const auto& p : options.starts) extra_starts.push_back(to_unit(set, p));
    } catch (...) {
      plan.error = TravellingError::of(std::current_exception());
    }
  }
  plan = Plan::decode(exchange.broadcast_bytes(root ? plan.encode() : std::vector<char>{}));
  if (plan.error.kind != ErrorKind::none) {
    if (root) plan.error.raise();
    throw StoppedByRoot();
  }
  WorstCaseOptions own;
  own.global_evaluations = plan.global_evaluations;
  own.local_evaluations = plan.local_evaluations;
  own.max_seconds = plan.max_seconds;
  own.stop_at_counterexample = plan.stop_at_counterexample;
  const std::size_t d = set.dimension();

  const auto new_search = [&](std::uint64_t index_base) {
    Search s;
    s.set = &set;
    s.evaluator = &evaluator;
    s.options = &own;
    s.start = start;
    s.index_base = index_base;
    return s;
  };
  const auto seconds = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };

  // Global phase: DIRECT-L on this rank's slab of the first coordinate (or, with nothing to
  // search, the nominal point on rank 0 only).
  Search global = new_search(0);
  if (d == 0) {
    if (root) {
      try {
        global.evaluate({});
      } catch (...) {
        global.error = std::current_exception();
      }
    }
  } else if (own.global_evaluations > 0) {
    const std::size_t budget = own.global_evaluations / K + (me < own.global_evaluations % K ? 1 : 0);
    if (budget > 0) {
      std::vector<double> lo(d, 0.0), hi(d, 1.0);
      lo[0] = static_cast<double>(me) / K;
      hi[0] = me + 1 == K ? 1.0 : static_cast<double>(me + 1) / K;
      std::vector<double> x(d, 0.5);
      x[0] = 0.5 * (lo[0] + hi[0]);
      run_nlopt(NLOPT_GN_DIRECT_L, global, x, budget, lo, hi);
    }
  }
  const std::vector<std::vector<char>> global_shares = exchange.gather_bytes(share_of(global).encode());
  Merge merge;
  Control control;
  if (root) {
    try {
      merge.absorb_all(global_shares);
      merge.result.global_evaluations = merge.result.evaluations;
      control.error = merge.error;
      const bool counterexample = merge.have_best && !merge.result.pass;
      control.stop = d == 0 || own.local_evaluations == 0 || (counterexample && own.stop_at_counterexample) ||
                     seconds() > own.max_seconds;
      if (!control.stop) {
        control.starts.push_back(merge.have_best ? to_unit(set, merge.result.parameters) : std::vector<double>(d, 0.5));
        for (const auto& x : extra_starts) control.starts.push_back(x);
      }
    } catch (...) {
      control.error = TravellingError::of(std::current_exception());
    }
  }
  control = exchange_control(exchange, control);

  // Local phase: BOBYQA from start j on rank j mod K.
  Search local = new_search(global.result.evaluations);
  if (!control.stop) {
    for (std::size_t j = me; j < control.starts.size(); j += K) {
      if (local.stop) break;
      std::vector<double> x = control.starts[j];
      if (x.size() != d) {
        local.error = std::make_exception_ptr(std::runtime_error("worst-case control: a start of dimension " +
                                                                 std::to_string(x.size()) + ", expected " + std::to_string(d)));
        break;
      }
      run_nlopt(NLOPT_LN_BOBYQA, local, x, own.local_evaluations);
    }
  }
  const std::vector<std::vector<char>> local_shares = exchange.gather_bytes(share_of(local).encode());
  Control done;
  if (root) {
    try {
      if (!control.stop) merge.absorb_all(local_shares);
      done.error = merge.error;
    } catch (...) {
      done.error = TravellingError::of(std::current_exception());
    }
  }
  (void)exchange_control(exchange, done);

  WorstCaseResult r;
  if (root) {
    r = merge.result;
    r.status = d == 0 ? WorstCaseStatus::no_dimension
                      : (r.pass ? WorstCaseStatus::no_counterexample : WorstCaseStatus::counterexample_found);
  } else {
    // This rank's own share: its best point of either phase and its evaluation count.
    Merge mine;
    mine.absorb(share_of(global));
    mine.result.global_evaluations = mine.result.evaluations;
    mine.absorb(share_of(local));
    r = mine.result;
    r.reduced = false;
    r.status = mine.have_best ? (r.pass ? WorstCaseStatus::no_counterexample : WorstCaseStatus::counterexample_found)
                              : WorstCaseStatus::not_run;
  }
  r.processes = K;
  r.seconds = seconds();
  return r;
}

}  // namespace

WorstCaseResult find_worst_case(const UncertaintySet& set, const SampleEvaluator& evaluator,
                                const WorstCaseOptions& options) {
  SampleExchange* const exchange = options.exchange;
  if (exchange == nullptr || exchange->size() <= 1) {
    set.validate();
    options.validate();
    return search_alone(set, evaluator, options);
  }
  if (exchange->rank() >= exchange->size()) {
    throw std::invalid_argument("WorstCaseOptions.exchange: rank " + std::to_string(exchange->rank()) + " of " +
                                std::to_string(exchange->size()) + " processes");
  }
  return search_shared(set, evaluator, options, *exchange);
}

}  // namespace smc::verify
