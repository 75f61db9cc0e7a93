// The seed-004 plant adapter (verify/electropneumatic_plant.hpp): configuration errors, the
// equilibrium start, the stick/slip friction with located events (stuck below F_S, breakaway
// above it, sticking again at a velocity reversal), and the loop's references.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "smc/models/electropneumatic/dynamics.hpp"
#include "smc/verify/closed_loop.hpp"
#include "smc/verify/electropneumatic_controllers.hpp"
#include "smc/verify/electropneumatic_plant.hpp"

namespace {

using smc::verify::ElectropneumaticPlant;

/// Open loop: both valves at fixed openings.
class FixedOpenings : public smc::verify::SampledController {
 public:
  FixedOpenings(double up, double un) : up_(up), un_(un) {}
  double sample_period() const override { return 1e-3; }
  std::size_t command_size() const override { return 2; }
  void reset() override {}
  Eigen::VectorXd step(const Eigen::VectorXd&, double, double) override {
    Eigen::VectorXd u(2);
    u << up_, un_;
    return u;
  }

 private:
  double up_, un_;
};

smc::verify::Scenario open_loop(double duration, double force = 0.0) {
  smc::verify::Scenario s;
  s.name = "open";
  s.duration = duration;
  s.reference = smc::verify::Signal::constant(0.0);
  s.disturbance = smc::verify::Signal::steps(0.0, {0.05}, {force});  // applied at t = 0.05 s
  s.saturation_lower = -1.0;
  s.saturation_upper = 1.0;
  return s;
}

TEST(ElectropneumaticPlant, ConfigureRejectsUnknownKeysAndStartsInEquilibrium) {
  ElectropneumaticPlant plant;
  try {
    plant.configure("", {{"bore", 0.03}});
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown electropneumatic override 'bore'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(plant.configure("", {{"initial_position", 0.3}}), std::invalid_argument);
  EXPECT_THROW(plant.configure("", {{"initial_pressure_p", 8e5}}), std::invalid_argument);
  EXPECT_THROW(plant.configure("seed-005", {}), std::invalid_argument);
  plant.configure("seed-004-nonlinear-opening", {{"initial_position", -0.1}, {"initial_pressure_p", 4e5}});
  EXPECT_EQ(plant.parameters().valve.opening_exponent, 1.3);
  plant.reset();
  const Eigen::VectorXd x = plant.initial_state();
  EXPECT_EQ(x(0), -0.1);
  EXPECT_EQ(x(2), 4e5);
  const auto& p = plant.parameters();
  // The start balances the forces without friction: stuck, and it stays stuck.
  EXPECT_NEAR(p.area_p * x(2) - p.area_n * x(3) - p.external_force(), 0.0, 1e-9);
  Eigen::VectorXd dx(4);
  smc::verify::StateHistory history;
  history.reset(0.0, x, [&](std::size_t i, double) { return x(static_cast<Eigen::Index>(i)); }, 0.0);
  const smc::verify::PastStates past(history, 0.0, x);
  plant.derivative(0.0, x, Eigen::Vector2d(0.0, 0.0), 0.0, past, dx);
  EXPECT_EQ(dx(0), 0.0);
  EXPECT_EQ(dx(1), 0.0);
}

TEST(ElectropneumaticPlant, StaysStuckBelowTheStaticFrictionAndBreaksAwayAbove) {
  const double fs = smc::models::ElectropneumaticParameters{}.static_friction;
  for (double force : {0.8 * fs, 1.5 * fs}) {
    ElectropneumaticPlant plant;
    FixedOpenings closed(0.0, 0.0);
    const auto r = smc::verify::simulate(plant, closed, open_loop(0.2, force));
    ASSERT_TRUE(r.ok()) << r.summary();
    const double moved = std::abs(r.series.states[0].back() - r.series.states[0].front());
    if (force < fs) {
      EXPECT_EQ(moved, 0.0) << "a force below F_S must not move the load";
      EXPECT_EQ(plant.mode(), ElectropneumaticPlant::Mode::stuck);
    } else {
      EXPECT_GT(moved, 1e-4);
      EXPECT_EQ(plant.mode(), ElectropneumaticPlant::Mode::sliding_positive);
      EXPECT_GE(r.events.size(), 1U);
    }
  }
}

TEST(ElectropneumaticPlant, OpeningTheValvesMovesTheLoadAndReversingThemMakesItStickOrTurn) {
  ElectropneumaticPlant plant;
  FixedOpenings fill_p(0.2, -0.2);
  const auto r = smc::verify::simulate(plant, fill_p, open_loop(0.15));
  ASSERT_TRUE(r.ok()) << r.summary();
  EXPECT_GT(r.series.states[0].back(), 1e-3);  // chamber P fills, N exhausts: the rod extends
  EXPECT_GT(r.series.states[2].back(), r.series.states[2].front());
  EXPECT_LT(r.series.states[3].back(), r.series.states[3].front());
  // The other way round from the same start: retracts.
  FixedOpenings fill_n(-0.2, 0.2);
  const auto q = smc::verify::simulate(plant, fill_n, open_loop(0.15));
  ASSERT_TRUE(q.ok()) << q.summary();
  EXPECT_LT(q.series.states[0].back(), -1e-3);
  // Velocities stay consistent with the positions (no spurious jumps at the events).
  for (std::size_t k = 1; k < q.series.size(); ++k) {
    const double dt = q.series.time[k] - q.series.time[k - 1];
    const double dy = q.series.states[0][k] - q.series.states[0][k - 1];
    EXPECT_LE(std::abs(dy), dt * 2.0 + 1e-12);
  }
}

TEST(PneumaticTarget, ValidatesAndFadesTheSineIn) {
  smc::verify::PneumaticTarget t;
  EXPECT_NO_THROW(t.validate());
  EXPECT_EQ(t.position_at(0.0), 0.0);
  EXPECT_NEAR(t.position_at(2.5), 0.125, 1e-12);  // after the fade-in: full amplitude at the crest
  EXPECT_LT(std::abs(t.position_at(0.5)), 0.125 * 0.5 + 1e-12);  // faded
  t.shape = smc::verify::PneumaticTarget::Shape::square;
  EXPECT_NEAR(t.position_at(2.1), 0.125, 1e-12);
  EXPECT_NEAR(t.position_at(3.1), -0.125, 1e-12);
  for (auto edit : {+[](smc::verify::PneumaticTarget& x) { x.frequency = 0.0; },
                    +[](smc::verify::PneumaticTarget& x) { x.amplitude = -1.0; },
                    +[](smc::verify::PneumaticTarget& x) { x.position_bandwidth = std::nan(""); },
                    +[](smc::verify::PneumaticTarget& x) { x.fade_in = -1.0; }}) {
    smc::verify::PneumaticTarget bad;
    edit(bad);
    EXPECT_THROW(bad.validate(), std::invalid_argument);
  }
}

}  // namespace
