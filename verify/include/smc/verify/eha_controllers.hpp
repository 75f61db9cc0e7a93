#pragma once
// Closed-loop adapters of the seed-001 controllers (runtime/discrete_smc.hpp,
// runtime/scheduled_proportional.hpp) in the simulator's SampledController interface, and
// the map from the EHA parameters to the discrete SMC's nominal model.
//
// The discrete SMC needs the reference state xd = (r, ṙ, r̈) at t_k and t_k + Ts: the loop
// holds the scenario's reference Signal and evaluates value/slope/curvature (exact for
// ramps and sinusoids; steps contribute no impulse, as in the paper's step responses).
// Measurement = the plant outputs (position, velocity, acceleration) of eha_plants.hpp.
#include "smc/models/eha/parameters.hpp"
#include "smc/runtime/discrete_smc.hpp"
#include "smc/runtime/scheduled_proportional.hpp"
#include "smc/verify/sampled_controller.hpp"
#include "smc/verify/signal.hpp"

#include <string>
#include <vector>

namespace smc::verify {

/// The seed-001 design quantities of the discrete SMC that do not come from the model.
struct EhaSmcDesign {
  double c1 = 0.0, c2 = 0.0;  ///< surface C = [c1, c2, 1]
  double beta = 1.0;          ///< gain margin, 1 ≤ β < √3
  double sigma = 0.0;         ///< Σ [m/s²]
  double epsilon = 0.0;       ///< ε [m/s²]
  double gamma = 1.0;         ///< layer factor
  double u_max = 0.0;         ///< pump speed limit [rad/s]
  double phi_initial = 1.0;   ///< φ(0) [m/s²]
  /// g = b̂3 (Ts + Ts² c2/2 + Ts³ c1/6) (exact ZOH response of S to u through the chain of
  /// integrators) instead of the forward-difference g = Ts b̂3.
  bool exact_input_gain = false;
};

/// Runtime gains of the discrete SMC for the EHA model (11) with `parameters` (nominal
/// drift coefficients f̂3, b̂3, Ts = parameters.sample_period) and the design quantities.
/// f_x3 = −(a2 V0 + M βe CT)/(M V0), f_x2 = −(2A² + a2 CT) βe/(M V0), f_x2x3 = −2 a1/M,
/// f_x2x2 = −βe CT a1/(M V0), f_0 = −βe CT a3/(M V0), b̂3 = 2 A Dp βe/(M V0).
runtime::DiscreteSmcGains eha_discrete_smc_gains(const models::EhaParameters& parameters, const EhaSmcDesign& design);

class EhaDiscreteSmcLoop : public SampledController {
 public:
  /// Throws std::invalid_argument with the runtime's status name when the gains are invalid.
  EhaDiscreteSmcLoop(const runtime::DiscreteSmcGains& gains, Signal reference);
  double sample_period() const override { return controller_.gains().ts; }
  std::size_t command_size() const override { return 1; }
  void reset() override { controller_.reset(); }
  Eigen::VectorXd step(const Eigen::VectorXd& measurement, double reference, double t) override;
  /// "S", "phi" (the width used), "p_hat", "saturated" (0/1).
  std::vector<std::string> signal_names() const override;
  Eigen::VectorXd signals() const override;
  const runtime::DiscreteSmc& controller() const { return controller_; }
  /// Samples whose command was clipped to ±u_max since reset.
  std::size_t saturated_samples() const { return saturated_samples_; }

 private:
  runtime::DiscreteSmc controller_;
  Signal reference_;
  std::size_t saturated_samples_ = 0;
};

class EhaSpcLoop : public SampledController {
 public:
  EhaSpcLoop(const runtime::ScheduledProportionalGains& gains, double sample_period);
  double sample_period() const override { return ts_; }
  std::size_t command_size() const override { return 1; }
  void reset() override { controller_.reset(); }
  Eigen::VectorXd step(const Eigen::VectorXd& measurement, double reference, double t) override;

 private:
  runtime::ScheduledProportional controller_;
  double ts_ = 0.0;
};

}  // namespace smc::verify
