// The spray-boom loop (36)–(37) with an imperfect delay estimate ĥ (predictor_loop.hpp).
#include "smc/synth/delay/predictor_loop.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "smc/verify/delay_spectrum.hpp"

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

using smc::synth::delay::predictor_loop_bound;
using smc::synth::delay::predictor_loop_crossing;
using smc::synth::delay::PredictorLoopSpec;
using smc::synth::delay::PredictorLoopStatus;

constexpr double kPi = 3.14159265358979323846;

PredictorLoopSpec spec(double h_min, double h_max, double h_hat, double km = 2.0, double m1 = 5.0) {
  PredictorLoopSpec s;
  s.h_min = h_min;
  s.h_max = h_max;
  s.h_hat = h_hat;
  s.km = km;
  s.m1 = m1;
  return s;
}

// p(λ) = λ² + kλ + E(λ e^{−λĥ} + k e^{−λh}), evaluated directly.
std::complex<double> p(std::complex<double> l, double E, double h, double hh, double k) {
  return l * l + k * l + E * (l * std::exp(-l * hh) + k * std::exp(-l * h));
}

TEST(PredictorLoop, MatchedEstimateGivesTheExactOnSurfaceBound) {
  // ĥ = h: p factors as (λ + k)(λ + E e^{−λh}), so E* = π/(2h) whatever k is.
  for (double h : {0.05, 0.2, 1.0}) {
    for (double k : {0.5, 10.0, 200.0}) {
      const auto E = predictor_loop_crossing(h, h, k, 100.0 / h, 1e-12);
      ASSERT_TRUE(E) << "h = " << h << ", k = " << k;
      EXPECT_NEAR(*E * h, kPi / 2.0, 1e-9) << "h = " << h << ", k = " << k;
    }
  }
}

TEST(PredictorLoop, CrossingIsARootOfTheCharacteristicFunction) {
  double w = 0.0;
  const double h = 0.2, hh = 0.35, k = 10.0;
  const auto E = predictor_loop_crossing(h, hh, k, 400.0, 1e-12, &w);
  ASSERT_TRUE(E);
  EXPECT_GT(w, 0.0);
  const auto val = p({0.0, w}, *E, h, hh, k);
  EXPECT_LT(std::abs(val), 1e-8 * (w * w + k * w));
}

TEST(PredictorLoop, MatchedIntervalBoundEqualsTheLadderExactBound) {
  // Degenerate interval h = ĥ = h_max: the loop bound is π/(2 h_max), the on-surface bound.
  const auto r = predictor_loop_bound(spec(0.2, 0.2, 0.2));
  ASSERT_EQ(r.status, PredictorLoopStatus::Bounded) << r.summary();
  EXPECT_NEAR(r.e_max, kPi / (2 * 0.2), 1e-8);
  EXPECT_TRUE(r.checked);
  EXPECT_LT(r.abscissa_below, 0.0);
  EXPECT_GT(r.abscissa_above, 0.0);
}

TEST(PredictorLoop, BoundIsConfirmedBySpectrumOnAndOffTheGrid) {
  const auto s = spec(0.15, 0.23, 0.35);
  const auto r = predictor_loop_bound(s);
  ASSERT_EQ(r.status, PredictorLoopStatus::Bounded) << r.summary();
  EXPECT_GE(r.h_worst, s.h_min);
  EXPECT_LE(r.h_worst, s.h_max);
  // Off-grid constant delays: stable a little below E_max, for h anywhere in the interval.
  const double k = s.km * s.m1;
  for (double h : {0.151, 0.1737, 0.2013, 0.2299}) {
    smc::verify::DelaySystem sys;
    const double E = 0.999 * r.e_max;
    sys.A = Eigen::Matrix2d::Zero();
    sys.A(1, 1) = -k;
    Eigen::Matrix2d Ah, Ahh;
    Ah << -E, -E, E, E;
    Ahh << 0.0, E, 0.0, -E;
    sys.Ad = {Ah, Ahh};
    sys.delays = {h, s.h_hat};
    const auto roots = smc::verify::rightmost_roots(sys);
    ASSERT_TRUE(roots.converged);
    EXPECT_LT(roots.abscissa, 0.0) << "h = " << h;
  }
  EXPECT_DOUBLE_EQ(r.e_predictor, kPi / (2 * 0.35));
  EXPECT_DOUBLE_EQ(r.e_on_surface, kPi / (2 * 0.23));
  EXPECT_LE(r.e_combined, r.e_max);
  EXPECT_LE(r.e_combined, r.e_predictor);
  EXPECT_LE(r.e_combined, r.e_on_surface);
}

TEST(PredictorLoop, MismatchMovesTheBoundAwayFromTheMatchedValue) {
  // A large estimate error changes the loop's boundary; the fast reaching law (large k)
  // makes s follow quickly, so the bound approaches the on-surface value as k grows.
  const double h = 0.2;
  const auto slow = predictor_loop_crossing(h, 0.4, 1.0, 400.0, 1e-12);
  const auto fast = predictor_loop_crossing(h, 0.4, 1e3, 1e4, 1e-12);
  ASSERT_TRUE(slow);
  ASSERT_TRUE(fast);
  const double exact = kPi / (2 * h);
  EXPECT_GT(std::abs(*slow - exact) / exact, 1e-3);
  EXPECT_LT(std::abs(*fast - exact), std::abs(*slow - exact));
}

TEST(PredictorLoop, AgreesWithTheArgumentPrincipleReference) {
  // tests/data/predictor_loop_reference.txt: scripts/reference/predictor_loop_reference.py
  // (root count by the argument principle, bisection in E; no crossing sweep, no collocation).
  std::ifstream in(std::string(SMCSYNTH_TEST_DATA_DIR) + "/predictor_loop_reference.txt");
  ASSERT_TRUE(in) << "missing predictor_loop_reference.txt";
  std::string line;
  int cases = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    double h = 0, hh = 0, k = 0, ref = 0;
    ASSERT_TRUE(ls >> h >> hh >> k >> ref) << line;
    const auto E = predictor_loop_crossing(h, hh, k, 16.0 * kPi / (2.0 * std::max(h, hh)) + 16.0 * k, 1e-12);
    ASSERT_TRUE(E) << line;
    EXPECT_NEAR(*E, ref, 1e-8 * ref) << line;
    ++cases;
  }
  EXPECT_GE(cases, 5);
}

TEST(PredictorLoop, NoDelayAtAllIsStableForEveryGain) {
  EXPECT_FALSE(predictor_loop_crossing(0.0, 0.0, 5.0, 1e3, 1e-10));
}

TEST(PredictorLoop, ValidationNamesTheField) {
  auto msg = [](const PredictorLoopSpec& s) {
    try {
      predictor_loop_bound(s);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no throw");
  };
  EXPECT_EQ(msg(spec(0.3, 0.2, 0.2)).rfind("h_min:", 0), 0u);
  EXPECT_EQ(msg(spec(0.0, 0.0, 0.2)).rfind("h_max:", 0), 0u);
  EXPECT_EQ(msg(spec(0.0, 0.2, -1.0)).rfind("h_hat:", 0), 0u);
  EXPECT_EQ(msg(spec(0.0, 0.2, 0.2, 0.0)).rfind("km:", 0), 0u);
  EXPECT_EQ(msg(spec(0.0, 0.2, 0.2, 2.0, kNaN)).rfind("m1:", 0), 0u);
}

}  // namespace
