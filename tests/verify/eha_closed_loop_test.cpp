// Seed 001 (EHA with discontinuous friction) in closed loop: the plant adapters P1 (the
// paper's (11)) and P2 (stick-slip), the discrete SMC and the SPC baseline. Properties,
// not samples: steady-state error ratios between the controllers, the SPC limit cycle and
// the instability of its ×100 gains, stick counts, the layer holding S.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <memory>
#include <string>

#include "smc/verify/closed_loop.hpp"
#include "smc/verify/eha_controllers.hpp"
#include "smc/verify/eha_plants.hpp"

namespace {

using smc::verify::EhaDiscreteSmcLoop;
using smc::verify::EhaP1Plant;
using smc::verify::EhaP2Plant;
using smc::verify::EhaSmcDesign;
using smc::verify::EhaSpcLoop;
using smc::verify::Scenario;
using smc::verify::Signal;
using smc::verify::SimulationResult;

constexpr double kStep = 1e-3;  // Case I: 1 mm

Scenario step_scenario(double duration) {
  Scenario s;
  s.name = "case-I-step";
  s.duration = duration;
  s.reference = Signal::steps(0.0, {0.0}, {kStep});
  s.record_interval = 1e-4;
  return s;
}

/// Max |e| over the last `window` seconds (steady-state error, limit-cycle amplitude).
double tail_error(const SimulationResult& r, double window) {
  const auto& t = r.series.time;
  const auto& y = r.series.output;
  const auto& ref = r.series.reference;
  double m = 0.0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] >= t.back() - window) m = std::max(m, std::abs(ref[k] - y[k]));
  }
  return m;
}

EhaSmcDesign smc_design_1ms() {
  EhaSmcDesign d;
  d.c1 = 4500.0;  // the spec's faster LQ surface at 1 ms
  d.c2 = 315.0;
  d.beta = 1.0;
  d.sigma = 0.5;
  d.epsilon = 0.05;
  d.gamma = 1.0;
  d.u_max = 1000.0;
  d.phi_initial = 1.0;
  d.exact_input_gain = true;
  return d;
}

smc::models::EhaParameters params_1ms() {
  smc::models::EhaParameters p;
  p.sample_period = 1e-3;
  return p;
}

/// Number of sign changes of the error in the last `window` seconds (oscillation count).
int tail_error_sign_changes(const SimulationResult& r, double window, double ignore_below) {
  const auto& t = r.series.time;
  int changes = 0;
  double last = 0.0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] < t.back() - window) continue;
    const double e = r.series.reference[k] - r.series.output[k];
    if (std::abs(e) < ignore_below) continue;
    if (last != 0.0 && (e > 0.0) != (last > 0.0)) ++changes;
    last = e;
  }
  return changes;
}

std::unique_ptr<smc::verify::Plant> make_plant(int kind) {
  if (kind == 1) return std::make_unique<EhaP1Plant>(params_1ms());
  return std::make_unique<EhaP2Plant>(params_1ms());
}

TEST(EhaClosedLoop, CaseIStepSmcBeatsSpcTenfoldOnBothPlants) {
  for (int kind : {1, 2}) {
    SCOPED_TRACE("P" + std::to_string(kind));
    auto plant = make_plant(kind);
    const Scenario sc = step_scenario(3.0);
    EhaSpcLoop spc({6980.0, 42800.0, 5e-4, 1000.0}, 1e-3);
    const auto rs = smc::verify::simulate(*plant, spc, sc);
    ASSERT_TRUE(rs.ok()) << rs.summary();
    const std::size_t spc_sticks = kind == 2 ? static_cast<EhaP2Plant&>(*plant).stick_count() : 0;
    EhaDiscreteSmcLoop smc(smc::verify::eha_discrete_smc_gains(params_1ms(), smc_design_1ms()), sc.reference);
    const auto rm = smc::verify::simulate(*plant, smc, sc);
    ASSERT_TRUE(rm.ok()) << rm.summary();
    const double e_spc = tail_error(rs, 1.0), e_smc = tail_error(rm, 1.0);
    EXPECT_LE(e_smc, 0.1 * e_spc) << "SPC " << e_spc << " m, SMC " << e_smc << " m";
    EXPECT_EQ(smc.saturated_samples(), 0U);
    if (kind == 1) {
      // P1: the SPC ends in a friction limit cycle of a few 1e-4 m (the paper: ≈ 4e-4 m).
      EXPECT_GT(e_spc, 1e-4);
      EXPECT_LT(e_spc, 1e-3);
      EXPECT_GE(tail_error_sign_changes(rs, 1.0, 1e-5), 20) << "a sustained oscillation";
    } else {
      // P2: the SPC settles by stick-slip.
      EXPECT_GT(spc_sticks, 0U);
    }
    // The SMC settles without oscillation: no error sign changes above 1e-6 m in the tail.
    EXPECT_EQ(tail_error_sign_changes(rm, 1.0, 1e-6), 0);
    // S within the boundary layer over the last second (the layer holds on the real plants).
    const auto* S = rm.series.column("S");
    const auto* phi = rm.series.column("phi");
    ASSERT_NE(S, nullptr);
    ASSERT_NE(phi, nullptr);
    for (std::size_t k = 0; k < S->size(); ++k) {
      if (rm.series.time[k] >= 2.0) {
        ASSERT_LE(std::abs((*S)[k]), (*phi)[k]) << "t = " << rm.series.time[k];
      }
    }
  }
}

TEST(EhaClosedLoop, CaseIIHundredfoldSpcGainsAreUnstableOnThisModel) {
  // Case II's ×100 SPC: a limit cycle of more than the 1 mm step itself (the spec: ±1.8 mm).
  for (int kind : {1, 2}) {
    SCOPED_TRACE("P" + std::to_string(kind));
    auto plant = make_plant(kind);
    EhaSpcLoop spc100({698000.0, 4280000.0, 5e-4, 1000.0}, 1e-3);
    const auto r = smc::verify::simulate(*plant, spc100, step_scenario(2.0));
    ASSERT_TRUE(r.ok()) << r.summary();
    EXPECT_GT(tail_error(r, 1.0), kStep);
    EXPECT_GE(tail_error_sign_changes(r, 1.0, 1e-4), 20);
  }
}

TEST(EhaClosedLoop, CaseIISinusoidSmcTracksWhereSpcLags) {
  for (int kind : {1, 2}) {
    SCOPED_TRACE("P" + std::to_string(kind));
    auto plant = make_plant(kind);
    Scenario sc;
    sc.name = "case-II-sine";
    sc.duration = 4.0;
    sc.reference.sines.push_back({0.01, 0.5, 0.0, 0.0});  // 10 mm, 0.5 Hz (assumed)
    sc.record_interval = 1e-4;
    EhaSpcLoop spc({6980.0, 42800.0, 5e-4, 1000.0}, 1e-3);
    const auto rs = smc::verify::simulate(*plant, spc, sc);
    EhaDiscreteSmcLoop smc(smc::verify::eha_discrete_smc_gains(params_1ms(), smc_design_1ms()), sc.reference);
    const auto rm = smc::verify::simulate(*plant, smc, sc);
    ASSERT_TRUE(rs.ok() && rm.ok());
    EXPECT_LE(tail_error(rm, 2.0), 0.02 * tail_error(rs, 2.0));
    EXPECT_LE(tail_error(rm, 2.0), 1e-4);
  }
}

TEST(SignalDerivatives, SlopeAndCurvatureMatchFiniteDifferences) {
  Signal sig;
  sig.initial_value = 1.0;
  sig.moves.push_back({0.5, 3.0, 1.0});  // ramp 1 → 3 over [0.5, 1.5]
  sig.sines.push_back({0.2, 2.0, 0.3, 0.2, 2.5});
  sig.validate();
  const double h = 1e-5;
  for (double t : {0.1, 0.3, 0.7, 1.2, 1.7, 2.2, 3.0}) {
    const double fd1 = (sig.value(t + h) - sig.value(t - h)) / (2 * h);
    const double fd2 = (sig.value(t + h) - 2 * sig.value(t) + sig.value(t - h)) / (h * h);
    EXPECT_NEAR(sig.slope(t), fd1, 1e-6) << t;
    EXPECT_NEAR(sig.curvature(t), fd2, 1e-3 * std::max(1.0, std::abs(fd2))) << t;
  }
  EXPECT_EQ(Signal::steps(0.0, {1.0}, {2.0}).slope(1.5), 0.0);
}

TEST(EhaPlants, OverridesAreCheckedAndApplied) {
  EhaP1Plant p1;
  EXPECT_THROW(p1.configure("", {{"mas", 21.0}}), std::invalid_argument);
  EXPECT_THROW(p1.configure("seed-000", {}), std::invalid_argument);
  EXPECT_THROW(p1.configure("", {{"mass", -1.0}}), std::invalid_argument);
  p1.configure("seed-001", {{"mass", 24.0}, {"initial_position", 0.002}});
  EXPECT_EQ(p1.parameters().mass, 24.0);
  EXPECT_EQ(p1.initial_state()(0), 0.002);
  try {
    p1.configure("", {{"bulkmodulus", 1.0}});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("bulk_modulus"), std::string::npos) << e.what();
  }
}

}  // namespace
