#include "smc/synth/tune/smooth_nlp.hpp"

#include <IpStdCInterface.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <memory>
#include <stdexcept>

#include "../format_number.hpp"

namespace smc::synth::tune {
namespace {

std::string num(double v) { return synth::detail::format_number(v); }

constexpr double kIpoptInfinity = 1e19;  // Ipopt's nlp_{lower,upper}_bound_inf

/// What the C callbacks share: the problem, counters, the first exception of a user function.
struct Context {
  const SmoothProblem* problem = nullptr;
  const SmoothOptions* options = nullptr;
  std::size_t n = 0, m = 0;
  std::size_t f_evaluations = 0, g_evaluations = 0;
  int iterations = 0;
  std::exception_ptr error;
};

std::vector<double> to_vector(const Number* x, std::size_t n) { return std::vector<double>(x, x + n); }

/// Central difference step for x_i inside [lower_i, upper_i]: (x − h_minus, x + h_plus).
std::pair<double, double> steps(const Context& c, const std::vector<double>& x, std::size_t i) {
  const double h = c.options->finite_difference_step * std::max(1.0, std::abs(x[i]));
  const double lo = c.problem->lower[i], hi = c.problem->upper[i];
  double minus = h, plus = h;
  if (x[i] + plus > hi) plus = std::max(0.0, hi - x[i]);
  if (x[i] - minus < lo) minus = std::max(0.0, x[i] - lo);
  if (plus == 0.0 && minus == 0.0) plus = h;  // a degenerate box: step out (the value is still defined)
  return {minus, plus};
}

bool finite_all(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double a) { return std::isfinite(a); });
}

double eval_objective(Context& c, const std::vector<double>& x) {
  ++c.f_evaluations;
  return c.problem->objective(x);
}

void eval_constraints(Context& c, const std::vector<double>& x, std::vector<double>& g) {
  ++c.g_evaluations;
  g.assign(c.m, 0.0);
  c.problem->constraint_values(x, g);
  if (g.size() != c.m) {
    throw std::invalid_argument("SmoothProblem.constraint_values: returned " + std::to_string(g.size()) +
                                " values, expected constraints = " + std::to_string(c.m));
  }
}

/// Runs a user function; an exception is stored (the first one) and stops Ipopt.
template <class F>
Bool guarded(Context& c, F f) {
  if (c.error) return FALSE;
  try {
    return f() ? TRUE : FALSE;
  } catch (...) {
    c.error = std::current_exception();
    return FALSE;
  }
}

Bool cb_f(Index n, Number* x, Bool, Number* f, UserDataPtr data) {
  Context& c = *static_cast<Context*>(data);
  return guarded(c, [&] {
    *f = eval_objective(c, to_vector(x, static_cast<std::size_t>(n)));
    return std::isfinite(*f);
  });
}

Bool cb_grad(Index n, Number* x, Bool, Number* grad, UserDataPtr data) {
  Context& c = *static_cast<Context*>(data);
  return guarded(c, [&] {
    std::vector<double> xv = to_vector(x, static_cast<std::size_t>(n)), gv(c.n, 0.0);
    if (c.problem->gradient) {
      c.problem->gradient(xv, gv);
      if (gv.size() != c.n) throw std::invalid_argument("SmoothProblem.gradient: returned a vector of the wrong size");
    } else {
      for (std::size_t i = 0; i < c.n; ++i) {
        const auto [minus, plus] = steps(c, xv, i);
        std::vector<double> a = xv, b = xv;
        a[i] -= minus;
        b[i] += plus;
        gv[i] = (eval_objective(c, b) - eval_objective(c, a)) / (minus + plus);
      }
    }
    std::copy(gv.begin(), gv.end(), grad);
    return finite_all(gv);
  });
}

Bool cb_g(Index n, Number* x, Bool, Index, Number* g, UserDataPtr data) {
  Context& c = *static_cast<Context*>(data);
  return guarded(c, [&] {
    if (c.m == 0) return true;
    std::vector<double> gv;
    eval_constraints(c, to_vector(x, static_cast<std::size_t>(n)), gv);
    std::copy(gv.begin(), gv.end(), g);
    return finite_all(gv);
  });
}

Bool cb_jac(Index n, Number* x, Bool, Index, Index, Index* rows, Index* cols, Number* values, UserDataPtr data) {
  Context& c = *static_cast<Context*>(data);
  return guarded(c, [&] {
    if (values == nullptr) {  // dense structure, row-major
      std::size_t k = 0;
      for (std::size_t j = 0; j < c.m; ++j) {
        for (std::size_t i = 0; i < c.n; ++i, ++k) {
          rows[k] = static_cast<Index>(j);
          cols[k] = static_cast<Index>(i);
        }
      }
      return true;
    }
    std::vector<double> xv = to_vector(x, static_cast<std::size_t>(n)), jac(c.m * c.n, 0.0);
    if (c.problem->constraint_jacobian) {
      c.problem->constraint_jacobian(xv, jac);
      if (jac.size() != c.m * c.n) {
        throw std::invalid_argument("SmoothProblem.constraint_jacobian: returned a matrix of the wrong size");
      }
    } else {
      std::vector<double> ga, gb;
      for (std::size_t i = 0; i < c.n; ++i) {
        const auto [minus, plus] = steps(c, xv, i);
        std::vector<double> a = xv, b = xv;
        a[i] -= minus;
        b[i] += plus;
        eval_constraints(c, a, ga);
        eval_constraints(c, b, gb);
        for (std::size_t j = 0; j < c.m; ++j) jac[j * c.n + i] = (gb[j] - ga[j]) / (minus + plus);
      }
    }
    std::copy(jac.begin(), jac.end(), values);
    return finite_all(jac);
  });
}

// Never called: hessian_approximation = limited-memory.
Bool cb_hess(Index, Number*, Bool, Number, Index, Number*, Bool, Index, Index*, Index*, Number*, UserDataPtr) {
  return FALSE;
}

Bool cb_iter(Index, Index iter, Number, Number, Number, Number, Number, Number, Number, Number, Index,
             UserDataPtr data) {
  Context& c = *static_cast<Context*>(data);
  c.iterations = iter;
  return c.error ? FALSE : TRUE;
}

void option(IpoptProblem p, const std::string& key, const std::string& value) {
  std::vector<char> k(key.begin(), key.end()), v(value.begin(), value.end());
  k.push_back('\0');
  v.push_back('\0');
  if (!AddIpoptStrOption(p, k.data(), v.data())) throw std::logic_error("Ipopt rejected option " + key + " = " + value);
}
void option(IpoptProblem p, const std::string& key, double value) {
  std::vector<char> k(key.begin(), key.end());
  k.push_back('\0');
  if (!AddIpoptNumOption(p, k.data(), value)) throw std::logic_error("Ipopt rejected option " + key);
}
void option(IpoptProblem p, const std::string& key, int value) {
  std::vector<char> k(key.begin(), key.end());
  k.push_back('\0');
  if (!AddIpoptIntOption(p, k.data(), value)) throw std::logic_error("Ipopt rejected option " + key);
}

SmoothStatus classify(int status) {
  switch (status) {
    case Solve_Succeeded:
      return SmoothStatus::solved;
    case Solved_To_Acceptable_Level:
      return SmoothStatus::acceptable;
    case Infeasible_Problem_Detected:
    case Restoration_Failed:
      return SmoothStatus::infeasible;
    case Maximum_Iterations_Exceeded:
      return SmoothStatus::iteration_limit;
    case Maximum_CpuTime_Exceeded:
      return SmoothStatus::time_limit;
    case Invalid_Number_Detected:
      return SmoothStatus::invalid_number;
    default:
      return SmoothStatus::failed;
  }
}

void validate_problem(const SmoothProblem& p, const std::vector<double>& x0) {
  if (!p.objective) throw std::invalid_argument("SmoothProblem.objective: no objective function given");
  const std::size_t n = x0.size();
  if (n == 0) throw std::invalid_argument("minimize_smooth: x0 is empty (no variables)");
  if (p.lower.size() != n || p.upper.size() != n) {
    throw std::invalid_argument("minimize_smooth: x0 has " + std::to_string(n) + " entries but SmoothProblem.lower has " +
                                std::to_string(p.lower.size()) + " and SmoothProblem.upper " +
                                std::to_string(p.upper.size()));
  }
  if (p.constraints > 0 && !p.constraint_values) {
    throw std::invalid_argument("SmoothProblem.constraint_values: constraints = " + std::to_string(p.constraints) +
                                " but no constraint function given");
  }
  for (std::size_t i = 0; i < n; ++i) {
    const std::string at = "[" + std::to_string(i) + "]";
    if (std::isnan(p.lower[i]) || std::isnan(p.upper[i]) || p.lower[i] > p.upper[i]) {
      throw std::invalid_argument("SmoothProblem.lower" + at + " = " + num(p.lower[i]) + " must be <= upper" + at + " = " +
                                  num(p.upper[i]));
    }
    if (!std::isfinite(x0[i])) throw std::invalid_argument("minimize_smooth: x0" + at + " = " + num(x0[i]) + " is not finite");
    if (x0[i] < p.lower[i] || x0[i] > p.upper[i]) {
      throw std::invalid_argument("minimize_smooth: x0" + at + " = " + num(x0[i]) + " lies outside [" + num(p.lower[i]) +
                                  ", " + num(p.upper[i]) + "]");
    }
  }
}

}  // namespace

void SmoothOptions::validate() const {
  if (!(tolerance > 0.0) || !std::isfinite(tolerance)) throw std::invalid_argument("SmoothOptions.tolerance: expected a finite value > 0");
  if (!(acceptable_tolerance >= tolerance) || !std::isfinite(acceptable_tolerance)) {
    throw std::invalid_argument("SmoothOptions.acceptable_tolerance: expected a finite value >= tolerance");
  }
  if (!(constraint_tolerance > 0.0) || !std::isfinite(constraint_tolerance)) {
    throw std::invalid_argument("SmoothOptions.constraint_tolerance: expected a finite value > 0");
  }
  if (max_iterations < 0) throw std::invalid_argument("SmoothOptions.max_iterations: expected >= 0");
  if (!(max_seconds > 0.0) || !std::isfinite(max_seconds)) {
    throw std::invalid_argument("SmoothOptions.max_seconds: expected a finite time > 0 [s]");
  }
  if (!(finite_difference_step > 0.0 && finite_difference_step < 0.1)) {
    throw std::invalid_argument("SmoothOptions.finite_difference_step: expected a value in (0, 0.1)");
  }
}

const char* to_string(SmoothStatus s) {
  switch (s) {
    case SmoothStatus::solved:
      return "solved";
    case SmoothStatus::acceptable:
      return "acceptable";
    case SmoothStatus::infeasible:
      return "infeasible";
    case SmoothStatus::iteration_limit:
      return "iteration_limit";
    case SmoothStatus::time_limit:
      return "time_limit";
    case SmoothStatus::constraint_violated:
      return "constraint_violated";
    case SmoothStatus::invalid_number:
      return "invalid_number";
    case SmoothStatus::failed:
      return "failed";
  }
  return "failed";
}

std::string SmoothResult::summary() const {
  std::string s = std::string("Ipopt: ") + to_string(status) + " (return status " + std::to_string(ipopt_status) + ") after " +
                  std::to_string(iterations) + " iterations, " + std::to_string(objective_evaluations) +
                  " objective evaluations; f = " + num(objective) + ", max constraint violation " + num(max_violation) +
                  ", x = [";
  for (std::size_t i = 0; i < x.size(); ++i) s += (i ? ", " : "") + num(x[i]);
  return s + "]";
}

SmoothResult minimize_smooth(const SmoothProblem& problem, const std::vector<double>& x0, const SmoothOptions& options) {
  options.validate();
  validate_problem(problem, x0);
  Context c;
  c.problem = &problem;
  c.options = &options;
  c.n = x0.size();
  c.m = problem.constraints;
  const auto clamp_inf = [](double v) { return std::max(-kIpoptInfinity, std::min(kIpoptInfinity, v)); };
  std::vector<Number> xl(c.n), xu(c.n), gl(c.m, -kIpoptInfinity), gu(c.m, 0.0);
  for (std::size_t i = 0; i < c.n; ++i) {
    xl[i] = clamp_inf(problem.lower[i]);
    xu[i] = clamp_inf(problem.upper[i]);
  }
  const auto n = static_cast<Index>(c.n), m = static_cast<Index>(c.m);
  std::unique_ptr<IpoptProblemInfo, void (*)(IpoptProblem)> nlp(
      CreateIpoptProblem(n, xl.data(), xu.data(), m, c.m ? gl.data() : nullptr, c.m ? gu.data() : nullptr, n * m, 0, 0,
                         &cb_f, &cb_g, &cb_grad, &cb_jac, &cb_hess),
      &FreeIpoptProblem);
  if (!nlp) throw std::logic_error("minimize_smooth: Ipopt refused the problem definition");
  option(nlp.get(), "print_level", 0);
  option(nlp.get(), "sb", "yes");  // no banner
  option(nlp.get(), "hessian_approximation", "limited-memory");
  option(nlp.get(), "tol", options.tolerance);
  option(nlp.get(), "acceptable_tol", options.acceptable_tolerance);
  option(nlp.get(), "constr_viol_tol", options.constraint_tolerance);
  option(nlp.get(), "acceptable_constr_viol_tol", options.constraint_tolerance);
  option(nlp.get(), "max_iter", options.max_iterations);
  option(nlp.get(), "max_cpu_time", options.max_seconds);
  // Bounds and constraints exactly as given (Ipopt relaxes them by 1e-8 by default, which the
  // re-check below would then find violated).
  option(nlp.get(), "bound_relax_factor", 0.0);
  SetIntermediateCallback(nlp.get(), &cb_iter);

  std::vector<Number> x(x0.begin(), x0.end()), g(c.m, 0.0), mult_g(c.m, 0.0), mult_l(c.n, 0.0), mult_u(c.n, 0.0);
  Number f = 0.0;
  const int status = IpoptSolve(nlp.get(), x.data(), c.m ? g.data() : nullptr, &f, c.m ? mult_g.data() : nullptr,
                                mult_l.data(), mult_u.data(), &c);
  nlp.reset();
  if (c.error) std::rethrow_exception(c.error);

  SmoothResult r;
  r.ipopt_status = status;
  r.iterations = c.iterations;
  r.status = classify(status);
  // Re-check at the returned point, projected onto the box (against round-off at a bound).
  r.x.assign(x.begin(), x.end());
  bool finite = finite_all(r.x);
  for (std::size_t i = 0; i < c.n && finite; ++i) r.x[i] = std::min(problem.upper[i], std::max(problem.lower[i], r.x[i]));
  if (finite) {
    r.objective = eval_objective(c, r.x);
    std::vector<double> gv;
    if (c.m) eval_constraints(c, r.x, gv);
    r.max_violation = 0.0;
    for (double v : gv) r.max_violation = std::max(r.max_violation, std::isfinite(v) ? v : HUGE_VAL);
    finite = std::isfinite(r.objective) && std::isfinite(r.max_violation);
  } else {
    r.objective = std::numeric_limits<double>::quiet_NaN();
    r.max_violation = HUGE_VAL;
  }
  if (!finite && r.success()) r.status = SmoothStatus::invalid_number;
  if (r.success() && r.max_violation > options.constraint_tolerance) r.status = SmoothStatus::constraint_violated;
  r.objective_evaluations = c.f_evaluations;
  r.constraint_evaluations = c.g_evaluations;
  return r;
}

}  // namespace smc::synth::tune
