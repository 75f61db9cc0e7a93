// The runtime under abuse (issue 11). Every controller and signal block of smc/runtime —
// through the C++ classes and through the C API of smc_runtime.h, every law and mode — is
// driven for SMCSYNTH_ABUSE_STEPS samples (default 10^6; scripts/test.sh lowers it under
// valgrind) of a fixed-seed mix of ordinary values, NaN (quiet and signalling), ±∞,
// subnormals, huge magnitudes (±1e154, ±1e300, ±DBL_MAX) and sudden set-point jumps,
// alternating calm and stormy stretches and random reset() calls. Asserted at every sample:
//   * every component of the command is finite and inside the saturation range;
//   * a non-finite input (or a NULL input pointer of the C API) leaves the fault flag set,
//     and the flag stays set (sticky) until reset(), which clears it;
//   * block-specific invariants (adapted parameters inside their projection sets, |η| within
//     the anti-windup limit, φ > 0, the differentiators' rate bounds);
//   * the heap is not touched (allocation_guard.hpp counts malloc & co.) — setup(), step()
//     and reset() together, over the whole run.
// At ten checkpoints, after reset() the controller reproduces bit for bit (commands and
// fault flags) a freshly constructed, freshly set-up one over 1000 clean samples.
#include <gtest/gtest.h>

#include <array>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <random>
#include <string>

#include "allocation_guard.hpp"
#include "electropneumatic_fixture.hpp"
#include "runtime_gain_fixtures.hpp"
#include "smc/runtime/delay_smc.hpp"
#include "smc/runtime/differentiators.hpp"
#include "smc/runtime/discrete_smc.hpp"
#include "smc/runtime/electropneumatic_smc.hpp"
#include "smc/runtime/friction_drive_control.hpp"
#include "smc/runtime/ismc_backstepping.hpp"
#include "smc/runtime/pid.hpp"
#include "smc/runtime/reference_filter.hpp"
#include "smc/runtime/scheduled_proportional.hpp"
#include "smc/runtime/smc_runtime.h"

namespace rt = smc::runtime;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr long kDefaultSteps = 1000000;
constexpr int kCleanSteps = 1000;
constexpr int kCheckpoints = 10;

/// SMCSYNTH_ABUSE_STEPS if set (a positive integer), else 10^6; 0 if the variable is malformed.
long abuse_steps() {
  const char* text = std::getenv("SMCSYNTH_ABUSE_STEPS");
  if (text == nullptr || *text == '\0') {
    return kDefaultSteps;
  }
  char* end = nullptr;
  const long value = std::strtol(text, &end, 10);
  return (end != nullptr && *end == '\0' && value > 0) ? value : 0;
}

bool same_bits(double a, double b) {
  std::uint64_t ua = 0;
  std::uint64_t ub = 0;
  std::memcpy(&ua, &a, sizeof a);
  std::memcpy(&ub, &b, sizeof b);
  return ua == ub;
}

// ------------------------------------------------------------------------ the inputs

/// One input of a controller: ordinary values are nominal ± spread (a set point is held
/// between sudden jumps of up to ±20 spread instead); `read` is false for an input the
/// law documents as unused (a non-finite value there need not raise the fault).
struct Channel {
  double nominal = 0.0;
  double spread = 1.0;
  bool set_point = false;
  bool read = true;
};

/// Deterministic abusive inputs. Calm stretches (0.2 % special values per input) alternate
/// with storms (18 %); a storm may also move a set point to a huge value, held until the
/// storm ends.
class AbuseGenerator {
 public:
  explicit AbuseGenerator(std::uint64_t seed) : rng_(seed) {}

  /// Counts of what was generated, to show the run exercised every kind.
  struct Tally {
    long nan = 0, infinite = 0, subnormal = 0, huge = 0, jump = 0, null_pointer = 0;
  };

  void begin_sample() {
    if (uniform_int(1000) == 0) {
      storm_ = !storm_;
    }
  }

  /// A NULL input pointer (C API only): rare, in storms.
  bool null_pointer() {
    const bool drop = storm_ && uniform_int(400) == 0;
    tally_.null_pointer += drop ? 1 : 0;
    return drop;
  }

  double next(const Channel& c, double& held) {
    if (!storm_ && held != c.nominal && std::fabs(held) > 1e100) {
      held = c.nominal;  // the storm is over: back to an ordinary set point
    }
    const int per_mille = storm_ ? 180 : 2;
    if (uniform_int(1000) >= per_mille) {
      return ordinary(c, held);
    }
    switch (uniform_int(5)) {
      case 0:
        ++tally_.nan;
        return uniform_int(4) == 0 ? std::numeric_limits<double>::signaling_NaN()
                                   : (uniform_int(2) == 0 ? std::nan("") : -std::nan(""));
      case 1:
        ++tally_.infinite;
        return random_sign() * std::numeric_limits<double>::infinity();
      case 2: {
        ++tally_.subnormal;
        const double tiny = uniform_int(8) == 0
                                ? DBL_MIN / 2.0
                                : std::numeric_limits<double>::denorm_min() * static_cast<double>(1 + uniform_int(1 << 20));
        return random_sign() * tiny;
      }
      case 3: {
        ++tally_.huge;
        static constexpr double kHuge[] = {1e154, 1e300, DBL_MAX, 0.5 * DBL_MAX};
        const double h = random_sign() * kHuge[uniform_int(4)];
        if (c.set_point && uniform_int(2) == 0) {
          held = h;
        }
        return h;
      }
      default:
        return jump(c, held);
    }
  }

  /// Ordinary values and set-point jumps only.
  double clean(const Channel& c, double& held) {
    return uniform_int(100) == 0 && c.set_point ? jump(c, held) : ordinary(c, held);
  }

  const Tally& tally() const { return tally_; }
  /// True with probability 1/n (the runner's random resets).
  bool one_in(int n) { return uniform_int(n) == 0; }

 private:
  double ordinary(const Channel& c, double& held) {
    if (c.set_point) {
      return uniform_int(2000) == 0 ? jump(c, held) : held;
    }
    return c.nominal + c.spread * (2.0 * unit() - 1.0);
  }
  double jump(const Channel& c, double& held) {
    ++tally_.jump;
    held = c.nominal + 20.0 * c.spread * (2.0 * unit() - 1.0);
    return held;
  }
  int uniform_int(int n) { return static_cast<int>(rng_() % static_cast<std::uint64_t>(n)); }
  double unit() { return static_cast<double>(rng_() >> 11) * 0x1.0p-53; }
  double random_sign() { return (rng_() & 1U) != 0U ? 1.0 : -1.0; }

  std::mt19937_64 rng_;
  Tally tally_{};
  bool storm_ = false;
};

// ------------------------------------------------------------------------ the runner

template <std::size_t N>
using Inputs = std::array<double, N>;

/// What is driven: a controller type with its inputs, range and the four operations.
/// Plain function pointers (from captureless lambdas): calling them cannot allocate.
template <class Ctrl, std::size_t NIn, std::size_t NOut>
struct Subject {
  std::array<Channel, NIn> channels{};
  double lo = 0.0;  ///< every output component in [lo, hi]
  double hi = 0.0;
  bool pointer_inputs = false;  ///< the C API takes arrays: NULL is an invalid input
  void (*setup)(Ctrl&) = nullptr;
  std::array<double, NOut> (*step)(Ctrl&, const Inputs<NIn>&, bool null_pointer) = nullptr;
  bool (*fault)(const Ctrl&) = nullptr;
  void (*reset)(Ctrl&) = nullptr;
  /// Optional extra invariant after a step (false = violated); `previous` = last outputs.
  bool (*invariant)(const Ctrl&, const std::array<double, NOut>& out, const std::array<double, NOut>& previous) = nullptr;
};

/// First violations (step index, -1 = none) and counts, filled inside the guarded loop
/// and reported outside it.
struct AbuseReport {
  long steps = 0;
  long bad_output_at = -1;
  double bad_output = 0.0;
  long missing_fault_at = -1;
  long fault_cleared_at = -1;
  long dirty_reset_at = -1;
  long invariant_at = -1;
  long reset_mismatch_at = -1;  ///< checkpoint step; sample index in reset_mismatch_sample
  int reset_mismatch_sample = -1;
  long invalid_samples = 0;
  long faults = 0;
  long resets = 0;
  long allocations = 0;
  bool heap_counted = false;
  AbuseGenerator::Tally tally{};
};

template <class Ctrl, std::size_t NIn, std::size_t NOut>
bool inside(const Subject<Ctrl, NIn, NOut>& subject, const std::array<double, NOut>& out, double& bad) {
  for (double u : out) {
    if (!std::isfinite(u) || u < subject.lo || u > subject.hi) {
      bad = u;
      return false;
    }
  }
  return true;
}

// Reset `ctrl`, build a fresh one and compare both over kCleanSteps clean samples; returns
// the last outputs of `ctrl`.
template <class Ctrl, std::size_t NIn, std::size_t NOut>
std::array<double, NOut> checkpoint(const Subject<Ctrl, NIn, NOut>& subject, Ctrl& ctrl, Ctrl& fresh, std::uint64_t seed, long k,
                AbuseReport& report) {
  subject.reset(ctrl);
  fresh = Ctrl{};
  subject.setup(fresh);
  if (subject.fault(ctrl) && report.dirty_reset_at < 0) {
    report.dirty_reset_at = k;
  }
  AbuseGenerator clean(seed);
  Inputs<NIn> held{};
  for (std::size_t i = 0; i < NIn; ++i) {
    held[i] = subject.channels[i].nominal;
  }
  Inputs<NIn> in{};
  std::array<double, NOut> last{};
  for (int n = 0; n < kCleanSteps; ++n) {
    for (std::size_t i = 0; i < NIn; ++i) {
      in[i] = clean.clean(subject.channels[i], held[i]);
    }
    const std::array<double, NOut> a = subject.step(ctrl, in, false);
    const std::array<double, NOut> b = subject.step(fresh, in, false);
    bool same = subject.fault(ctrl) == subject.fault(fresh);
    for (std::size_t j = 0; j < NOut; ++j) {
      same = same && same_bits(a[j], b[j]);
    }
    if (!same && report.reset_mismatch_at < 0) {
      report.reset_mismatch_at = k;
      report.reset_mismatch_sample = n;
    }
    last = a;
  }
  return last;
}

template <class Ctrl, std::size_t NIn, std::size_t NOut>
AbuseReport run_abuse(const Subject<Ctrl, NIn, NOut>& subject, long steps, std::uint64_t seed) {
  // Off the stack (the delay controller holds an 8 KiB history) and allocated before the
  // guarded region.
  const auto ctrl = std::make_unique<Ctrl>();
  const auto fresh = std::make_unique<Ctrl>();
  AbuseReport report;
  report.steps = steps;
  report.heap_counted = smc_test::HeapCounter::available();
  AbuseGenerator gen(seed);
  Inputs<NIn> held{};
  for (std::size_t i = 0; i < NIn; ++i) {
    held[i] = subject.channels[i].nominal;
  }
  Inputs<NIn> in{};
  std::array<double, NOut> previous{};
  const long checkpoint_every = steps / kCheckpoints > 0 ? steps / kCheckpoints : 1;
  smc_test::HeapCounter heap;
  heap.start();
  subject.setup(*ctrl);
  for (long k = 0; k < steps; ++k) {
    gen.begin_sample();
    bool invalid = false;
    for (std::size_t i = 0; i < NIn; ++i) {
      in[i] = gen.next(subject.channels[i], held[i]);
      invalid = invalid || (subject.channels[i].read && !std::isfinite(in[i]));
    }
    const bool null_pointer = subject.pointer_inputs && gen.null_pointer();
    invalid = invalid || null_pointer;
    report.invalid_samples += invalid ? 1 : 0;
    const bool fault_before = subject.fault(*ctrl);
    const std::array<double, NOut> out = subject.step(*ctrl, in, null_pointer);
    const bool fault_after = subject.fault(*ctrl);
    report.faults += fault_after && !fault_before ? 1 : 0;
    if (report.bad_output_at < 0 && !inside(subject, out, report.bad_output)) {
      report.bad_output_at = k;
    }
    if (invalid && !fault_after && report.missing_fault_at < 0) {
      report.missing_fault_at = k;
    }
    if (fault_before && !fault_after && report.fault_cleared_at < 0) {
      report.fault_cleared_at = k;
    }
    if (subject.invariant != nullptr && !subject.invariant(*ctrl, out, previous) && report.invariant_at < 0) {
      report.invariant_at = k;
    }
    previous = out;
    if ((k + 1) % checkpoint_every == 0) {
      previous = checkpoint(subject, *ctrl, *fresh, seed + static_cast<std::uint64_t>(k), k, report);
    } else if (gen.one_in(20000)) {  // plain resets in between
      subject.reset(*ctrl);
      ++report.resets;
      previous = std::array<double, NOut>{};
      if (subject.fault(*ctrl) && report.dirty_reset_at < 0) {
        report.dirty_reset_at = k;
      }
    }
  }
  report.allocations = heap.stop();
  report.tally = gen.tally();
  return report;
}

template <class Ctrl, std::size_t NIn, std::size_t NOut>
void expect_survives(const Subject<Ctrl, NIn, NOut>& subject, std::uint64_t seed) {
  const long steps = abuse_steps();
  ASSERT_GT(steps, 0) << "SMCSYNTH_ABUSE_STEPS must be a positive integer";
  const AbuseReport r = run_abuse(subject, steps, seed);
  EXPECT_EQ(r.bad_output_at, -1) << "output " << r.bad_output << " outside [" << subject.lo << ", " << subject.hi
                                 << "] at step " << r.bad_output_at;
  EXPECT_EQ(r.missing_fault_at, -1) << "invalid input without the fault flag at step " << r.missing_fault_at;
  EXPECT_EQ(r.fault_cleared_at, -1) << "fault flag cleared without reset() at step " << r.fault_cleared_at;
  EXPECT_EQ(r.dirty_reset_at, -1) << "fault flag still set after reset() at step " << r.dirty_reset_at;
  EXPECT_EQ(r.invariant_at, -1) << "block invariant violated at step " << r.invariant_at;
  EXPECT_EQ(r.reset_mismatch_at, -1) << "after reset() at step " << r.reset_mismatch_at
                                     << " the controller differs from a fresh one at clean sample "
                                     << r.reset_mismatch_sample;
  if (r.heap_counted) {
    EXPECT_EQ(r.allocations, 0) << "heap allocations during setup/step/reset";
  }
  // The run really was abusive (these fail if the generator stops producing a kind).
  EXPECT_GT(r.invalid_samples, steps / 200);
  EXPECT_GT(r.faults, 0);
  EXPECT_GT(r.tally.nan, 0);
  EXPECT_GT(r.tally.infinite, 0);
  EXPECT_GT(r.tally.subnormal, 0);
  EXPECT_GT(r.tally.huge, 0);
  EXPECT_GT(r.tally.jump, 0);
  if (subject.pointer_inputs) {
    EXPECT_GT(r.tally.null_pointer, 0);
  }
  ::testing::Test::RecordProperty("steps", std::to_string(r.steps));
  ::testing::Test::RecordProperty("invalid_samples", std::to_string(r.invalid_samples));
  ::testing::Test::RecordProperty("resets", std::to_string(r.resets));
  ::testing::Test::RecordProperty("heap_counted", r.heap_counted ? "yes" : "no");
}

// ------------------------------------------------------------------------ gain sets

rt::DelaySmcGains delay_gains() {
  rt::DelaySmcGains g;
  g.km = 2.0;
  g.c0 = 1.5;
  g.c1 = 2.72;
  g.e = 1.8;
  g.h_hat = 0.3505;  // fractional delay line
  g.a = 10.0;
  g.m1 = 7.0;
  g.u_max = 12.0;
  g.ts = 1e-3;
  g.x_hat_initial = 69.0;
  return g;
}

rt::PidGains pid_gains(double u_min, double u_max) {
  rt::PidGains g;
  g.kp = 1.2;
  g.ki = 3.0;
  g.kd = 0.05;
  g.derivative_filter_time = 0.02;
  g.tracking_time = 0.3;
  g.u_min = u_min;
  g.u_max = u_max;
  g.ts = 1e-3;
  g.integral_initial = u_min > 0.0 ? u_min : 0.0;
  return g;
}

rt::ScheduledProportionalGains spc_gains() {
  rt::ScheduledProportionalGains g;
  g.gain_far = 6980.0;
  g.gain_near = 42800.0;
  g.band = 5e-4;
  g.u_max = 314.0;
  return g;
}

rt::FrictionDriveGains friction_gains(rt::FrictionDriveLaw law) {
  rt::FrictionDriveGains g;
  g.law = law;
  g.k = 0.1;
  g.kp = law == rt::FrictionDriveLaw::robust ? 0.5 : 0.0;
  g.ki = law == rt::FrictionDriveLaw::master_slave ? 0.0 : (law == rt::FrictionDriveLaw::robust ? 0.5 : 0.2);
  g.master_radius = 0.3;
  g.slave_radius = 0.5;
  g.ts = 1e-3;
  g.u_max = 20.0;
  return g;
}

// ------------------------------------------------------------------------ channels

// Measurement [°] and set point [°] of the valve angle.
constexpr std::array<Channel, 2> kScalarLoop{{{69.0, 2.0, false, true}, {70.0, 2.0, true, true}}};
// x = (position, velocity, acceleration) of the EHA, xd(k), xd(k+1).
constexpr std::array<Channel, 9> kEhaChannels{{{0.0, 0.01, false, true},
                                               {0.0, 0.05, false, true},
                                               {0.0, 1.0, false, true},
                                               {0.0, 0.01, true, true},
                                               {0.0, 0.05, true, true},
                                               {0.0, 1.0, true, true},
                                               {0.0, 0.01, true, true},
                                               {0.0, 0.05, true, true},
                                               {0.0, 1.0, true, true}}};
// Slave speed, master speed (unread by the kinematic law), desired slave speed [rad/s].
std::array<Channel, 3> friction_channels(bool master_read) {
  return {{{10.0, 5.0, false, true}, {16.0, 8.0, false, master_read}, {10.0, 5.0, true, true}}};
}
// x = (z, ż, P1, P2), r = (xr, ẋr, ẍr) of the exciter.
constexpr std::array<Channel, 7> kExciterChannels{{{0.0, 0.05, false, true},
                                                   {0.0, 0.1, false, true},
                                                   {5e6, 4e6, false, true},
                                                   {5e6, 4e6, false, true},
                                                   {0.0, 0.05, true, true},
                                                   {0.0, 0.1, true, true},
                                                   {0.0, 1.0, true, true}}};
// x = (y, v, p_P, p_N), r = (y_d, ẏ_d, ÿ_d, y_d''', p_Pd, ṗ_Pd) of the pneumatic actuator.
constexpr std::array<Channel, 10> kPneumaticChannels{{{0.0, 0.2, false, true},
                                                      {0.0, 0.5, false, true},
                                                      {4e5, 3e5, false, true},
                                                      {4e5, 3e5, false, true},
                                                      {0.0, 0.1, true, true},
                                                      {0.0, 0.5, true, true},
                                                      {0.0, 5.0, true, true},
                                                      {0.0, 50.0, true, true},
                                                      {4e5, 1e5, true, true},
                                                      {0.0, 1e5, true, true}}};

// ------------------------------------------------------------------------ invariants

// Adapted parameters inside their projection sets (ElectropneumaticSmc's documented guarantee).
bool adapted_in_bounds(const rt::ElectropneumaticSmc& c) {
  const rt::ElectropneumaticSmcGains& g = c.gains();
  const double slack = 1.0 + 1e-12;
  const bool theta = c.kp1() >= 0.0 && c.kd1() >= 0.0 && c.kp2() >= 0.0 && c.kd2() >= 0.0 &&
                     std::hypot(c.kp1(), c.kd1()) <= g.theta_bound1 * slack &&
                     std::hypot(c.kp2(), c.kd2()) <= g.theta_bound2 * slack;
  if (g.law == rt::PneumaticLaw::classic_smc) {
    return theta && c.c1_hat() == g.c1 && c.c2_hat() == g.c2;
  }
  return theta && c.c1_hat() >= g.c1_min && c.c1_hat() <= g.c1_max && c.c2_hat() >= g.c2_min &&
         c.c2_hat() <= g.c2_max;
}

bool adapted_in_bounds_c(const smc_electropneumatic& c) {
  // Read through the C accessor; the bounds are those of the fixture's gain set.
  const rt::ElectropneumaticSmcGains g = smc_test::electropneumatic_gains(rt::PneumaticLaw::adaptive_smc);
  double a[6] = {0, 0, 0, 0, 0, 0};
  smc_electropneumatic_adapted(&c, a);
  const double slack = 1.0 + 1e-12;
  return a[0] >= 0.0 && a[1] >= 0.0 && a[2] >= 0.0 && a[3] >= 0.0 &&
         std::hypot(a[0], a[1]) <= g.theta_bound1 * slack && std::hypot(a[2], a[3]) <= g.theta_bound2 * slack &&
         a[4] >= g.c1_min && a[4] <= g.c1_max && a[5] >= g.c2_min && a[5] <= g.c2_max;
}

// ------------------------------------------------------------------------ C++ subjects

Subject<rt::DelaySmc, 2, 1> delay_subject() {
  Subject<rt::DelaySmc, 2, 1> s;
  s.channels = kScalarLoop;
  s.lo = -delay_gains().u_max;
  s.hi = delay_gains().u_max;
  s.setup = [](rt::DelaySmc& c) { (void)c.setup(delay_gains()); };
  s.step = [](rt::DelaySmc& c, const Inputs<2>& in, bool) { return std::array<double, 1>{c.step(in[0], in[1])}; };
  s.fault = [](const rt::DelaySmc& c) { return c.fault(); };
  s.reset = [](rt::DelaySmc& c) { c.reset(); };
  s.invariant = [](const rt::DelaySmc& c, const std::array<double, 1>&, const std::array<double, 1>&) {
    return std::isfinite(c.predictor_state());
  };
  return s;
}

template <int Variant>
Subject<rt::Pid, 2, 1> pid_subject() {
  // Variant 0: a range around 0; variant 1: [2, 10], where the hold command is 2, not 0.
  static constexpr double kLo = Variant == 0 ? -12.0 : 2.0;
  static constexpr double kHi = Variant == 0 ? 12.0 : 10.0;
  Subject<rt::Pid, 2, 1> s;
  s.channels = {{{0.0, 1.0, false, true}, {0.0, 1.0, true, true}}};
  s.lo = kLo;
  s.hi = kHi;
  s.setup = [](rt::Pid& c) { (void)c.setup(pid_gains(kLo, kHi)); };
  s.step = [](rt::Pid& c, const Inputs<2>& in, bool) { return std::array<double, 1>{c.step(in[0], in[1])}; };
  s.fault = [](const rt::Pid& c) { return c.fault(); };
  s.reset = [](rt::Pid& c) { c.reset(); };
  s.invariant = [](const rt::Pid& c, const std::array<double, 1>&, const std::array<double, 1>&) {
    return std::isfinite(c.integral()) && std::isfinite(c.derivative());
  };
  return s;
}

Subject<rt::ScheduledProportional, 2, 1> spc_subject() {
  Subject<rt::ScheduledProportional, 2, 1> s;
  s.channels = {{{0.0, 1e-3, false, true}, {0.0, 1e-3, true, true}}};
  s.lo = -spc_gains().u_max;
  s.hi = spc_gains().u_max;
  s.setup = [](rt::ScheduledProportional& c) { (void)c.setup(spc_gains()); };
  s.step = [](rt::ScheduledProportional& c, const Inputs<2>& in, bool) {
    return std::array<double, 1>{c.step(in[0], in[1])};
  };
  s.fault = [](const rt::ScheduledProportional& c) { return c.fault(); };
  s.reset = [](rt::ScheduledProportional& c) { c.reset(); };
  return s;
}

Subject<rt::DiscreteSmc, 9, 1> discrete_subject() {
  Subject<rt::DiscreteSmc, 9, 1> s;
  s.channels = kEhaChannels;
  s.lo = -smc_test::eha_discrete_smc_gains().u_max;
  s.hi = smc_test::eha_discrete_smc_gains().u_max;
  s.setup = [](rt::DiscreteSmc& c) { (void)c.setup(smc_test::eha_discrete_smc_gains()); };
  s.step = [](rt::DiscreteSmc& c, const Inputs<9>& in, bool) {
    return std::array<double, 1>{c.step({in[0], in[1], in[2]}, {in[3], in[4], in[5]}, {in[6], in[7], in[8]})};
  };
  s.fault = [](const rt::DiscreteSmc& c) { return c.fault(); };
  s.reset = [](rt::DiscreteSmc& c) { c.reset(); };
  s.invariant = [](const rt::DiscreteSmc& c, const std::array<double, 1>&, const std::array<double, 1>&) {
    return std::isfinite(c.layer_width()) && c.layer_width() > 0.0;
  };
  return s;
}

template <rt::FrictionDriveLaw Law>
Subject<rt::FrictionDriveControl, 3, 1> friction_subject() {
  Subject<rt::FrictionDriveControl, 3, 1> s;
  s.channels = friction_channels(Law != rt::FrictionDriveLaw::kinematic);
  s.lo = -friction_gains(Law).u_max;
  s.hi = friction_gains(Law).u_max;
  s.setup = [](rt::FrictionDriveControl& c) { (void)c.setup(friction_gains(Law)); };
  s.step = [](rt::FrictionDriveControl& c, const Inputs<3>& in, bool) {
    return std::array<double, 1>{c.step(in[0], in[1], in[2])};
  };
  s.fault = [](const rt::FrictionDriveControl& c) { return c.fault(); };
  s.reset = [](rt::FrictionDriveControl& c) { c.reset(); };
  s.invariant = [](const rt::FrictionDriveControl& c, const std::array<double, 1>&, const std::array<double, 1>&) {
    return std::fabs(c.integral()) <= c.integral_limit();
  };
  return s;
}

template <rt::ExciterSurface Surface, rt::ExciterDifferentiator Differentiator, rt::ExciterFlowLaw Flow>
Subject<rt::IsmcBackstepping, 7, 1> ismc_subject() {
  Subject<rt::IsmcBackstepping, 7, 1> s;
  s.channels = kExciterChannels;
  s.lo = -1.0;
  s.hi = 1.0;
  s.setup = [](rt::IsmcBackstepping& c) { (void)c.setup(smc_test::exciter_ismc_gains(Surface, Differentiator, Flow)); };
  s.step = [](rt::IsmcBackstepping& c, const Inputs<7>& in, bool) {
    return std::array<double, 1>{c.step({in[0], in[1], in[2], in[3]}, {in[4], in[5], in[6]})};
  };
  s.fault = [](const rt::IsmcBackstepping& c) { return c.fault(); };
  s.reset = [](rt::IsmcBackstepping& c) { c.reset(); };
  s.invariant = [](const rt::IsmcBackstepping& c, const std::array<double, 1>&, const std::array<double, 1>&) {
    return std::isfinite(c.integral_state()) && std::isfinite(c.ideal_force_rate());
  };
  return s;
}

template <rt::PneumaticLaw Law>
Subject<rt::ElectropneumaticSmc, 10, 2> pneumatic_subject() {
  Subject<rt::ElectropneumaticSmc, 10, 2> s;
  s.channels = kPneumaticChannels;
  s.lo = -1.0;
  s.hi = 1.0;
  s.setup = [](rt::ElectropneumaticSmc& c) { (void)c.setup(smc_test::electropneumatic_gains(Law)); };
  s.step = [](rt::ElectropneumaticSmc& c, const Inputs<10>& in, bool) {
    const rt::PneumaticCommand u =
        c.step({in[0], in[1], in[2], in[3]}, {in[4], in[5], in[6], in[7], in[8], in[9]});
    return std::array<double, 2>{u.u_p, u.u_n};
  };
  s.fault = [](const rt::ElectropneumaticSmc& c) { return c.fault(); };
  s.reset = [](rt::ElectropneumaticSmc& c) { c.reset(); };
  s.invariant = [](const rt::ElectropneumaticSmc& c, const std::array<double, 2>&, const std::array<double, 2>&) {
    return adapted_in_bounds(c);
  };
  return s;
}

// The atan SMD: |w| ≤ α π/2 and v is a convex combination of v and w, so |v| ≤ α π/2.
constexpr double kAtanAlpha = 3e4;
constexpr double kLevantL = 2e5;
constexpr double kDiffTs = 1e-4;

Subject<rt::AtanDifferentiator, 1, 1> atan_subject() {
  Subject<rt::AtanDifferentiator, 1, 1> s;
  s.channels = {{{0.0, 4000.0, true, true}}};
  s.lo = -kAtanAlpha * kPi / 2.0 * (1.0 + 1e-12);
  s.hi = -s.lo;
  s.setup = [](rt::AtanDifferentiator& d) { (void)d.setup(kAtanAlpha, 0.05, 2e-3, kDiffTs); };
  s.step = [](rt::AtanDifferentiator& d, const Inputs<1>& in, bool) { return std::array<double, 1>{d.step(in[0])}; };
  s.fault = [](const rt::AtanDifferentiator& d) { return d.fault(); };
  s.reset = [](rt::AtanDifferentiator& d) { d.reset(); };
  return s;
}

// Levant's z1 moves by at most λ0 L Ts per sample, or restarts at 0 after an overflow.
Subject<rt::LevantDifferentiator, 1, 1> levant_subject() {
  Subject<rt::LevantDifferentiator, 1, 1> s;
  s.channels = {{{0.0, 4000.0, true, true}}};
  s.lo = -DBL_MAX;
  s.hi = DBL_MAX;
  s.setup = [](rt::LevantDifferentiator& d) { (void)d.setup(kLevantL, kDiffTs); };
  s.step = [](rt::LevantDifferentiator& d, const Inputs<1>& in, bool) { return std::array<double, 1>{d.step(in[0])}; };
  s.fault = [](const rt::LevantDifferentiator& d) { return d.fault(); };
  s.reset = [](rt::LevantDifferentiator& d) { d.reset(); };
  s.invariant = [](const rt::LevantDifferentiator&, const std::array<double, 1>& out, const std::array<double, 1>& previous) {
    const double step_bound = rt::LevantDifferentiator::kLambda0 * kLevantL * kDiffTs * (1.0 + 1e-9);
    return out[0] == 0.0 || std::fabs(out[0] - previous[0]) <= step_bound;
  };
  return s;
}

// The lag cascade has no saturation: value, rate, acceleration and jerk must stay finite.
template <int Order>
Subject<rt::LagCascadeReference, 1, 4> reference_subject() {
  Subject<rt::LagCascadeReference, 1, 4> s;
  s.channels = {{{0.0, 1.0, true, true}}};
  s.lo = -DBL_MAX;
  s.hi = DBL_MAX;
  s.setup = [](rt::LagCascadeReference& r) { (void)r.setup(Order, 10.0, 1e-3); };
  s.step = [](rt::LagCascadeReference& r, const Inputs<1>& in, bool) {
    const rt::ReferenceSample v = r.step(in[0]);
    return std::array<double, 4>{v.value, v.rate, v.acceleration, v.jerk};
  };
  s.fault = [](const rt::LagCascadeReference& r) { return r.fault(); };
  s.reset = [](rt::LagCascadeReference& r) { r.reset(0.0); };
  return s;
}

// ------------------------------------------------------------------------ C API subjects

Subject<smc_delay_smc, 2, 1> c_delay_subject() {
  Subject<smc_delay_smc, 2, 1> s;
  s.channels = kScalarLoop;
  s.lo = -delay_gains().u_max;
  s.hi = delay_gains().u_max;
  s.setup = [](smc_delay_smc& c) {
    const rt::DelaySmcGains g = delay_gains();
    const smc_delay_smc_gains cg{g.km, g.c0, g.c1, g.e, g.h_hat, g.a, g.m1, g.u_max, g.ts, g.x_hat_initial};
    (void)smc_delay_smc_setup(&c, &cg);
  };
  s.step = [](smc_delay_smc& c, const Inputs<2>& in, bool) {
    return std::array<double, 1>{smc_delay_smc_step(&c, in[0], in[1])};
  };
  s.fault = [](const smc_delay_smc& c) { return smc_delay_smc_fault(&c) != 0; };
  s.reset = [](smc_delay_smc& c) { smc_delay_smc_reset(&c); };
  return s;
}

Subject<smc_pid, 2, 1> c_pid_subject() {
  Subject<smc_pid, 2, 1> s;
  s.channels = {{{0.0, 1.0, false, true}, {0.0, 1.0, true, true}}};
  s.lo = -12.0;
  s.hi = 12.0;
  s.setup = [](smc_pid& c) {
    const rt::PidGains g = pid_gains(-12.0, 12.0);
    const smc_pid_gains cg{g.kp,    g.ki,    g.kd, g.derivative_filter_time, g.tracking_time,
                           g.u_min, g.u_max, g.ts, g.integral_initial};
    (void)smc_pid_setup(&c, &cg);
  };
  s.step = [](smc_pid& c, const Inputs<2>& in, bool) { return std::array<double, 1>{smc_pid_step(&c, in[0], in[1])}; };
  s.fault = [](const smc_pid& c) { return smc_pid_fault(&c) != 0; };
  s.reset = [](smc_pid& c) { smc_pid_reset(&c); };
  return s;
}

Subject<smc_discrete_smc, 9, 1> c_discrete_subject() {
  Subject<smc_discrete_smc, 9, 1> s;
  s.channels = kEhaChannels;
  s.lo = -smc_test::eha_discrete_smc_gains().u_max;
  s.hi = smc_test::eha_discrete_smc_gains().u_max;
  s.pointer_inputs = true;
  s.setup = [](smc_discrete_smc& c) {
    const rt::DiscreteSmcGains g = smc_test::eha_discrete_smc_gains();
    const smc_discrete_smc_gains cg{g.c1,   g.c2,    g.ts,      g.g,     g.f_x3,  g.f_x2,       g.f_x2x3, g.f_x2x2,
                                    g.f_0,  g.beta,  g.sigma,   g.epsilon, g.gamma, g.u_max, g.phi_initial};
    (void)smc_discrete_smc_setup(&c, &cg);
  };
  s.step = [](smc_discrete_smc& c, const Inputs<9>& in, bool null_pointer) {
    return std::array<double, 1>{
        smc_discrete_smc_step(&c, null_pointer ? nullptr : &in[0], &in[3], &in[6])};
  };
  s.fault = [](const smc_discrete_smc& c) { return smc_discrete_smc_fault(&c) != 0; };
  s.reset = [](smc_discrete_smc& c) { smc_discrete_smc_reset(&c); };
  s.invariant = [](const smc_discrete_smc& c, const std::array<double, 1>&, const std::array<double, 1>&) {
    return std::isfinite(smc_discrete_smc_layer_width(&c)) && smc_discrete_smc_layer_width(&c) > 0.0;
  };
  return s;
}

template <rt::FrictionDriveLaw Law>
Subject<smc_friction_drive, 3, 1> c_friction_subject() {
  Subject<smc_friction_drive, 3, 1> s;
  s.channels = friction_channels(Law != rt::FrictionDriveLaw::kinematic);
  s.lo = -friction_gains(Law).u_max;
  s.hi = friction_gains(Law).u_max;
  s.setup = [](smc_friction_drive& c) {
    const rt::FrictionDriveGains g = friction_gains(Law);
    const smc_friction_drive_gains cg{static_cast<int>(g.law), g.k, g.kp, g.ki, g.master_radius, g.slave_radius,
                                      g.ts, g.u_max};
    (void)smc_friction_drive_setup(&c, &cg);
  };
  s.step = [](smc_friction_drive& c, const Inputs<3>& in, bool) {
    return std::array<double, 1>{smc_friction_drive_step(&c, in[0], in[1], in[2])};
  };
  s.fault = [](const smc_friction_drive& c) { return smc_friction_drive_fault(&c) != 0; };
  s.reset = [](smc_friction_drive& c) { smc_friction_drive_reset(&c); };
  return s;
}

template <rt::ExciterSurface Surface, rt::ExciterDifferentiator Differentiator, rt::ExciterFlowLaw Flow>
Subject<smc_ismc_backstepping, 7, 1> c_ismc_subject() {
  Subject<smc_ismc_backstepping, 7, 1> s;
  s.channels = kExciterChannels;
  s.lo = -1.0;
  s.hi = 1.0;
  s.pointer_inputs = true;
  s.setup = [](smc_ismc_backstepping& c) {
    const rt::IsmcBacksteppingGains g = smc_test::exciter_ismc_gains(Surface, Differentiator, Flow);
    const smc_ismc_backstepping_gains cg{static_cast<int>(g.surface), static_cast<int>(g.differentiator),
                                         static_cast<int>(g.flow_law), g.mass, g.damping, g.gravity, g.area_1,
                                         g.area_2, g.volume_1, g.volume_2, g.bulk_modulus, g.flow_gain,
                                         g.supply_pressure, g.tank_pressure, g.n1, g.n2, g.lambda, g.rho, g.phi,
                                         g.k_e, g.k0, g.phi0, g.alpha, g.gamma, g.tau_d, g.levant_l, g.ts, g.u_max};
    (void)smc_ismc_backstepping_setup(&c, &cg);
  };
  s.step = [](smc_ismc_backstepping& c, const Inputs<7>& in, bool null_pointer) {
    return std::array<double, 1>{smc_ismc_backstepping_step(&c, &in[0], null_pointer ? nullptr : &in[4])};
  };
  s.fault = [](const smc_ismc_backstepping& c) { return smc_ismc_backstepping_fault(&c) != 0; };
  s.reset = [](smc_ismc_backstepping& c) { smc_ismc_backstepping_reset(&c); };
  return s;
}

template <rt::PneumaticLaw Law>
Subject<smc_electropneumatic, 10, 2> c_pneumatic_subject() {
  Subject<smc_electropneumatic, 10, 2> s;
  s.channels = kPneumaticChannels;
  s.lo = -1.0;
  s.hi = 1.0;
  s.pointer_inputs = true;
  s.setup = [](smc_electropneumatic& c) {
    const smc_electropneumatic_gains cg = smc_test::electropneumatic_c_gains(smc_test::electropneumatic_gains(Law));
    (void)smc_electropneumatic_setup(&c, &cg);
  };
  s.step = [](smc_electropneumatic& c, const Inputs<10>& in, bool null_pointer) {
    double u[2] = {kPi, kPi};  // overwritten by every call
    smc_electropneumatic_step(&c, null_pointer ? nullptr : &in[0], &in[4], u);
    return std::array<double, 2>{u[0], u[1]};
  };
  s.fault = [](const smc_electropneumatic& c) { return smc_electropneumatic_fault(&c) != 0; };
  s.reset = [](smc_electropneumatic& c) { smc_electropneumatic_reset(&c); };
  if (Law == rt::PneumaticLaw::adaptive_smc) {
    s.invariant = [](const smc_electropneumatic& c, const std::array<double, 2>&, const std::array<double, 2>&) {
      return adapted_in_bounds_c(c);
    };
  }
  return s;
}

}  // namespace

// ------------------------------------------------------------------------ the tests

using rt::ExciterDifferentiator;
using rt::ExciterFlowLaw;
using rt::ExciterSurface;

TEST(RuntimeAbuse, HeapCounterSeesAnAllocation) {
  if (!smc_test::HeapCounter::available()) {
#if SMC_TEST_HEAP_COUNTER
    if (smc_test::HeapCounter::under_valgrind()) {
      GTEST_SKIP() << "valgrind replaces malloc in the executable too: nothing to count";
    }
    FAIL() << "the malloc replacement of allocation_guard.hpp is compiled in but not called";
#else
    GTEST_SKIP() << "no malloc counter in this build (sanitizer allocator or not glibc)";
#endif
  }
  smc_test::HeapCounter heap;
  heap.start();
  void* volatile probe = ::operator new(sizeof(double));  // a direct call: never elided
  const long n = heap.stop();
  ::operator delete(probe);
  EXPECT_EQ(n, 1) << "operator new must reach malloc exactly once";
}

TEST(RuntimeAbuse, DelaySmc) { expect_survives(delay_subject(), 1100U); }
TEST(RuntimeAbuse, PidAroundZero) { expect_survives(pid_subject<0>(), 1101U); }
TEST(RuntimeAbuse, PidRangeExcludingZero) { expect_survives(pid_subject<1>(), 1102U); }
TEST(RuntimeAbuse, ScheduledProportional) { expect_survives(spc_subject(), 1103U); }
TEST(RuntimeAbuse, DiscreteSmc) { expect_survives(discrete_subject(), 1104U); }
TEST(RuntimeAbuse, FrictionDriveKinematic) {
  expect_survives(friction_subject<rt::FrictionDriveLaw::kinematic>(), 1105U);
}
TEST(RuntimeAbuse, FrictionDriveMasterSlave) {
  expect_survives(friction_subject<rt::FrictionDriveLaw::master_slave>(), 1106U);
}
TEST(RuntimeAbuse, FrictionDriveRobust) { expect_survives(friction_subject<rt::FrictionDriveLaw::robust>(), 1107U); }
TEST(RuntimeAbuse, IsmcIntegralAtanLinearFlow) {
  expect_survives(ismc_subject<ExciterSurface::integral, ExciterDifferentiator::atan_smd, ExciterFlowLaw::paper_linear>(),
                  1108U);
}
TEST(RuntimeAbuse, IsmcIntegralAtanOrificeFlow) {
  expect_survives(ismc_subject<ExciterSurface::integral, ExciterDifferentiator::atan_smd, ExciterFlowLaw::orifice>(),
                  1109U);
}
TEST(RuntimeAbuse, IsmcIntegralLevantLinearFlow) {
  expect_survives(ismc_subject<ExciterSurface::integral, ExciterDifferentiator::levant, ExciterFlowLaw::paper_linear>(),
                  1110U);
}
TEST(RuntimeAbuse, IsmcIntegralLevantOrificeFlow) {
  expect_survives(ismc_subject<ExciterSurface::integral, ExciterDifferentiator::levant, ExciterFlowLaw::orifice>(),
                  1111U);
}
TEST(RuntimeAbuse, IsmcConventionalAtanLinearFlow) {
  expect_survives(
      ismc_subject<ExciterSurface::conventional, ExciterDifferentiator::atan_smd, ExciterFlowLaw::paper_linear>(), 1112U);
}
TEST(RuntimeAbuse, IsmcConventionalAtanOrificeFlow) {
  expect_survives(ismc_subject<ExciterSurface::conventional, ExciterDifferentiator::atan_smd, ExciterFlowLaw::orifice>(),
                  1113U);
}
TEST(RuntimeAbuse, IsmcConventionalLevantLinearFlow) {
  expect_survives(
      ismc_subject<ExciterSurface::conventional, ExciterDifferentiator::levant, ExciterFlowLaw::paper_linear>(), 1114U);
}
TEST(RuntimeAbuse, IsmcConventionalLevantOrificeFlow) {
  expect_survives(ismc_subject<ExciterSurface::conventional, ExciterDifferentiator::levant, ExciterFlowLaw::orifice>(),
                  1115U);
}
TEST(RuntimeAbuse, ElectropneumaticClassicSmc) {
  expect_survives(pneumatic_subject<rt::PneumaticLaw::classic_smc>(), 1116U);
}
TEST(RuntimeAbuse, ElectropneumaticAdaptiveSmc) {
  expect_survives(pneumatic_subject<rt::PneumaticLaw::adaptive_smc>(), 1117U);
}
TEST(RuntimeAbuse, AtanDifferentiator) { expect_survives(atan_subject(), 1118U); }
TEST(RuntimeAbuse, LevantDifferentiator) { expect_survives(levant_subject(), 1119U); }
TEST(RuntimeAbuse, LagCascadeReferenceOrder1) { expect_survives(reference_subject<1>(), 1120U); }
TEST(RuntimeAbuse, LagCascadeReferenceOrder2) { expect_survives(reference_subject<2>(), 1121U); }
TEST(RuntimeAbuse, LagCascadeReferenceOrder3) { expect_survives(reference_subject<3>(), 1122U); }
TEST(RuntimeAbuse, LagCascadeReferenceOrder4) { expect_survives(reference_subject<4>(), 1123U); }

TEST(RuntimeAbuse, CApiDelaySmc) { expect_survives(c_delay_subject(), 1200U); }
TEST(RuntimeAbuse, CApiPid) { expect_survives(c_pid_subject(), 1201U); }
TEST(RuntimeAbuse, CApiDiscreteSmc) { expect_survives(c_discrete_subject(), 1202U); }
TEST(RuntimeAbuse, CApiFrictionDriveKinematic) {
  expect_survives(c_friction_subject<rt::FrictionDriveLaw::kinematic>(), 1203U);
}
TEST(RuntimeAbuse, CApiFrictionDriveMasterSlave) {
  expect_survives(c_friction_subject<rt::FrictionDriveLaw::master_slave>(), 1204U);
}
TEST(RuntimeAbuse, CApiFrictionDriveRobust) {
  expect_survives(c_friction_subject<rt::FrictionDriveLaw::robust>(), 1205U);
}
TEST(RuntimeAbuse, CApiIsmcIntegralAtanLinearFlow) {
  expect_survives(
      c_ismc_subject<ExciterSurface::integral, ExciterDifferentiator::atan_smd, ExciterFlowLaw::paper_linear>(), 1206U);
}
TEST(RuntimeAbuse, CApiIsmcConventionalLevantOrificeFlow) {
  expect_survives(
      c_ismc_subject<ExciterSurface::conventional, ExciterDifferentiator::levant, ExciterFlowLaw::orifice>(), 1207U);
}
TEST(RuntimeAbuse, CApiElectropneumaticClassicSmc) {
  expect_survives(c_pneumatic_subject<rt::PneumaticLaw::classic_smc>(), 1208U);
}
TEST(RuntimeAbuse, CApiElectropneumaticAdaptiveSmc) {
  expect_survives(c_pneumatic_subject<rt::PneumaticLaw::adaptive_smc>(), 1209U);
}
