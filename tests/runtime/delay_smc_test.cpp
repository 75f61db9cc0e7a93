// Properties of smc::runtime::DelaySmc, the delay-compensating sliding-mode controller
// of the spray-boom valve (seed 000): gain validation, the exact zero-order-hold update
// of the predictor (21), the reaching law (30)/(38), NaN safety, closed-loop invariants
// on the design model with a pure delay, and an allocation guard.
#include "smc/runtime/delay_smc.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <limits>
#include <new>
#include <random>
#include <string>
#include <vector>

#include "smc/runtime/discrete_smc.hpp"
#include "smc/runtime/friction_drive_control.hpp"
#include "smc/runtime/ismc_backstepping.hpp"
#include "smc/runtime/electropneumatic_smc.hpp"
#include "smc/runtime/reference_filter.hpp"
#include "electropneumatic_fixture.hpp"
#include "smc/runtime/pid.hpp"
#include "smc/runtime/scheduled_proportional.hpp"
#include "smc/runtime/smc_runtime.h"

// ------------------------------------------------------------------ allocation guard
// Replacement global allocation functions that count calls while g_count_allocations is
// set. They cover the whole runtime_tests binary; outside the guarded region they only
// forward to malloc/free. They are kept out of line so that a tool that intercepts the
// allocation functions of the executable (valgrind does by default) replaces every one
// of them consistently; under such a tool nothing is counted and the guard test skips.
#if defined(__clang__)
#define SMC_TEST_NOINLINE __attribute__((noinline))
#elif defined(__GNUC__)
#define SMC_TEST_NOINLINE __attribute__((noipa))  // no inlining, cloning or IPA shortcuts
#else
#define SMC_TEST_NOINLINE
#endif

namespace {
std::atomic<bool> g_count_allocations{false};
std::atomic<long> g_allocations{0};

void* counted_allocate(std::size_t size) noexcept {
  if (g_count_allocations.load(std::memory_order_relaxed)) {
    g_allocations.fetch_add(1, std::memory_order_relaxed);
  }
  return std::malloc(size == 0 ? 1 : size);
}

void* counted_allocate_or_throw(std::size_t size) {
  void* p = counted_allocate(size);
  if (p == nullptr) {
    throw std::bad_alloc();
  }
  return p;
}
}  // namespace

SMC_TEST_NOINLINE void* operator new(std::size_t size) { return counted_allocate_or_throw(size); }
SMC_TEST_NOINLINE void* operator new[](std::size_t size) {
  return counted_allocate_or_throw(size);
}
SMC_TEST_NOINLINE void* operator new(std::size_t size, const std::nothrow_t& /*tag*/) noexcept {
  return counted_allocate(size);
}
SMC_TEST_NOINLINE void* operator new[](std::size_t size, const std::nothrow_t& /*tag*/) noexcept {
  return counted_allocate(size);
}
SMC_TEST_NOINLINE void operator delete(void* p) noexcept { std::free(p); }
SMC_TEST_NOINLINE void operator delete[](void* p) noexcept { std::free(p); }
SMC_TEST_NOINLINE void operator delete(void* p, std::size_t /*size*/) noexcept { std::free(p); }
SMC_TEST_NOINLINE void operator delete[](void* p, std::size_t /*size*/) noexcept { std::free(p); }
SMC_TEST_NOINLINE void operator delete(void* p, const std::nothrow_t& /*tag*/) noexcept {
  std::free(p);
}
SMC_TEST_NOINLINE void operator delete[](void* p, const std::nothrow_t& /*tag*/) noexcept {
  std::free(p);
}

namespace rt = smc::runtime;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;

// The spec's workable defaults (seed 000): Km = 2 °/(V s), c0 = c1 = 2.72 V, 1 kHz.
rt::DelaySmcGains spray_gains() {
  rt::DelaySmcGains g;
  g.km = 2.0;
  g.c0 = 2.72;
  g.c1 = 2.72;
  g.e = 1.5;
  g.h_hat = 0.2;
  g.a = 10.0;
  g.m1 = 5.0;
  g.u_max = 12.0;
  g.ts = 1e-3;
  g.x_hat_initial = 69.0;
  return g;
}

// Design model ẋ1 = Km fd(u) (exact under zero-order hold: a pure integrator) with the
// measurement x1(t − h), h a whole number of samples, x1 constant before t = 0.
struct DesignPlant {
  double km = 2.0;
  double c0 = 2.72;
  double c1 = 2.72;
  double delay = 0.2;  // h [s]
  double x1_initial = 69.0;
};

struct Trace {
  double ts = 0.0;
  std::vector<double> x1;          // plant angle at t_k
  std::vector<double> s;           // sliding variable used at t_k
  std::vector<double> u;           // applied command at t_k
  std::vector<double> correction;  // observer correction at t_k
  bool fault = false;

  std::size_t index_of(double t) const { return static_cast<std::size_t>(std::lround(t / ts)); }
};

Trace simulate(const rt::DelaySmcGains& gains, const DesignPlant& plant, double duration,
               double reference) {
  rt::DelaySmc controller;
  EXPECT_EQ(controller.setup(gains), rt::DelaySmcStatus::ok);
  const auto n = static_cast<std::size_t>(std::lround(duration / gains.ts));
  const auto h = static_cast<std::size_t>(std::lround(plant.delay / gains.ts));
  Trace trace;
  trace.ts = gains.ts;
  double x1 = plant.x1_initial;
  for (std::size_t k = 0; k < n; ++k) {
    trace.x1.push_back(x1);
    const double measured = k >= h ? trace.x1[k - h] : plant.x1_initial;
    const double u = controller.step(measured, reference);
    trace.s.push_back(controller.sliding_variable());
    trace.u.push_back(u);
    trace.correction.push_back(controller.correction());
    x1 += gains.ts * plant.km * rt::dead_zone(u, plant.c0, plant.c1);
  }
  trace.fault = controller.fault();
  return trace;
}

double max_abs(const std::vector<double>& v, std::size_t from, std::size_t to) {
  double m = 0.0;
  for (std::size_t i = from; i < to && i < v.size(); ++i) {
    m = std::max(m, std::fabs(v[i]));
  }
  return m;
}

double max_error(const Trace& trace, double reference, std::size_t from) {
  double m = 0.0;
  for (std::size_t i = from; i < trace.x1.size(); ++i) {
    m = std::max(m, std::fabs(trace.x1[i] - reference));
  }
  return m;
}

double rms_error(const Trace& trace, double reference, std::size_t from) {
  double sum = 0.0;
  for (std::size_t i = from; i < trace.x1.size(); ++i) {
    sum += (trace.x1[i] - reference) * (trace.x1[i] - reference);
  }
  return std::sqrt(sum / static_cast<double>(trace.x1.size() - from));
}

}  // namespace

// ---------------------------------------------------------------- dead zone, statuses

TEST(DelaySmcDeadZone, MatchesTheModelAndIsOdd) {
  EXPECT_EQ(rt::dead_zone(0.0, 1.5, 2.72), 0.0);
  EXPECT_EQ(rt::dead_zone(2.72, 1.5, 2.72), 0.0);
  EXPECT_EQ(rt::dead_zone(-2.72, 1.5, 2.72), 0.0);
  EXPECT_EQ(rt::dead_zone(kNaN, 1.5, 2.72), 0.0);
  for (double u = -12.0; u <= 12.0; u += 0.173) {
    const double f = rt::dead_zone(u, 1.5, 2.72);
    EXPECT_EQ(f, -rt::dead_zone(-u, 1.5, 2.72));
    EXPECT_LE(std::fabs(f - u), 2.72 + 1e-15) << "|fd(u) − u| ≤ c1";
    if (std::fabs(u) > 2.72) {
      EXPECT_DOUBLE_EQ(f, u - 1.5 * (u > 0 ? 1.0 : -1.0));
    }
  }
}

TEST(DelaySmcStatus, NamesAreDistinctAndKnown) {
  std::vector<std::string> names;
  for (int v = 0; v <= 13; ++v) {
    names.emplace_back(rt::to_string(static_cast<rt::DelaySmcStatus>(v)));
    EXPECT_NE(names.back(), "unknown") << v;
  }
  std::sort(names.begin(), names.end());
  EXPECT_EQ(std::adjacent_find(names.begin(), names.end()), names.end());
  EXPECT_STREQ(rt::to_string(static_cast<rt::DelaySmcStatus>(99)), "unknown");
}

// ------------------------------------------------------------------------- setup

TEST(DelaySmcSetup, TheSpecDefaultsAreValid) {
  rt::DelaySmc c;
  EXPECT_EQ(c.status(), rt::DelaySmcStatus::not_set_up);
  EXPECT_EQ(c.setup(spray_gains()), rt::DelaySmcStatus::ok);
  EXPECT_EQ(c.status(), rt::DelaySmcStatus::ok);
  EXPECT_FALSE(c.fault());
  EXPECT_DOUBLE_EQ(c.delay_samples(), 200.0);
  EXPECT_EQ(c.predictor_state(), 69.0);
}

TEST(DelaySmcSetup, RejectsEachInvalidGainWithItsCode) {
  using S = rt::DelaySmcStatus;
  struct Case {
    const char* what;
    std::function<void(rt::DelaySmcGains&)> edit;
    S expected;
  };
  const std::vector<Case> cases = {
      {"km = 0", [](rt::DelaySmcGains& g) { g.km = 0.0; }, S::invalid_km},
      {"km < 0", [](rt::DelaySmcGains& g) { g.km = -2.0; }, S::invalid_km},
      {"km NaN", [](rt::DelaySmcGains& g) { g.km = kNaN; }, S::invalid_km},
      {"km inf", [](rt::DelaySmcGains& g) { g.km = kInf; }, S::invalid_km},
      {"c0 < 0", [](rt::DelaySmcGains& g) { g.c0 = -0.1; }, S::invalid_dead_zone},
      {"c1 NaN", [](rt::DelaySmcGains& g) { g.c1 = kNaN; }, S::invalid_dead_zone},
      {"c1 inf", [](rt::DelaySmcGains& g) { g.c1 = kInf; }, S::invalid_dead_zone},
      {"c0 > c1", [](rt::DelaySmcGains& g) { g.c0 = 3.0; }, S::dead_zone_order},
      {"E = 0", [](rt::DelaySmcGains& g) { g.e = 0.0; }, S::invalid_observer_gain},
      {"E < 0", [](rt::DelaySmcGains& g) { g.e = -1.0; }, S::invalid_observer_gain},
      {"E NaN", [](rt::DelaySmcGains& g) { g.e = kNaN; }, S::invalid_observer_gain},
      {"h_hat < 0", [](rt::DelaySmcGains& g) { g.h_hat = -0.01; }, S::invalid_delay_estimate},
      {"h_hat inf", [](rt::DelaySmcGains& g) { g.h_hat = kInf; }, S::invalid_delay_estimate},
      {"h_hat/Ts = 1024", [](rt::DelaySmcGains& g) { g.h_hat = 1.024; },
       S::delay_exceeds_capacity},
      {"Ts tiny", [](rt::DelaySmcGains& g) { g.ts = 1e-9; }, S::delay_exceeds_capacity},
      {"a = 0", [](rt::DelaySmcGains& g) { g.a = 0.0; }, S::invalid_reaching_gain},
      {"a NaN", [](rt::DelaySmcGains& g) { g.a = kNaN; }, S::invalid_reaching_gain},
      {"m1 < 0", [](rt::DelaySmcGains& g) { g.m1 = -1.0; }, S::invalid_proportional_gain},
      {"m1 inf", [](rt::DelaySmcGains& g) { g.m1 = kInf; }, S::invalid_proportional_gain},
      {"u_max = 0", [](rt::DelaySmcGains& g) { g.u_max = 0.0; }, S::invalid_saturation},
      {"u_max inf", [](rt::DelaySmcGains& g) { g.u_max = kInf; }, S::invalid_saturation},
      {"u_max = c1", [](rt::DelaySmcGains& g) { g.u_max = 2.72; },
       S::saturation_inside_dead_zone},
      {"Ts = 0", [](rt::DelaySmcGains& g) { g.ts = 0.0; }, S::invalid_sample_period},
      {"Ts < 0", [](rt::DelaySmcGains& g) { g.ts = -1e-3; }, S::invalid_sample_period},
      {"Ts NaN", [](rt::DelaySmcGains& g) { g.ts = kNaN; }, S::invalid_sample_period},
      {"x_hat NaN", [](rt::DelaySmcGains& g) { g.x_hat_initial = kNaN; },
       S::invalid_initial_state},
  };
  for (const Case& c : cases) {
    rt::DelaySmcGains g = spray_gains();
    c.edit(g);
    rt::DelaySmc controller;
    EXPECT_EQ(controller.setup(g), c.expected)
        << c.what << ": got " << rt::to_string(controller.setup(g));
    EXPECT_EQ(controller.status(), c.expected) << c.what;
    // A controller whose setup failed is safe: 0 V and a fault.
    EXPECT_EQ(controller.step(69.0, 70.0), 0.0) << c.what;
    EXPECT_TRUE(controller.fault()) << c.what;
  }
}

TEST(DelaySmcSetup, CapacityBoundIsInclusiveAndFollowsTheTemplateParameter) {
  rt::DelaySmcGains g = spray_gains();
  g.h_hat = 1.023;  // 1023 samples = kDelaySmcHistoryCapacity − 1
  rt::DelaySmc big;
  EXPECT_EQ(big.setup(g), rt::DelaySmcStatus::ok);
  rt::BasicDelaySmc<64> small;
  g.h_hat = 0.063;
  EXPECT_EQ(small.setup(g), rt::DelaySmcStatus::ok);
  g.h_hat = 0.0635;
  EXPECT_EQ(small.setup(g), rt::DelaySmcStatus::delay_exceeds_capacity);
  g.h_hat = 0.0;  // ĥ = 0 is allowed: the correction then uses x̂1(t)
  EXPECT_EQ(small.setup(g), rt::DelaySmcStatus::ok);
}

TEST(DelaySmcSetup, StepBeforeSetupIsSafe) {
  rt::DelaySmc c;
  EXPECT_EQ(c.step(69.0, 72.0), 0.0);
  EXPECT_TRUE(c.fault());
  EXPECT_FALSE(c.reset_to(70.0));
}

// ------------------------------------------------------------------- reaching law

TEST(DelaySmcReachingLaw, ZeroSlidingVariableAndZeroCorrectionGiveZeroCommand) {
  rt::DelaySmc c;
  ASSERT_EQ(c.setup(spray_gains()), rt::DelaySmcStatus::ok);
  // x̂1 = x̂d (s = 0) and x1(t − h) = x̂1(t − ĥ) (correction 0): sign(0) = 0 ⇒ u = 0.
  for (int k = 0; k < 500; ++k) {
    EXPECT_EQ(c.step(69.0, 69.0), 0.0) << k;
    EXPECT_EQ(c.sliding_variable(), 0.0);
    EXPECT_EQ(c.correction(), 0.0);
    EXPECT_EQ(c.predictor_state(), 69.0);
  }
  EXPECT_FALSE(c.fault());
}

// At the first sample the history is the initial state, so c = y − x̂0 exactly and the
// command can be compared with the law (30)/(38) term by term.
TEST(DelaySmcReachingLaw, CommandFollowsTheLawAndExceedsTheDeadZoneWhenSlidingVariableIsNonZero) {
  rt::DelaySmcGains g = spray_gains();
  g.u_max = 1e6;  // no saturation: the law itself
  std::mt19937 gen(3U);
  std::uniform_real_distribution<double> angle(60.0, 80.0);
  const double dead_zone_exit = g.c1 + g.a / g.km;
  for (int trial = 0; trial < 300; ++trial) {
    g.x_hat_initial = angle(gen);
    const double reference = angle(gen);
    const double measured = angle(gen);
    rt::DelaySmc c;
    ASSERT_EQ(c.setup(g), rt::DelaySmcStatus::ok);
    const double u = c.step(measured, reference);
    const double s = g.x_hat_initial - reference;
    const double corr = measured - g.x_hat_initial;
    ASSERT_EQ(c.sliding_variable(), s);
    ASSERT_EQ(c.correction(), corr);
    const double sgn = s > 0 ? 1.0 : (s < 0 ? -1.0 : 0.0);
    const double expected = -(g.c1 + (g.e * std::fabs(corr) + g.a) / g.km) * sgn - g.m1 * s;
    EXPECT_NEAR(u, expected, 1e-12 * std::max(1.0, std::fabs(expected)));
    if (s != 0.0) {
      EXPECT_GE(std::fabs(u), dead_zone_exit) << "|u| ≥ c1 + a/Km when s ≠ 0";
      EXPECT_LT(u * s, 0.0) << "the command drives s towards 0";
    }
  }
}

TEST(DelaySmcReachingLaw, SaturationIsRespected) {
  rt::DelaySmcGains g = spray_gains();
  std::mt19937 gen(5U);
  std::uniform_real_distribution<double> angle(-1e3, 1e3);
  rt::DelaySmc c;
  ASSERT_EQ(c.setup(g), rt::DelaySmcStatus::ok);
  bool saw_limit = false;
  for (int k = 0; k < 2000; ++k) {
    const double u = c.step(angle(gen), angle(gen));
    ASSERT_LE(std::fabs(u), g.u_max);
    saw_limit = saw_limit || std::fabs(u) == g.u_max;
  }
  EXPECT_TRUE(saw_limit);
  // Far below the set point the command sits at +u_max (u > 0 raises x1).
  ASSERT_EQ(c.setup(g), rt::DelaySmcStatus::ok);
  EXPECT_EQ(c.step(69.0, 90.0), g.u_max);
  EXPECT_EQ(c.last_command(), g.u_max);
}

// ------------------------------------------------------- predictor discretisation (21)

// With the command saturated (s ≪ 0) and a constant measurement y, (21) is
//   dx̂1/dt = v0 − E (x̂1(t − ĥ) − x̂0),  v0 = Km fd(u_max) + E (y − x̂0),
// whose solution by the method of steps is x̂0 + v0 t on [0, ĥ] and
// x̂0 + v0 t − E v0 (t − ĥ)²/2 on [ĥ, 2ĥ]. The zero-order-hold update must reproduce
// the first piece exactly at the samples and, on the second, its discrete counterpart
//   x̂1[N + m] = x̂1[N] + v0 Ts m − E v0 Ts² m (m − 1)/2,  N = ĥ/Ts,
// which differs from the continuous solution by the hold error E v0 Ts (t − ĥ)/2.
TEST(DelaySmcPredictor, ZeroOrderHoldUpdateMatchesTheClosedFormForConstantInput) {
  rt::DelaySmcGains g = spray_gains();
  g.e = 2.0;
  const double y = 67.5;
  const double reference = 1e5;  // s ≈ −1e5: u = +u_max throughout
  rt::DelaySmc c;
  ASSERT_EQ(c.setup(g), rt::DelaySmcStatus::ok);
  const double x0 = g.x_hat_initial;
  const double v0 = g.km * (g.u_max - g.c0) + g.e * (y - x0);
  const std::size_t n_delay = 200;
  const double ts = g.ts;
  for (std::size_t k = 0; k < 2 * n_delay; ++k) {
    ASSERT_EQ(c.step(y, reference), g.u_max);
    const std::size_t next = k + 1;  // predictor_state() is x̂1[k + 1]
    const double t = static_cast<double>(next) * ts;
    double discrete = 0.0;
    double continuous = 0.0;
    if (next <= n_delay) {
      discrete = x0 + v0 * t;
      continuous = discrete;
    } else {
      const double m = static_cast<double>(next - n_delay);
      const double x_n = x0 + v0 * g.h_hat;
      discrete = x_n + v0 * ts * m - g.e * v0 * ts * ts * m * (m - 1.0) / 2.0;
      const double tau = t - g.h_hat;
      continuous = x_n + v0 * tau - g.e * v0 * tau * tau / 2.0;
      const double hold_error = g.e * std::fabs(v0) * ts * tau / 2.0;
      EXPECT_NEAR(c.predictor_state() - continuous, hold_error * (v0 > 0 ? 1.0 : -1.0),
                  1e-9)
          << "k = " << k;
    }
    ASSERT_NEAR(c.predictor_state(), discrete, 1e-10) << "k = " << k;
    if (next <= n_delay) {
      ASSERT_NEAR(c.predictor_state(), continuous, 1e-10) << "k = " << k;
    }
  }
}

// A fractional ĥ/Ts reads x̂1(t − ĥ) by linear interpolation of the stored states.
TEST(DelaySmcPredictor, FractionalDelayEstimateInterpolatesThePredictorHistory) {
  rt::DelaySmcGains g = spray_gains();
  g.h_hat = 0.0504;  // 50.4 samples
  rt::DelaySmc c;
  ASSERT_EQ(c.setup(g), rt::DelaySmcStatus::ok);
  EXPECT_NEAR(c.delay_samples(), 50.4, 1e-12);
  std::vector<double> states(60, g.x_hat_initial);  // x̂1[j], j ≤ 0 padded
  std::mt19937 gen(17U);
  std::uniform_real_distribution<double> angle(65.0, 75.0);
  const double f = c.delay_samples() - 50.0;
  for (int k = 0; k < 400; ++k) {
    const double y = angle(gen);
    (void)c.step(y, angle(gen));
    const std::size_t now = states.size() - 1;  // index of x̂1[k]
    const double expected = y - ((1.0 - f) * states[now - 50] + f * states[now - 51]);
    ASSERT_NEAR(c.correction(), expected, 1e-9) << k;
    states.push_back(c.predictor_state());
  }
}

// --------------------------------------------------------------------- NaN safety

TEST(DelaySmcFaults, NonFiniteInputsGiveZeroVoltsAndAStickyFaultWithoutCorruptingState) {
  rt::DelaySmc c;
  ASSERT_EQ(c.setup(spray_gains()), rt::DelaySmcStatus::ok);
  for (int k = 0; k < 50; ++k) {
    (void)c.step(69.0, 70.0);
  }
  ASSERT_FALSE(c.fault());
  const double x_hat = c.predictor_state();
  const double s = c.sliding_variable();
  const double bad[] = {kNaN, -kNaN, kInf, -kInf};
  for (double b : bad) {
    EXPECT_EQ(c.step(b, 70.0), 0.0);
    EXPECT_EQ(c.step(69.0, b), 0.0);
    EXPECT_EQ(c.step(b, b), 0.0);
    EXPECT_TRUE(c.fault());
    EXPECT_EQ(c.predictor_state(), x_hat);
    EXPECT_EQ(c.sliding_variable(), s);
    EXPECT_EQ(c.last_command(), 0.0);
  }
  // Valid samples resume control; the flag stays until reset().
  const double u = c.step(69.0, 70.0);
  EXPECT_TRUE(std::isfinite(u));
  EXPECT_GT(u, 0.0);
  EXPECT_TRUE(c.fault());
  EXPECT_TRUE(std::isfinite(c.predictor_state()));
  c.reset();
  EXPECT_FALSE(c.fault());
  EXPECT_EQ(c.predictor_state(), 69.0);
}

TEST(DelaySmcFaults, HugeFiniteInputsNeverProduceNaNOrInfiniteState) {
  rt::DelaySmc c;
  ASSERT_EQ(c.setup(spray_gains()), rt::DelaySmcStatus::ok);
  const double max = std::numeric_limits<double>::max();
  const double huge[] = {max, -max, 1e300, -1e300, 1e200};
  for (double a : huge) {
    for (double b : huge) {
      const double u = c.step(a, b);
      ASSERT_TRUE(std::isfinite(u));
      ASSERT_LE(std::fabs(u), 12.0);
      ASSERT_TRUE(std::isfinite(c.predictor_state()));
      ASSERT_TRUE(std::isfinite(c.sliding_variable()));
    }
  }
  EXPECT_TRUE(c.fault()) << "overflowing updates are reported as hold samples";
}

TEST(DelaySmcFaults, ResetReproducesTheSameCommandSequence) {
  rt::DelaySmc c;
  ASSERT_EQ(c.setup(spray_gains()), rt::DelaySmcStatus::ok);
  std::vector<double> first;
  for (int k = 0; k < 700; ++k) {
    first.push_back(c.step(69.0 + 0.001 * k, 71.0));
  }
  c.reset();
  for (int k = 0; k < 700; ++k) {
    ASSERT_EQ(c.step(69.0 + 0.001 * k, 71.0), first[static_cast<std::size_t>(k)]) << k;
  }
}

TEST(DelaySmcFaults, ResetToMovesThePredictorAndRejectsNonFiniteStates) {
  rt::DelaySmc c;
  ASSERT_EQ(c.setup(spray_gains()), rt::DelaySmcStatus::ok);
  EXPECT_TRUE(c.reset_to(71.0));
  EXPECT_EQ(c.predictor_state(), 71.0);
  EXPECT_EQ(c.step(71.0, 71.0), 0.0);  // s = 0 and correction 0 against the new history
  EXPECT_FALSE(c.reset_to(kNaN));
  EXPECT_EQ(c.predictor_state(), 71.0);
}

// ------------------------------------------------- closed loop on the design model

namespace {

// The predictor starts 1° off the plant and the plant's Coulomb voltage is below the
// controller's model (c0 = 2.2 V against 2.72 V), so the observer has work to do.
DesignPlant mismatched_plant() {
  DesignPlant p;
  p.c0 = 2.2;
  p.c1 = 2.72;
  p.x1_initial = 68.0;
  return p;
}

constexpr double kDuration = 8.0;
constexpr double kReference = 71.5;  // ≈ 3 bar with the spec's output map

}  // namespace

// E inside π/(2h) with ĥ = h: s reaches a band of one sample's motion of x̂1 and stays
// there, and x1 converges to the set point.
TEST(DelaySmcClosedLoop, StableObserverGainReachesTheSurfaceAndTheSetPoint) {
  const DesignPlant plant = mismatched_plant();
  for (double e : {1.5, 0.6 * kPi / (2.0 * plant.delay)}) {
    rt::DelaySmcGains g = spray_gains();
    g.e = e;
    const Trace trace = simulate(g, plant, kDuration, kReference);
    ASSERT_FALSE(trace.fault);
    const std::size_t n = trace.x1.size();
    // One sample moves s by at most Ts |Km fd(u) + E c| ≤ Ts (Km u_max + E max|c|).
    const double band =
        g.ts * (g.km * g.u_max + g.e * max_abs(trace.correction, 0, n));
    // Reaching time bound |s(0)|/a of s ṡ ≤ −a|s|, with one sample of slack.
    const double reach_bound = std::fabs(trace.s[0]) / g.a + g.ts;
    const std::size_t reached = trace.index_of(reach_bound);
    EXPECT_LE(max_abs(trace.s, reached, n), band) << "E = " << e;
    EXPECT_LT(band, 0.05) << "the band is small against the 3.5° step";
    // x1 → x̂d: the final error is small against the step (3.5°) and the initial offset.
    const double final_error = max_error(trace, kReference, trace.index_of(kDuration - 1.0));
    EXPECT_LT(final_error, 0.05) << "E = " << e;
    const std::string tag = "E_" + std::to_string(e);
    RecordProperty(tag + "_s_band", std::to_string(band));
    RecordProperty(tag + "_max_abs_s_after_reach", std::to_string(max_abs(trace.s, reached, n)));
    RecordProperty(tag + "_final_error_deg", std::to_string(final_error));
  }
}

// E = 2·π/(2h), twice the exact bound of ė = −E e(t − h): the error grows into an
// oscillation instead of dying out.
TEST(DelaySmcClosedLoop, ObserverGainAboveTheDelayBoundDestabilisesTheLoop) {
  const DesignPlant plant = mismatched_plant();
  rt::DelaySmcGains stable = spray_gains();
  stable.e = 1.5;
  rt::DelaySmcGains unstable = spray_gains();
  unstable.e = 2.0 * kPi / (2.0 * plant.delay);
  const Trace good = simulate(stable, plant, kDuration, kReference);
  const Trace bad = simulate(unstable, plant, kDuration, kReference);
  const std::size_t tail = good.index_of(kDuration - 3.0);
  const double rms_good = rms_error(good, kReference, tail);
  const double rms_bad = rms_error(bad, kReference, tail);
  EXPECT_GT(rms_bad, 10.0 * rms_good);
  RecordProperty("rms_error_stable_deg", std::to_string(rms_good));
  RecordProperty("rms_error_unstable_deg", std::to_string(rms_bad));
  // Grows: late in the run the error exceeds the initial 1° offset of the predictor.
  EXPECT_GT(rms_bad, 1.0);
}

// ----------------------------------------------------------------- allocation guard

namespace {

// True if a call of the global operator new reaches the counting replacement above (it
// does not when a memory checker substitutes its own allocator). A direct call of
// ::operator new, unlike a new-expression, cannot be optimised away.
bool allocation_counting_works() {
  g_allocations = 0;
  g_count_allocations = true;
  void* volatile probe = ::operator new(sizeof(double));
  g_count_allocations = false;
  ::operator delete(probe);
  return g_allocations.load() == 1;
}

// Valgrind preloads its allocator through LD_PRELOAD (vgpreload_*.so).
bool running_under_valgrind() {
  const char* preload = std::getenv("LD_PRELOAD");
  return preload != nullptr && std::strstr(preload, "vgpreload") != nullptr;
}

}  // namespace

TEST(RuntimeAllocationGuard, SetupAndTenThousandStepsAllocateNothing) {
  if (!allocation_counting_works()) {
    if (running_under_valgrind()) {
      GTEST_SKIP() << "valgrind replaces the counting operator new: nothing to count";
    }
    FAIL() << "the counting replacement of operator new is not in use";
  }
  static rt::DelaySmc smc;  // static: 8 KiB is kept off the test's stack
  rt::Pid pid;
  static smc_delay_smc c_smc;
  smc_pid c_pid;
  const rt::DelaySmcGains g = spray_gains();
  rt::PidGains pg;
  pg.kp = 2.0;
  pg.ki = 1.0;
  pg.kd = 0.1;
  pg.derivative_filter_time = 0.01;
  pg.tracking_time = 0.5;
  pg.u_min = -12.0;
  pg.u_max = 12.0;
  pg.ts = 1e-3;
  const smc_delay_smc_gains cg = {g.km, g.c0, g.c1, g.e, g.h_hat, g.a, g.m1, g.u_max, g.ts,
                                  g.x_hat_initial};
  const smc_pid_gains cpg = {pg.kp, pg.ki, pg.kd, pg.derivative_filter_time, pg.tracking_time,
                             pg.u_min, pg.u_max, pg.ts, pg.integral_initial};
  double sum = 0.0;
  g_allocations = 0;
  g_count_allocations = true;
  const bool ok = smc.setup(g) == rt::DelaySmcStatus::ok && pid.setup(pg) == rt::PidStatus::ok &&
                  smc_delay_smc_setup(&c_smc, &cg) == SMC_DELAY_SMC_OK &&
                  smc_pid_setup(&c_pid, &cpg) == SMC_PID_OK;
  double x1 = 69.0;
  for (int k = 0; k < 10000; ++k) {
    const double y = (k % 1000 == 999) ? kNaN : x1;
    const double r = k < 5000 ? 70.0 : 69.5;
    const double u = smc.step(y, r);
    sum += u + pid.step(y, r) + smc_delay_smc_step(&c_smc, y, r) + smc_pid_step(&c_pid, y, r);
    x1 += 1e-3 * 2.0 * rt::dead_zone(u, 2.72, 2.72);
  }
  smc.reset();
  pid.reset();
  smc_delay_smc_reset(&c_smc);
  smc_pid_reset(&c_pid);
  g_count_allocations = false;
  EXPECT_TRUE(ok);
  EXPECT_TRUE(std::isfinite(sum));
  EXPECT_EQ(g_allocations.load(), 0);
}

TEST(RuntimeAllocation, Seed001ControllersNeverAllocate) {
  rt::DiscreteSmcGains g;
  g.c1 = 4500.0;
  g.c2 = 315.0;
  g.ts = 1e-3;
  g.g = 5.2;
  g.f_x2 = -7.8e4;
  g.f_0 = -3.5;
  g.beta = 1.25;
  g.sigma = 0.05;
  g.epsilon = 0.01;
  g.u_max = 300.0;
  g.phi_initial = 1.0;
  rt::DiscreteSmc smc;
  rt::ScheduledProportional spc;
  double sum = 0.0;
  g_allocations = 0;
  g_count_allocations = true;
  const bool ok = smc.setup(g) == rt::DiscreteSmcStatus::ok &&
                  spc.setup(rt::ScheduledProportionalGains{6980.0, 42800.0, 5e-4, 300.0}) ==
                      rt::ScheduledProportionalStatus::ok;
  for (int k = 0; k < 10000; ++k) {
    const double y = (k % 1000 == 999) ? kNaN : 1e-6 * k;
    sum += smc.step({y, 0.0, 0.0}, {1e-3, 0.0, 0.0}, {1e-3, 0.0, 0.0}) + spc.step(y, 1e-3);
  }
  smc.reset();
  spc.reset();
  g_count_allocations = false;
  EXPECT_TRUE(ok);
  EXPECT_TRUE(std::isfinite(sum));
  EXPECT_EQ(g_allocations.load(), 0);
}

TEST(RuntimeAllocation, Seed002ControllerNeverAllocates) {
  double sum = 0.0;
  bool ok = true;
  g_allocations = 0;
  g_count_allocations = true;
  for (const rt::FrictionDriveLaw law :
       {rt::FrictionDriveLaw::kinematic, rt::FrictionDriveLaw::master_slave, rt::FrictionDriveLaw::robust}) {
    rt::FrictionDriveGains g;
    g.law = law;
    g.k = 0.1;
    g.kp = law == rt::FrictionDriveLaw::robust ? 0.5 : 0.0;
    g.ki = law == rt::FrictionDriveLaw::master_slave ? 0.0 : 0.5;
    g.master_radius = 0.3;
    g.slave_radius = 0.5;
    g.ts = 1e-3;
    g.u_max = 20.0;
    rt::FrictionDriveControl c;
    smc_friction_drive cc{};
    const smc_friction_drive_gains cg{static_cast<int>(law), g.k, g.kp, g.ki, g.master_radius, g.slave_radius, g.ts, g.u_max};
    ok = ok && c.setup(g) == rt::FrictionDriveStatus::ok && smc_friction_drive_setup(&cc, &cg) == SMC_FRICTION_DRIVE_OK;
    for (int k = 0; k < 10000; ++k) {
      const double w = (k % 1000 == 999) ? kNaN : 1e-3 * k;
      sum += c.step(w, 2.0 * w, 2.0) + smc_friction_drive_step(&cc, w, 2.0 * w, 2.0);
    }
    c.reset();
    smc_friction_drive_reset(&cc);
  }
  g_count_allocations = false;
  EXPECT_TRUE(ok);
  EXPECT_TRUE(std::isfinite(sum));
  EXPECT_EQ(g_allocations.load(), 0);
}

TEST(RuntimeAllocation, Seed003ControllerNeverAllocates) {
  rt::IsmcBacksteppingGains g;
  g.mass = 290.0;
  g.damping = 1000.0;
  g.gravity = 9.81;
  g.area_1 = g.area_2 = 0.001311;
  g.volume_1 = g.volume_2 = 3.3e-4;
  g.bulk_modulus = 1.4e9;
  g.flow_gain = 1e-9;
  g.supply_pressure = 1e7;
  g.n1 = 400.0;
  g.n2 = 40.0;
  g.lambda = 20.0;
  g.rho = 500.0;
  g.phi = 0.01;
  g.k_e = 200.0;
  g.k0 = 1e4;
  g.phi0 = 300.0;
  g.alpha = 3e4;
  g.gamma = 0.05;
  g.tau_d = 2e-3;
  g.levant_l = 2e5;
  g.ts = 1e-4;
  g.u_max = 1.0;
  double sum = 0.0;
  bool ok = true;
  g_allocations = 0;
  g_count_allocations = true;
  for (const auto d : {rt::ExciterDifferentiator::atan_smd, rt::ExciterDifferentiator::levant}) {
    g.differentiator = d;
    rt::IsmcBackstepping c;
    ok = ok && c.setup(g) == rt::IsmcBacksteppingStatus::ok;
    for (int k = 0; k < 10000; ++k) {
      const double z = (k % 1000 == 999) ? kNaN : 1e-5 * k;
      sum += c.step({z, 0.01, 5.2e6, 5.1e6}, {0.0, 0.0, 0.0});
    }
    c.reset();
  }
  g_count_allocations = false;
  EXPECT_TRUE(ok);
  EXPECT_TRUE(std::isfinite(sum));
  EXPECT_EQ(g_allocations.load(), 0);
}

TEST(RuntimeAllocation, Seed004ControllerAndReferencesNeverAllocate) {
  double sum = 0.0;
  bool ok = true;
  g_allocations = 0;
  g_count_allocations = true;
  for (const auto law : {rt::PneumaticLaw::classic_smc, rt::PneumaticLaw::adaptive_smc}) {
    rt::ElectropneumaticSmc c;
    rt::LagCascadeReference position, pressure;
    ok = ok && c.setup(smc_test::electropneumatic_gains(law)) == rt::ElectropneumaticSmcStatus::ok;
    ok = ok && position.setup(4, 60.0, 1e-3) && pressure.setup(2, 30.0, 1e-3);
    for (int k = 0; k < 10000; ++k) {
      const double y = (k % 1000 == 999) ? kNaN : 1e-5 * k;
      const rt::ReferenceSample r = position.step(0.1 * std::sin(1e-3 * k));
      const rt::ReferenceSample p = pressure.step(3e5);
      const rt::PneumaticCommand u =
          c.step({y, 0.01, 3e5, 3.4e5}, {r.value, r.rate, r.acceleration, r.jerk, p.value, p.rate});
      sum += u.u_p + u.u_n;
    }
    c.reset();
  }
  g_count_allocations = false;
  EXPECT_TRUE(ok);
  EXPECT_TRUE(std::isfinite(sum));
  EXPECT_EQ(g_allocations.load(), 0);
}
