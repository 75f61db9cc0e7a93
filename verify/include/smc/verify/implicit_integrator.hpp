#pragma once
// TR-BDF2: an implicit, L-stable, one-step method of order 2 with an embedded order-3 error
// estimate, for stiff plants (the LuGre bristle state at realistic stiffness, seed 002).
// Bank et al., "Transient simulation of silicon devices and circuits", IEEE Trans. CAD 4
// (1985); the embedded pair and step control of Hosea & Shampine, "Analysis and
// implementation of TR-BDF2", Appl. Numer. Math. 20 (1996). As a singly diagonally
// implicit Runge–Kutta method with γ = 2 − √2, d = γ/2, w = √2/4:
//   c = (0, γ, 1),  A = [0 0 0; d d 0; w w d],  b = (w, w, d)  (stiffly accurate),
//   b̂ = ((1 − w)/3, (3w + 1)/3, d/3)  (order 3, for the error estimate),
// i.e. a trapezoidal step to t + γh followed by a BDF2 step to t + h. Both implicit stages
// have the same matrix M = I − d h J, factorised once per step (J by forward differences,
// the plants here are small). The error estimate h Σ (b − b̂)_i k_i is filtered by M⁻¹
// (as Radau5 does, Hairer & Wanner, Solving ODEs II, §IV.8), which keeps it bounded on the
// stiff components, then controlled like the explicit integrator:
//   err = ‖M⁻¹ h Σ (b − b̂)_i k_i‖_rms, scaled by atol + rtol · max(|x_n|, |x_{n+1}|),
//   h_new = h · clamp(0.9 · err^(−1/3), 0.2, 5).
// A stage whose simplified Newton iteration does not converge in `kMaxNewtonIterations`
// rejects the step with h/4. Supports the closed loop's plants without delayed terms and
// without event functions (the constructor throws otherwise).
#include "smc/verify/integrator.hpp"
#include "smc/verify/plant.hpp"
#include "smc/verify/signal.hpp"
#include "smc/verify/state_history.hpp"

#include <Eigen/Dense>
#include <functional>
#include <vector>

namespace smc::verify {

class TrBdf2Integrator {
 public:
  using StepObserver = std::function<void(double t, const Eigen::VectorXd& x)>;
  static constexpr int kMaxNewtonIterations = 8;

  /// The plant must outlive the integrator. Throws std::invalid_argument if the options are
  /// invalid or the plant declares delayed terms or event functions.
  TrBdf2Integrator(Plant& plant, IntegratorOptions options);
  /// Starts at (t0, x0). The history holds only the present state (no delayed terms).
  void initialize(double t0, const Eigen::VectorXd& x0, double extra_retention = 0.0);
  /// Integrates from time() to t_end with the command u held and disturbance d(t).
  IntegrationStatus advance_to(double t_end, const Eigen::VectorXd& u, const Signal& disturbance);

  double time() const { return t_; }
  const Eigen::VectorXd& state() const { return x_; }
  const StateHistory& history() const { return history_; }
  const IntegrationStats& stats() const { return stats_; }
  const std::vector<EventRecord>& events() const { return events_; }  ///< always empty
  const IntegratorOptions& options() const { return options_; }
  void set_step_observer(StepObserver observer) { observer_ = std::move(observer); }

 private:
  void derivative(double t, const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> dxdt);
  /// Solves y = base + d h f(t, y) from the predictor in y; false if Newton fails.
  bool solve_stage(double t, const Eigen::VectorXd& base, Eigen::VectorXd& y, Eigen::VectorXd& fy);
  double weighted_rms(const Eigen::VectorXd& v, const Eigen::VectorXd& a, const Eigen::VectorXd& b) const;
  bool take_step(double h, double& error_norm);

  Plant* plant_;
  IntegratorOptions options_;
  StateHistory history_;
  IntegrationStats stats_;
  std::vector<EventRecord> events_;
  StepObserver observer_;
  double t_ = 0.0;
  double h_ = 0.0;
  double h_stage_ = 0.0;  // the step size of the stage being solved
  bool initialized_ = false;
  Eigen::VectorXd x_, u_, f0_, f1_, f2_, z1_, x_new_, base_, residual_, err_, fd_;
  Eigen::MatrixXd jacobian_;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
  const Signal* disturbance_ = nullptr;
};

}  // namespace smc::verify
