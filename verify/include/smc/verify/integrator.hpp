#pragma once
// Explicit embedded Runge–Kutta 5(4) of Dormand & Prince (J. Comp. Appl. Math. 6, 1980;
// coefficients and the dense output as in Hairer, Nørsett, Wanner, Solving ODEs I, §II.5
// Table 5.2 and §II.6) with local-extrapolation, error-per-step control
//   err = ‖ h Σ e_i k_i ‖_rms,  scaled by atol + rtol · max(|x_n|, |x_{n+1}|),
//   h_new = h · clamp(0.9 · err^(−1/5), 0.2, 5),
// for plants with delayed terms (history of the dense output, see state_history.hpp) and
// event functions located on the dense output by the Illinois variant of regula falsi.
// The command is held constant on every advance_to() interval (zero-order hold).
#include "smc/verify/plant.hpp"
#include "smc/verify/signal.hpp"
#include "smc/verify/state_history.hpp"

#include <Eigen/Dense>
#include <cstddef>
#include <functional>
#include <limits>
#include <set>
#include <string>
#include <vector>

namespace smc::verify {

/// Which integrator the closed loop uses (closed_loop.hpp).
enum class IntegrationMethod {
  dormand_prince,  ///< explicit 5(4), events and delays (this header)
  tr_bdf2,         ///< implicit, L-stable, for stiff plants without delays or events
                   ///< (implicit_integrator.hpp)
};
const char* to_string(IntegrationMethod method);

struct IntegratorOptions {
  IntegrationMethod method = IntegrationMethod::dormand_prince;
  double relative_tolerance = 1e-7;  ///< per-step relative error target; smaller = slower
  double absolute_tolerance = 1e-9;  ///< per-step absolute error target (state units)
  double initial_step = 0.0;         ///< [s]; 0 = automatic (Hairer's starting-step estimate)
  double max_step = std::numeric_limits<double>::infinity();  ///< [s] cap on every step
  double min_step = 1e-13;           ///< [s] below this the run stops (step_size_too_small)
  double event_time_tolerance = 1e-11;  ///< [s] width of the final bracket of an event time
  std::size_t breakpoint_levels = 5;   ///< propagation depth of Plant::tracked_delays() breakpoints
  std::size_t event_probes_per_step = 4;  ///< dense-output points scanned for sign changes per step
  std::size_t max_steps_per_interval = 1000000;  ///< accepted+rejected steps per advance_to
  std::size_t max_events_per_interval = 10000;   ///< guards against Zeno event chains
  void validate() const;  ///< throws std::invalid_argument naming the field
};

enum class IntegrationStatus {
  not_started,
  success,
  step_size_too_small,  ///< error control demanded h < min_step (stiff or singular)
  too_many_steps,
  too_many_events,
  non_finite_state,     ///< the derivative produced NaN/inf at every step size tried
};
const char* to_string(IntegrationStatus status);
inline bool is_usable(IntegrationStatus s) { return s == IntegrationStatus::success; }

struct IntegrationStats {
  std::size_t accepted_steps = 0;
  std::size_t rejected_steps = 0;
  std::size_t derivative_evaluations = 0;
  std::size_t event_function_evaluations = 0;
  std::size_t events = 0;
  double smallest_step = std::numeric_limits<double>::infinity();
  double largest_step = 0.0;
  std::string summary() const;
};

/// One located event.
struct EventRecord {
  double time = 0.0;
  std::size_t index = 0;
  CrossingDirection direction = CrossingDirection::rising;
};

class DormandPrinceIntegrator {
 public:
  /// Observer called after every accepted step and after every event with (t, x).
  using StepObserver = std::function<void(double t, const Eigen::VectorXd& x)>;

  /// The plant must outlive the integrator. Throws if options are invalid.
  DormandPrinceIntegrator(Plant& plant, IntegratorOptions options);

  /// Starts at (t0, x0) with the plant's initial history before t0. The history keeps
  /// plant.max_delay() + extra_retention seconds of the past. Throws std::invalid_argument
  /// for a wrong size or a non-finite value.
  void initialize(double t0, const Eigen::VectorXd& x0, double extra_retention = 0.0);

  /// Integrates from time() to t_end with the command u held constant and disturbance
  /// d(t). Events inside are located and handed to the plant. On failure the state stays
  /// at the last good time and the status says why.
  IntegrationStatus advance_to(double t_end, const Eigen::VectorXd& u, const Signal& disturbance);

  double time() const { return t_; }
  const Eigen::VectorXd& state() const { return x_; }
  const StateHistory& history() const { return history_; }
  const IntegrationStats& stats() const { return stats_; }
  const std::vector<EventRecord>& events() const { return events_; }
  const IntegratorOptions& options() const { return options_; }
  void set_step_observer(StepObserver observer) { observer_ = std::move(observer); }

 private:
  void derivative(double t, const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> dxdt);
  void event_values(double t, const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> g);
  double initial_step_size(double t_end);
  bool take_step(double h, double& error_norm);
  // Returns true if an event was located in the step just pushed (then t_, x_ updated).
  bool locate_events(double t_step_end);
  void fire(std::size_t index, CrossingDirection direction);
  void refresh_signs();
  bool check_input_jump_events();
  void add_breakpoint_source(double t);

  Plant* plant_;
  IntegratorOptions options_;
  StateHistory history_;
  IntegrationStats stats_;
  std::vector<EventRecord> events_;
  StepObserver observer_;

  double t_ = 0.0;
  Eigen::VectorXd x_;
  double h_ = 0.0;  // proposed next step
  bool initialized_ = false;
  bool signs_known_ = false;

  // Held inputs of the current interval.
  Eigen::VectorXd u_;
  const Signal* disturbance_ = nullptr;

  // Work space.
  Eigen::Matrix<double, Eigen::Dynamic, 7> k_;
  Eigen::VectorXd x_stage_, x_new_, err_, g_now_, g_new_, g_probe_, x_probe_;
  Eigen::VectorXi sign_ref_;
  std::size_t events_this_interval_ = 0;
  std::vector<double> tracked_delays_;
  std::set<double> breakpoints_;  // pending propagated discontinuities > t_
};

}  // namespace smc::verify
