#pragma once
// Smooth nonlinear programs for tuning (synth/tune), solved by Ipopt (interior point, filter
// line search; A. Wächter and L. T. Biegler, "On the implementation of an interior-point
// filter line-search algorithm for large-scale nonlinear programming", Math. Prog. 106, 2006):
//
//     minimise f(x)  subject to  g_j(x) ≤ 0 (j = 1..m),  lower ≤ x ≤ upper.
//
// f and g must be twice continuously differentiable where they are evaluated. Gradients are
// the user's or central finite differences (one-sided at a bound); the Hessian of the
// Lagrangian is Ipopt's limited-memory (L-BFGS) approximation, so no second derivatives are
// needed. A non-finite f or g at a trial point (e.g. outside the function's domain) is
// reported to Ipopt as an evaluation error, which makes the line search shorten the step.
// Ipopt prints nothing (print_level 0, no banner). Success is never taken from Ipopt alone:
// the returned x is projected onto the box and f and every g_j are re-evaluated there; the
// result is solved/acceptable only if Ipopt said so AND the re-checked constraints hold.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace smc::synth::tune {

struct SmoothProblem {
  /// Box bounds (size n; ±HUGE_VAL for none). lower ≤ upper.
  std::vector<double> lower, upper;
  /// f(x) (required).
  std::function<double(const std::vector<double>& x)> objective;
  /// ∇f(x) into grad (size n); empty: central finite differences.
  std::function<void(const std::vector<double>& x, std::vector<double>& grad)> gradient;
  /// Number of inequality constraints m.
  std::size_t constraints = 0;
  /// g(x) into g (size m), each g_j(x) ≤ 0 required; needed when m > 0.
  std::function<void(const std::vector<double>& x, std::vector<double>& g)> constraint_values;
  /// ∂g/∂x into jac, row-major m × n (jac[j n + i] = ∂g_j/∂x_i); empty: finite differences.
  std::function<void(const std::vector<double>& x, std::vector<double>& jac)> constraint_jacobian;
};

struct SmoothOptions {
  double tolerance = 1e-8;             ///< Ipopt tol (scaled KKT error)
  double acceptable_tolerance = 1e-6;  ///< Ipopt acceptable_tol
  double constraint_tolerance = 1e-8;  ///< max g_j (and box violation) accepted, also Ipopt constr_viol_tol
  int max_iterations = 200;            ///< Ipopt max_iter (≥ 0)
  double max_seconds = 60.0;           ///< Ipopt max_cpu_time
  double finite_difference_step = 1e-6;  ///< relative step h_i = step × max(1, |x_i|)
  /// Throws std::invalid_argument "SmoothOptions.<field>: …".
  void validate() const;
};

enum class SmoothStatus {
  solved,               ///< Ipopt converged to tolerance, constraints re-checked
  acceptable,           ///< Ipopt's acceptable level, constraints re-checked
  infeasible,           ///< Ipopt detected local infeasibility (or its restoration failed)
  iteration_limit,      ///< max_iterations reached
  time_limit,           ///< max_seconds reached
  constraint_violated,  ///< Ipopt claimed convergence but the re-check found a violated constraint
  invalid_number,       ///< NaN/Inf in f, g or a derivative where Ipopt could not recover
  failed,               ///< any other Ipopt outcome (step computation, too few degrees of freedom, …)
};
const char* to_string(SmoothStatus s);

struct SmoothResult {
  SmoothStatus status = SmoothStatus::failed;
  int ipopt_status = 0;          ///< Ipopt's ApplicationReturnStatus
  std::vector<double> x;         ///< the returned point (projected onto the box)
  double objective = 0.0;        ///< f(x), re-evaluated
  double max_violation = 0.0;    ///< max(0, max_j g_j(x), box violation), re-evaluated
  int iterations = 0;
  std::size_t objective_evaluations = 0, constraint_evaluations = 0;
  /// solved or acceptable (and therefore re-checked).
  bool success() const { return status == SmoothStatus::solved || status == SmoothStatus::acceptable; }
  std::string summary() const;
};

/// Solves the problem from x0. Throws std::invalid_argument for a usage error: a missing
/// objective or constraint function, a dimension mismatch (bounds, x0), lower > upper, x0
/// outside the box or non-finite, invalid options. Exceptions thrown by the user's functions
/// propagate (after Ipopt has been stopped and freed).
SmoothResult minimize_smooth(const SmoothProblem& problem, const std::vector<double>& x0,
                             const SmoothOptions& options = {});

}  // namespace smc::synth::tune
