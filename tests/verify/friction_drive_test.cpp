// The friction drive of seed 002 in closed loop: the stiff LuGre contact integrated by
// TR-BDF2 (convergence against the explicit integrator in slip and in stick), the three laws
// of the paper, the disturbance regimes and the Lyapunov functions of Thm 1/2.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "smc/models/friction_drive/disturbance_regime.hpp"
#include "smc/models/friction/lugre.hpp"
#include "smc/models/friction_drive/dynamics.hpp"
#include "smc/verify/closed_loop.hpp"
#include "smc/verify/friction_drive_controllers.hpp"
#include "smc/verify/friction_drive_plant.hpp"
#include "smc/verify/implicit_integrator.hpp"

namespace smc::verify {
namespace {

using models::FrictionDriveParameters;
using runtime::FrictionDriveGains;
using runtime::FrictionDriveLaw;

FrictionDriveGains paper_gains(FrictionDriveLaw law) {
  FrictionDriveGains g;
  g.law = law;
  g.k = 0.1;
  g.kp = law == FrictionDriveLaw::robust ? 0.5 : 0.0;
  g.ki = law == FrictionDriveLaw::robust ? 0.5 : 0.0;
  g.master_radius = 0.3;
  g.slave_radius = 0.5;
  g.ts = 1e-3;
  g.u_max = law == FrictionDriveLaw::kinematic ? 100.0 : 20.0;
  return g;
}

Scenario speed_scenario(double duration, double torque) {
  Scenario s;
  s.name = "speed";
  s.duration = duration;
  s.reference = Signal::constant(2.0);
  s.disturbance = Signal::constant(torque);
  s.record_interval = 1e-2;
  return s;
}

ClosedLoopOptions stiff_options() {
  ClosedLoopOptions o;
  o.integrator.method = IntegrationMethod::tr_bdf2;
  o.integrator.relative_tolerance = 1e-6;
  o.integrator.absolute_tolerance = 1e-8;
  return o;
}

double tail_max_abs(const std::vector<double>& v, double fraction) {
  const auto start = static_cast<std::ptrdiff_t>(static_cast<double>(v.size()) * (1.0 - fraction));
  double m = 0.0;
  for (auto it = v.begin() + start; it != v.end(); ++it) m = std::max(m, std::abs(*it));
  return m;
}

const std::vector<double>& state(const SimulationResult& r, std::size_t i) { return r.series.states[i]; }


/// A constant master command (open loop), for the contact tests.
class ConstantCommand : public SampledController {
 public:
  explicit ConstantCommand(double value) : value_(value) {}
  double sample_period() const override { return 0.05; }
  std::size_t command_size() const override { return 1; }
  void reset() override {}
  Eigen::VectorXd step(const Eigen::VectorXd&, double, double) override { return Eigen::VectorXd::Constant(1, value_); }

 private:
  double value_;
};

/// Friction force (output 2) along an open-loop run of the kinematic plant.
struct ForceRun {
  std::vector<double> force, sliding_velocity;
  std::size_t evaluations = 0;
};
ForceRun force_run(double master_speed, double torque, double duration, IntegrationMethod method, double rtol,
                   const std::string& parameter_set = "") {
  FrictionDriveKinematicPlant plant;
  ConstantCommand command(master_speed);
  Scenario s = speed_scenario(duration, torque);
  s.parameter_set = parameter_set;
  s.record_interval = 0.05;
  ClosedLoopOptions o;
  o.integrator.method = method;
  o.integrator.relative_tolerance = rtol;
  o.integrator.absolute_tolerance = rtol * 1e-2;
  const SimulationResult r = simulate(plant, command, s, o);
  EXPECT_TRUE(r.ok()) << r.summary();
  ForceRun out;
  const models::FrictionDriveParameters p = models::FrictionDriveParameters::named(parameter_set);
  for (std::size_t k = 0; k < r.series.size(); ++k) {
    const double v = models::friction_drive_sliding_velocity(p, r.series.states[0][k], master_speed);
    out.force.push_back(models::friction_drive_contact(p, r.series.states[1][k], v).force);
    out.sliding_velocity.push_back(v);
  }
  out.evaluations = r.integration.derivative_evaluations;
  return out;
}

double max_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double m = 0.0;
  for (std::size_t k = 0; k < std::min(a.size(), b.size()); ++k) m = std::max(m, std::abs(a[k] - b[k]));
  return m;
}

// Slip: a braking torque beyond r F_C keeps the contact slipping (ṽ → −∞ slowly), so F must
// follow the Stribeck curve −g(ṽ). Stick: |τ| < r F_C, the slave locks to ρ ω1 / r and
// F → τ/r with ṽ → 0. In both, TR-BDF2 converges to the explicit Dormand–Prince answer at
// tight tolerance as its own tolerance shrinks.
TEST(FrictionDriveContact, TrBdf2ConvergesToTheForceInSlipAndInStick) {
  const FrictionDriveParameters p;
  struct Case {
    const char* name;
    double master_speed, torque;
  };
  for (const Case c : {Case{"slip", 10.0, -2.0}, Case{"stick", 4.0, -1.0}}) {
    const ForceRun reference = force_run(c.master_speed, c.torque, 3.0, IntegrationMethod::dormand_prince, 1e-11);
    double previous = std::numeric_limits<double>::infinity();
    for (double rtol : {1e-4, 1e-6, 1e-8}) {
      const ForceRun run = force_run(c.master_speed, c.torque, 3.0, IntegrationMethod::tr_bdf2, rtol);
      const double error = max_difference(run.force, reference.force);
      std::printf("%s rtol %g: max |F - F_ref| = %.3g N, %zu evaluations\n", c.name, rtol, error, run.evaluations);
      // Converging, or already at the agreement floor of the two integrators.
      EXPECT_TRUE(error < 0.5 * previous || error < 1e-7) << c.name << " rtol " << rtol << ": " << error;
      previous = error;
    }
    EXPECT_LT(previous, 1e-4) << c.name;
    const double v_end = reference.sliding_velocity.back();
    const double f_end = reference.force.back();
    if (std::string(c.name) == "slip") {
      EXPECT_LT(v_end, -1.0);
      EXPECT_NEAR(f_end, -models::friction::lugre_stribeck_level(v_end, p.lugre()), 1e-6);
    } else {
      EXPECT_NEAR(v_end, 0.0, 1e-6);
      EXPECT_NEAR(f_end, c.torque / p.slave_radius, 1e-6);
    }
  }
}

// The printed damping σ1 = 0.797 s makes the contact stiff: TR-BDF2 needs far fewer
// evaluations than the explicit method for the same force.
TEST(FrictionDriveContact, StiffVariantIsCheapForTrBdf2) {
  const char* stiff = "seed-002-printed-damping";
  const ForceRun reference = force_run(4.0, -1.0, 2.0, IntegrationMethod::dormand_prince, 1e-10, stiff);
  const ForceRun implicit = force_run(4.0, -1.0, 2.0, IntegrationMethod::tr_bdf2, 1e-6, stiff);
  const ForceRun explicit_ = force_run(4.0, -1.0, 2.0, IntegrationMethod::dormand_prince, 1e-6, stiff);
  const double implicit_error = max_difference(implicit.force, reference.force);
  const double explicit_error = max_difference(explicit_.force, reference.force);
  std::printf("stiff variant: TR-BDF2 %zu evaluations (max |dF| %.3g N), Dormand-Prince %zu (%.3g N)\n",
              implicit.evaluations, implicit_error, explicit_.evaluations, explicit_error);
  EXPECT_LT(implicit_error, 1e-3);
  EXPECT_LT(5 * implicit.evaluations, explicit_.evaluations);
}

TEST(FrictionDriveLoop, MasterSlaveLawReachesTheTargetAndTheFrictionVanishes) {
  FrictionDrivePlant plant;
  FrictionDriveLoop loop(paper_gains(FrictionDriveLaw::master_slave));
  const SimulationResult r = simulate(plant, loop, speed_scenario(40.0, 0.0), stiff_options());
  ASSERT_TRUE(r.ok()) << r.summary();
  std::printf("%s\n", r.summary().c_str());
  std::vector<double> e;
  for (double w : state(r, 0)) e.push_back(w - 2.0);
  EXPECT_LT(tail_max_abs(e, 0.1), 1e-3);
  EXPECT_LT(tail_max_abs(state(r, 2), 0.1), 1e-3);
}

TEST(FrictionDriveLoop, KinematicLawReachesTheTarget) {
  FrictionDriveKinematicPlant plant;
  FrictionDriveLoop loop(paper_gains(FrictionDriveLaw::kinematic));
  const SimulationResult r = simulate(plant, loop, speed_scenario(10.0, 0.0), stiff_options());
  ASSERT_TRUE(r.ok()) << r.summary();
  std::printf("%s\n", r.summary().c_str());
  std::vector<double> e;
  for (double w : state(r, 0)) e.push_back(w - 2.0);
  EXPECT_LT(tail_max_abs(e, 0.1), 1e-3);
  EXPECT_LT(tail_max_abs(state(r, 1), 0.1), 1e-3);
}

TEST(FrictionDriveLoop, RobustLawRejectsTheTorque) {
  FrictionDrivePlant plant;
  FrictionDriveLoop loop(paper_gains(FrictionDriveLaw::robust));
  const SimulationResult r = simulate(plant, loop, speed_scenario(60.0, 1.0), stiff_options());
  ASSERT_TRUE(r.ok()) << r.summary();
  std::printf("%s\n", r.summary().c_str());
  std::vector<double> e, dz;
  for (double w : state(r, 0)) e.push_back(w - 2.0);
  for (double z : state(r, 2)) dz.push_back(z - 2.0);
  EXPECT_LT(tail_max_abs(e, 0.1), 1e-3);
  EXPECT_LT(tail_max_abs(dz, 0.1), 1e-3);
}

}  // namespace
}  // namespace smc::verify

namespace smc::verify {
namespace {

/// Prothero–Robinson: ẋ = −λ (x − cos t) − sin t, x(0) = 1, exact x = cos t, λ = 1e6.
class ProtheroRobinson : public Plant {
 public:
  std::size_t state_size() const override { return 1; }
  std::size_t input_size() const override { return 1; }
  Eigen::VectorXd initial_state() const override { return Eigen::VectorXd::Constant(1, 1.0); }
  void derivative(double t, const Eigen::VectorXd& x, const Eigen::VectorXd&, double, const PastStates&,
                  Eigen::Ref<Eigen::VectorXd> dxdt) const override {
    dxdt(0) = -1e6 * (x(0) - std::cos(t)) - std::sin(t);
  }
};

class DelayedPlant : public ProtheroRobinson {
 public:
  double max_delay() const override { return 0.1; }
};

TEST(TrBdf2Integrator, StiffProblemAccurateWithStepsFarBeyondTheExplicitLimit) {
  ProtheroRobinson plant;
  IntegratorOptions o;
  o.relative_tolerance = 1e-6;
  o.absolute_tolerance = 1e-9;
  TrBdf2Integrator integrator(plant, o);
  integrator.initialize(0.0, plant.initial_state());
  const Signal zero = Signal::constant(0.0);
  ASSERT_EQ(integrator.advance_to(10.0, Eigen::VectorXd::Zero(1), zero), IntegrationStatus::success);
  EXPECT_NEAR(integrator.state()(0), std::cos(10.0), 1e-6);
  // An explicit method is stable only for h < ~3.3e-6 here; TR-BDF2 takes steps ≫ that.
  EXPECT_GT(integrator.stats().largest_step, 1e-2);
  EXPECT_LT(integrator.stats().accepted_steps, 5000u);
}

TEST(TrBdf2Integrator, RefusesPlantsWithDelays) {
  DelayedPlant plant;
  EXPECT_THROW(TrBdf2Integrator(plant, IntegratorOptions{}), std::invalid_argument);
}

Scenario regime_scenario(double torque, bool kick) {
  Scenario s = speed_scenario(80.0, torque);
  if (kick) s.disturbance = Signal::steps(torque, {40.0, 40.5}, {torque + 5.0, torque});
  return s;
}

/// Runs the robust law against τ (optionally kicked at t = 40 s); true if it ends on target.
bool ends_on_target(double torque, bool kick, double* final_force = nullptr) {
  FrictionDrivePlant plant;
  FrictionDriveLoop loop(paper_gains(FrictionDriveLaw::robust));
  const SimulationResult r = simulate(plant, loop, regime_scenario(torque, kick), stiff_options());
  EXPECT_TRUE(r.ok()) << r.summary();
  if (final_force != nullptr) *final_force = r.series.states[2].back();
  return std::abs(r.series.states[0].back() - 2.0) < 1e-3;
}

// The three regimes of the spec, predicted from the parameters and shown by simulation.
TEST(FrictionDriveRegimes, PredictionMatchesSimulation) {
  const FrictionDriveParameters p;
  using models::FrictionDriveRegime;
  EXPECT_EQ(models::friction_drive_regime(p, 1.0), FrictionDriveRegime::recovering);
  EXPECT_EQ(models::friction_drive_regime(p, 1.6), FrictionDriveRegime::bistable);
  EXPECT_EQ(models::friction_drive_regime(p, 2.1), FrictionDriveRegime::no_equilibrium);
  double force = 0.0;
  EXPECT_TRUE(ends_on_target(1.0, false, &force));
  EXPECT_NEAR(force, 2.0, 1e-3);
  EXPECT_TRUE(ends_on_target(1.0, true));  // recovers from the kick
  EXPECT_TRUE(ends_on_target(1.6, false, &force));
  EXPECT_NEAR(force, 3.2, 1e-3);
  EXPECT_FALSE(ends_on_target(1.6, true));  // bistable: the kick makes it slip for good
  EXPECT_FALSE(ends_on_target(2.1, false));  // no equilibrium
}

TEST(FrictionDriveLyapunov, TheoremFunctionsDoNotIncreaseAlongTrajectories) {
  const FrictionDriveParameters p;
  {
    FrictionDriveKinematicPlant plant;
    FrictionDriveLoop loop(paper_gains(FrictionDriveLaw::kinematic));
    Scenario s = speed_scenario(10.0, 0.0);
    s.record_interval = 1e-3;
    const SimulationResult r = simulate(plant, loop, s, stiff_options());
    ASSERT_TRUE(r.ok());
    std::vector<double> v;
    for (std::size_t k = 0; k < r.series.size(); ++k) {
      v.push_back(friction_drive_kinematic_lyapunov(p, 0.1, r.series.states[0][k], 2.0, r.series.states[1][k]));
    }
    const LyapunovCheck c = check_lyapunov_non_increasing(r.series.time, v);
    std::printf("Thm 1: V %.3g -> %.3g, largest rise %.3g at %.3g s\n", c.initial, c.final, c.largest_rise, c.rise_time);
    EXPECT_TRUE(c.holds(1e-6));
    EXPECT_LT(c.final, 1e-6 * c.initial);
  }
  {
    FrictionDrivePlant plant;
    FrictionDriveLoop loop(paper_gains(FrictionDriveLaw::master_slave));
    Scenario s = speed_scenario(40.0, 0.0);
    s.record_interval = 1e-3;
    const SimulationResult r = simulate(plant, loop, s, stiff_options());
    ASSERT_TRUE(r.ok());
    std::vector<double> v;
    for (std::size_t k = 0; k < r.series.size(); ++k) {
      v.push_back(friction_drive_master_slave_lyapunov(p, r.series.states[0][k], r.series.states[1][k], 2.0,
                                                       r.series.states[2][k]));
    }
    const LyapunovCheck c = check_lyapunov_non_increasing(r.series.time, v);
    std::printf("Thm 2: V %.3g -> %.3g, largest rise %.3g at %.3g s\n", c.initial, c.final, c.largest_rise, c.rise_time);
    EXPECT_TRUE(c.holds(1e-6));
    EXPECT_LT(c.final, 1e-3 * c.initial);
  }
  // A rising sequence is caught.
  EXPECT_FALSE(check_lyapunov_non_increasing({0.0, 1.0, 2.0}, {1.0, 0.5, 0.7}).holds(0.1));
}

}  // namespace
}  // namespace smc::verify
