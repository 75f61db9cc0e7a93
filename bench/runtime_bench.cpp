// Runtime step benchmarks: the cost of one step() of every controller of smcsynth::runtime
// (C++ classes and the C API of smc_runtime.h), and the number of heap allocations per step.
//
// Each benchmark sets its controller up with valid gains (those of the runtime tests),
// precomputes kSamples inputs of a plausible operating trajectory (sines with a whole number
// of periods in the cycle, so that cycling by index has no jump, lags, sensor noise), and
// times only `step()` on input k mod kSamples; the outputs go through
// benchmark::DoNotOptimize. Every benchmark fails (SkipWithError) if setup is rejected or a
// step took the hold (fault) path, so the numbers are those of the nominal path.
//
// Allocations: this file replaces the global operator new/delete by counting versions; the
// counter is armed only around the timed loop and reported as `allocs_per_step`
// (allocations / iterations; the runtime promises 0).
//
// Run: bench/run_runtime_bench.sh (Release build, 5 repetitions, Markdown table).
#include <benchmark/benchmark.h>

#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <new>
#include <random>
#include <string>
#include <vector>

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

// ------------------------------------------------------------- counting allocator

namespace {

std::atomic<bool> g_armed{false};
std::atomic<long long> g_allocation_count{0};

void record_allocation() noexcept {
  if (g_armed.load(std::memory_order_relaxed)) {
    g_allocation_count.fetch_add(1, std::memory_order_relaxed);
  }
}

void* raw_allocate(std::size_t size) noexcept {
  record_allocation();
  return std::malloc(size > 0 ? size : 1);
}

void* raw_allocate_aligned(std::size_t size, std::align_val_t alignment) noexcept {
  record_allocation();
  std::size_t align = static_cast<std::size_t>(alignment);
  if (align < sizeof(void*)) {
    align = sizeof(void*);
  }
  // std::aligned_alloc wants a size that is a multiple of the alignment.
  const std::size_t rounded = ((size > 0 ? size : 1) + align - 1) / align * align;
  return std::aligned_alloc(align, rounded);
}

void* allocate_or_throw(std::size_t size) {
  void* p = raw_allocate(size);
  if (p == nullptr) {
    throw std::bad_alloc();
  }
  return p;
}

void* allocate_aligned_or_throw(std::size_t size, std::align_val_t alignment) {
  void* p = raw_allocate_aligned(size, alignment);
  if (p == nullptr) {
    throw std::bad_alloc();
  }
  return p;
}

}  // namespace

void* operator new(std::size_t size) { return allocate_or_throw(size); }
void* operator new[](std::size_t size) { return allocate_or_throw(size); }
void* operator new(std::size_t size, const std::nothrow_t& /*tag*/) noexcept { return raw_allocate(size); }
void* operator new[](std::size_t size, const std::nothrow_t& /*tag*/) noexcept { return raw_allocate(size); }
void* operator new(std::size_t size, std::align_val_t alignment) { return allocate_aligned_or_throw(size, alignment); }
void* operator new[](std::size_t size, std::align_val_t alignment) {
  return allocate_aligned_or_throw(size, alignment);
}
void* operator new(std::size_t size, std::align_val_t alignment, const std::nothrow_t& /*tag*/) noexcept {
  return raw_allocate_aligned(size, alignment);
}
void* operator new[](std::size_t size, std::align_val_t alignment, const std::nothrow_t& /*tag*/) noexcept {
  return raw_allocate_aligned(size, alignment);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t /*size*/) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t /*size*/) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t& /*tag*/) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t& /*tag*/) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t /*alignment*/) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t /*alignment*/) noexcept { std::free(p); }
void operator delete(void* p, std::size_t /*size*/, std::align_val_t /*alignment*/) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t /*size*/, std::align_val_t /*alignment*/) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t /*alignment*/, const std::nothrow_t& /*tag*/) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::align_val_t /*alignment*/, const std::nothrow_t& /*tag*/) noexcept {
  std::free(p);
}

namespace {

namespace rt = smc::runtime;

// True if an allocation reaches the counting operator new (a direct call of ::operator new,
// unlike a new-expression, may not be elided). False under a tool that substitutes its own
// allocator (valgrind): the counter would then report 0 without meaning it.
bool allocation_counter_is_live() {
  g_allocation_count.store(0);
  g_armed.store(true);
  void* volatile probe = ::operator new(16);
  g_armed.store(false);
  ::operator delete(probe);
  return g_allocation_count.load() == 1;
}

// ------------------------------------------------------------------ input signals

constexpr std::size_t kSamples = 4096;  // inputs per cycle (a power of two: k & kMask)
constexpr std::size_t kMask = kSamples - 1;
constexpr double kTwoPi = 6.283185307179586476925286766559;

/// Angular frequency with exactly `cycles` periods in one input cycle of kSamples at `ts`.
double cycle_frequency(double cycles, double ts) { return kTwoPi * cycles / (static_cast<double>(kSamples) * ts); }

double time_of(std::size_t k, double ts) { return static_cast<double>(k) * ts; }

/// Gaussian sensor noise, deterministic per benchmark.
class SensorNoise {
 public:
  explicit SensorNoise(unsigned seed) : engine_(seed) {}
  double operator()(double sigma) { return sigma * normal_(engine_); }

 private:
  std::mt19937_64 engine_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

// ----------------------------------------------------------------- timing harness

/// Times `step(k)` for k = 0, 1, … mod kSamples; the allocation counter is armed only around
/// the timed loop. `healthy()` is asked after the loop: false means a step took the hold path.
template <class Step, class Healthy>
void time_steps(benchmark::State& state, Step&& step, Healthy&& healthy) {
  std::size_t k = 0;
  g_allocation_count.store(0);
  g_armed.store(true);
  for (auto _ : state) {
    step(k);
    k = (k + 1) & kMask;
  }
  g_armed.store(false);
  const long long allocations = g_allocation_count.load();
  state.counters["allocs_per_step"] =
      benchmark::Counter(static_cast<double>(allocations), benchmark::Counter::kAvgIterations);
  if (!healthy()) {
    state.SkipWithError("a step took the hold (fault) path: the inputs are not nominal");
  }
}

// ---------------------------------------------------------------------- seed 000

/// Spray-boom valve at 1 kHz: set-point steps 70° → 69°, the valve angle follows with a
/// first-order lag of 0.3 s, measured through the 0.2 s transport delay with 0.02° noise.
struct SprayBoomInputs {
  std::vector<double> measurement, reference;
};

SprayBoomInputs spray_boom_inputs() {
  constexpr double ts = 1e-3, lag = 0.3, delay = 0.2;
  const std::size_t delay_samples = static_cast<std::size_t>(delay / ts);
  SensorNoise noise(1u);
  SprayBoomInputs in;
  in.measurement.resize(kSamples);
  in.reference.resize(kSamples);
  std::vector<double> angle(kSamples);
  double x = 69.0;
  for (std::size_t k = 0; k < kSamples; ++k) {
    in.reference[k] = k < kSamples / 2 ? 70.0 : 69.0;
    angle[k] = x;
    x += ts / lag * (in.reference[k] - x);
  }
  for (std::size_t k = 0; k < kSamples; ++k) {
    const double delayed = k >= delay_samples ? angle[k - delay_samples] : angle[0];
    in.measurement[k] = delayed + noise(0.02);
  }
  return in;
}

rt::DelaySmcGains spray_boom_gains() {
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

rt::PidGains spray_boom_pid_gains() {
  rt::PidGains g;
  g.kp = 2.0;
  g.ki = 1.0;
  g.kd = 0.1;
  g.derivative_filter_time = 0.01;
  g.tracking_time = 0.5;
  g.u_min = -12.0;
  g.u_max = 12.0;
  g.ts = 1e-3;
  g.integral_initial = 0.0;
  return g;
}

void bm_delay_smc(benchmark::State& state) {
  const SprayBoomInputs in = spray_boom_inputs();
  static rt::DelaySmc c;  // 8 KiB of history: kept off the stack
  if (c.setup(spray_boom_gains()) != rt::DelaySmcStatus::ok) {
    state.SkipWithError("DelaySmc::setup rejected the gains");
    return;
  }
  time_steps(
      state, [&](std::size_t k) { benchmark::DoNotOptimize(c.step(in.measurement[k], in.reference[k])); },
      [&] { return !c.fault(); });
}

void bm_c_delay_smc(benchmark::State& state) {
  const SprayBoomInputs in = spray_boom_inputs();
  const rt::DelaySmcGains g = spray_boom_gains();
  const smc_delay_smc_gains cg{g.km, g.c0, g.c1, g.e, g.h_hat, g.a, g.m1, g.u_max, g.ts, g.x_hat_initial};
  static smc_delay_smc c;
  if (smc_delay_smc_setup(&c, &cg) != SMC_DELAY_SMC_OK) {
    state.SkipWithError("smc_delay_smc_setup rejected the gains");
    return;
  }
  time_steps(
      state,
      [&](std::size_t k) { benchmark::DoNotOptimize(smc_delay_smc_step(&c, in.measurement[k], in.reference[k])); },
      [&] { return smc_delay_smc_fault(&c) == 0; });
}

void bm_pid(benchmark::State& state) {
  const SprayBoomInputs in = spray_boom_inputs();
  rt::Pid c;
  if (c.setup(spray_boom_pid_gains()) != rt::PidStatus::ok) {
    state.SkipWithError("Pid::setup rejected the gains");
    return;
  }
  time_steps(
      state, [&](std::size_t k) { benchmark::DoNotOptimize(c.step(in.measurement[k], in.reference[k])); },
      [&] { return !c.fault(); });
}

void bm_c_pid(benchmark::State& state) {
  const SprayBoomInputs in = spray_boom_inputs();
  const rt::PidGains g = spray_boom_pid_gains();
  const smc_pid_gains cg{g.kp,    g.ki,    g.kd, g.derivative_filter_time, g.tracking_time,
                         g.u_min, g.u_max, g.ts, g.integral_initial};
  smc_pid c{};
  if (smc_pid_setup(&c, &cg) != SMC_PID_OK) {
    state.SkipWithError("smc_pid_setup rejected the gains");
    return;
  }
  time_steps(
      state, [&](std::size_t k) { benchmark::DoNotOptimize(smc_pid_step(&c, in.measurement[k], in.reference[k])); },
      [&] { return smc_pid_fault(&c) == 0; });
}

// ---------------------------------------------------------------------- seed 001

/// EHA at 1 kHz: a 20 mm, 4-period sine reference (position, velocity, acceleration and the
/// next sample's), the state following it 5 ms late with sensor noise; the velocity changes
/// sign (both branches of the friction drift) and the error crosses the SPC's band.
struct EhaInputs {
  std::vector<rt::DiscreteSmc::Vector3> x, xd, xd_next;
};

EhaInputs eha_inputs() {
  constexpr double ts = 1e-3, amplitude = 0.02, lateness = 5e-3;
  const double w = cycle_frequency(4.0, ts);
  SensorNoise noise(2u);
  const auto reference = [&](double t) {
    return rt::DiscreteSmc::Vector3{amplitude * std::sin(w * t), amplitude * w * std::cos(w * t),
                                    -amplitude * w * w * std::sin(w * t)};
  };
  EhaInputs in;
  in.x.resize(kSamples);
  in.xd.resize(kSamples);
  in.xd_next.resize(kSamples);
  for (std::size_t k = 0; k < kSamples; ++k) {
    const double t = time_of(k, ts);
    in.xd[k] = reference(t);
    in.xd_next[k] = reference(t + ts);
    const rt::DiscreteSmc::Vector3 late = reference(t - lateness);
    in.x[k] = {late[0] + noise(1e-6), late[1] + noise(1e-4), late[2] + noise(1e-2)};
  }
  return in;
}

void bm_discrete_smc(benchmark::State& state) {
  const EhaInputs in = eha_inputs();
  rt::DiscreteSmc c;
  if (c.setup(smc_test::eha_discrete_smc_gains()) != rt::DiscreteSmcStatus::ok) {
    state.SkipWithError("DiscreteSmc::setup rejected the gains");
    return;
  }
  time_steps(
      state, [&](std::size_t k) { benchmark::DoNotOptimize(c.step(in.x[k], in.xd[k], in.xd_next[k])); },
      [&] { return !c.fault(); });
}

void bm_c_discrete_smc(benchmark::State& state) {
  const EhaInputs in = eha_inputs();
  const rt::DiscreteSmcGains g = smc_test::eha_discrete_smc_gains();
  const smc_discrete_smc_gains cg{g.c1,   g.c2,    g.ts,      g.g,     g.f_x3,  g.f_x2, g.f_x2x3,     g.f_x2x2,
                                  g.f_0, g.beta, g.sigma, g.epsilon, g.gamma, g.u_max, g.phi_initial};
  smc_discrete_smc c{};
  if (smc_discrete_smc_setup(&c, &cg) != SMC_DISCRETE_SMC_OK) {
    state.SkipWithError("smc_discrete_smc_setup rejected the gains");
    return;
  }
  time_steps(
      state,
      [&](std::size_t k) {
        benchmark::DoNotOptimize(smc_discrete_smc_step(&c, in.x[k].data(), in.xd[k].data(), in.xd_next[k].data()));
      },
      [&] { return smc_discrete_smc_fault(&c) == 0; });
}

void bm_scheduled_proportional(benchmark::State& state) {
  const EhaInputs in = eha_inputs();
  rt::ScheduledProportional c;
  if (c.setup(rt::ScheduledProportionalGains{6980.0, 42800.0, 5e-4, 300.0}) != rt::ScheduledProportionalStatus::ok) {
    state.SkipWithError("ScheduledProportional::setup rejected the gains");
    return;
  }
  time_steps(
      state, [&](std::size_t k) { benchmark::DoNotOptimize(c.step(in.x[k][0], in.xd[k][0])); },
      [&] { return !c.fault(); });
}

// ---------------------------------------------------------------------- seed 002

/// Friction drive at 1 kHz: desired slave speed 2 ± 0.5 rad/s, the slave speed off by a
/// slower oscillation with noise, the master speed at the rolling ratio r/ρ plus slip.
struct FrictionDriveInputs {
  std::vector<double> slave, master, desired;
};

FrictionDriveInputs friction_drive_inputs(double master_radius, double slave_radius) {
  constexpr double ts = 1e-3;
  const double w_desired = cycle_frequency(2.0, ts), w_error = cycle_frequency(5.0, ts);
  SensorNoise noise(3u);
  FrictionDriveInputs in;
  in.slave.resize(kSamples);
  in.master.resize(kSamples);
  in.desired.resize(kSamples);
  for (std::size_t k = 0; k < kSamples; ++k) {
    const double t = time_of(k, ts);
    in.desired[k] = 2.0 + 0.5 * std::sin(w_desired * t);
    in.slave[k] = in.desired[k] + 0.05 * std::sin(w_error * t + 1.0) + noise(5e-3);
    in.master[k] = slave_radius / master_radius * in.slave[k] + 0.02 * std::cos(w_error * t) + noise(5e-3);
  }
  return in;
}

rt::FrictionDriveGains friction_drive_gains(rt::FrictionDriveLaw law) {
  rt::FrictionDriveGains g;
  g.law = law;
  g.k = 0.1;
  g.kp = law == rt::FrictionDriveLaw::robust ? 0.5 : 0.0;
  g.ki = law == rt::FrictionDriveLaw::master_slave ? 0.0 : 0.5;
  g.master_radius = 0.3;
  g.slave_radius = 0.5;
  g.ts = 1e-3;
  g.u_max = 20.0;
  return g;
}

void bm_friction_drive(benchmark::State& state, rt::FrictionDriveLaw law) {
  const rt::FrictionDriveGains g = friction_drive_gains(law);
  const FrictionDriveInputs in = friction_drive_inputs(g.master_radius, g.slave_radius);
  rt::FrictionDriveControl c;
  if (c.setup(g) != rt::FrictionDriveStatus::ok) {
    state.SkipWithError("FrictionDriveControl::setup rejected the gains");
    return;
  }
  time_steps(
      state, [&](std::size_t k) { benchmark::DoNotOptimize(c.step(in.slave[k], in.master[k], in.desired[k])); },
      [&] { return !c.fault(); });
}

void bm_c_friction_drive(benchmark::State& state, rt::FrictionDriveLaw law) {
  const rt::FrictionDriveGains g = friction_drive_gains(law);
  const FrictionDriveInputs in = friction_drive_inputs(g.master_radius, g.slave_radius);
  const smc_friction_drive_gains cg{static_cast<int>(g.law), g.k, g.kp, g.ki, g.master_radius, g.slave_radius,
                                    g.ts, g.u_max};
  smc_friction_drive c{};
  if (smc_friction_drive_setup(&c, &cg) != SMC_FRICTION_DRIVE_OK) {
    state.SkipWithError("smc_friction_drive_setup rejected the gains");
    return;
  }
  time_steps(
      state,
      [&](std::size_t k) {
        benchmark::DoNotOptimize(smc_friction_drive_step(&c, in.slave[k], in.master[k], in.desired[k]));
      },
      [&] { return smc_friction_drive_fault(&c) == 0; });
}

// ---------------------------------------------------------------------- seed 003

/// Hydraulic exciter at 10 kHz: a 10 mm, 2-period sine road reference; the table follows
/// 1 ms late with noise, the chamber pressures deliver about the force the ISMC asks for
/// (m (g + (c/m) ż + ẍr)) around the mid pressure, with a 50 N ripple and 20 N noise.
struct ExciterInputs {
  std::vector<rt::ExciterMeasurement> x;
  std::vector<rt::ExciterReference> r;
};

ExciterInputs exciter_inputs(const rt::IsmcBacksteppingGains& g) {
  const double ts = g.ts, amplitude = 0.01, lateness = 1e-3;
  const double w = cycle_frequency(2.0, ts), w_ripple = cycle_frequency(7.0, ts);
  const double mid = 0.5 * (g.supply_pressure + g.tank_pressure);
  SensorNoise noise(4u);
  ExciterInputs in;
  in.x.resize(kSamples);
  in.r.resize(kSamples);
  for (std::size_t k = 0; k < kSamples; ++k) {
    const double t = time_of(k, ts), tl = t - lateness;
    in.r[k] = {amplitude * std::sin(w * t), amplitude * w * std::cos(w * t), -amplitude * w * w * std::sin(w * t)};
    const double z = amplitude * std::sin(w * tl) + noise(1e-6);
    const double zdot = amplitude * w * std::cos(w * tl) + noise(1e-4);
    const double force = g.mass * (g.gravity + g.damping / g.mass * zdot + in.r[k].acceleration) +
                         50.0 * std::sin(w_ripple * t) + noise(20.0);
    const double dp = force / g.area_1;
    in.x[k] = {z, zdot, mid + 0.5 * dp, mid - 0.5 * dp};
  }
  return in;
}

void bm_ismc_backstepping(benchmark::State& state, rt::ExciterDifferentiator differentiator) {
  const rt::IsmcBacksteppingGains g = smc_test::exciter_ismc_gains(rt::ExciterSurface::integral, differentiator);
  const ExciterInputs in = exciter_inputs(g);
  rt::IsmcBackstepping c;
  if (c.setup(g) != rt::IsmcBacksteppingStatus::ok) {
    state.SkipWithError("IsmcBackstepping::setup rejected the gains");
    return;
  }
  time_steps(
      state, [&](std::size_t k) { benchmark::DoNotOptimize(c.step(in.x[k], in.r[k])); },
      [&] { return !c.fault(); });
}

void bm_c_ismc_backstepping(benchmark::State& state, rt::ExciterDifferentiator differentiator) {
  const rt::IsmcBacksteppingGains g = smc_test::exciter_ismc_gains(rt::ExciterSurface::integral, differentiator);
  const ExciterInputs in = exciter_inputs(g);
  const smc_ismc_backstepping_gains cg{static_cast<int>(g.surface),
                                       static_cast<int>(g.differentiator),
                                       static_cast<int>(g.flow_law),
                                       g.mass,
                                       g.damping,
                                       g.gravity,
                                       g.area_1,
                                       g.area_2,
                                       g.volume_1,
                                       g.volume_2,
                                       g.bulk_modulus,
                                       g.flow_gain,
                                       g.supply_pressure,
                                       g.tank_pressure,
                                       g.n1,
                                       g.n2,
                                       g.lambda,
                                       g.rho,
                                       g.phi,
                                       g.k_e,
                                       g.k0,
                                       g.phi0,
                                       g.alpha,
                                       g.gamma,
                                       g.tau_d,
                                       g.levant_l,
                                       g.ts,
                                       g.u_max};
  // The C API takes x = {z, ż, P1, P2} and r = {xr, ẋr, ẍr} as arrays.
  std::vector<double> x(4 * kSamples), r(3 * kSamples);
  for (std::size_t k = 0; k < kSamples; ++k) {
    x[4 * k] = in.x[k].position;
    x[4 * k + 1] = in.x[k].velocity;
    x[4 * k + 2] = in.x[k].pressure_1;
    x[4 * k + 3] = in.x[k].pressure_2;
    r[3 * k] = in.r[k].position;
    r[3 * k + 1] = in.r[k].velocity;
    r[3 * k + 2] = in.r[k].acceleration;
  }
  smc_ismc_backstepping c{};
  if (smc_ismc_backstepping_setup(&c, &cg) != SMC_ISMC_BACKSTEPPING_OK) {
    state.SkipWithError("smc_ismc_backstepping_setup rejected the gains");
    return;
  }
  time_steps(
      state,
      [&](std::size_t k) { benchmark::DoNotOptimize(smc_ismc_backstepping_step(&c, &x[4 * k], &r[3 * k])); },
      [&] { return smc_ismc_backstepping_fault(&c) == 0; });
}

/// The ideal force of the exciter (about 2.9 kN) with an 800 N, 1-period sine at 10 kHz and
/// 1 N noise: |ḟ| ≈ 1.2e4 N/s < απ/2 and |f̈| ≈ 1.9e5 N/s² < L, inside both bounds.
std::vector<double> force_signal() {
  constexpr double ts = 1e-4;
  const double w = cycle_frequency(1.0, ts);
  SensorNoise noise(5u);
  std::vector<double> f(kSamples);
  for (std::size_t k = 0; k < kSamples; ++k) {
    f[k] = 2845.0 + 800.0 * std::sin(w * time_of(k, ts)) + noise(1.0);
  }
  return f;
}

void bm_atan_differentiator(benchmark::State& state) {
  const std::vector<double> f = force_signal();
  rt::AtanDifferentiator d;
  if (!d.setup(3e4, 0.05, 2e-3, 1e-4)) {
    state.SkipWithError("AtanDifferentiator::setup rejected the parameters");
    return;
  }
  time_steps(
      state, [&](std::size_t k) { benchmark::DoNotOptimize(d.step(f[k])); },
      [&] { return std::isfinite(d.estimate()); });
}

void bm_levant_differentiator(benchmark::State& state) {
  const std::vector<double> f = force_signal();
  rt::LevantDifferentiator d;
  if (!d.setup(2e5, 1e-4)) {
    state.SkipWithError("LevantDifferentiator::setup rejected the parameters");
    return;
  }
  time_steps(
      state, [&](std::size_t k) { benchmark::DoNotOptimize(d.step(f[k])); },
      [&] { return std::isfinite(d.estimate()); });
}

// ---------------------------------------------------------------------- seed 004

/// Electropneumatic actuator at 1 kHz: the references come from the lag cascades of the
/// seed-004 loop (position: order 4, 60 rad/s, of a 0.1 m sine; pressure: order 2, 30 rad/s,
/// of 3 ± 0.5 bar), recorded over their second period so that the cycle is seamless. The
/// measurement is 1 mm / 2 kPa off the reference with noise; p_N is the pressure that gives
/// about the reference acceleration.
struct PneumaticInputs {
  std::vector<rt::PneumaticMeasurement> x;
  std::vector<rt::PneumaticReference> r;
};

PneumaticInputs pneumatic_inputs(const rt::ElectropneumaticSmcGains& g) {
  const double ts = g.ts;
  const double w_position = cycle_frequency(2.0, ts), w_pressure = cycle_frequency(1.0, ts);
  const double w_offset = cycle_frequency(9.0, ts);
  rt::LagCascadeReference position, pressure;
  (void)position.setup(4, 60.0, ts);
  (void)pressure.setup(2, 30.0, ts);
  pressure.reset(3e5);
  SensorNoise noise(6u);
  PneumaticInputs in;
  in.x.resize(kSamples);
  in.r.resize(kSamples);
  for (std::size_t pass = 0; pass < 2; ++pass) {
    for (std::size_t k = 0; k < kSamples; ++k) {
      const double t = time_of(k, ts);
      const rt::ReferenceSample y = position.step(0.1 * std::sin(w_position * t));
      const rt::ReferenceSample p = pressure.step(3e5 + 5e4 * std::sin(w_pressure * t));
      in.r[k] = {y.value, y.rate, y.acceleration, y.jerk, p.value, p.rate};
    }
  }
  for (std::size_t k = 0; k < kSamples; ++k) {
    const double t = time_of(k, ts);
    const rt::PneumaticReference& r = in.r[k];
    const double y = r.position + 1e-3 * std::sin(w_offset * t) + noise(1e-5);
    const double v = r.velocity + noise(1e-3);
    const double pp = r.pressure + 2e3 * std::cos(w_offset * t) + noise(200.0);
    const double pn = (g.area_p * pp - g.viscous_friction * v - (g.area_p - g.area_n) * g.atmospheric_pressure -
                       g.mass * r.acceleration) /
                          g.area_n +
                      noise(500.0);
    in.x[k] = {y, v, pp, pn};
  }
  return in;
}

void bm_electropneumatic(benchmark::State& state, rt::PneumaticLaw law) {
  const rt::ElectropneumaticSmcGains g = smc_test::electropneumatic_gains(law);
  const PneumaticInputs in = pneumatic_inputs(g);
  rt::ElectropneumaticSmc c;
  if (c.setup(g) != rt::ElectropneumaticSmcStatus::ok) {
    state.SkipWithError("ElectropneumaticSmc::setup rejected the gains");
    return;
  }
  time_steps(
      state,
      [&](std::size_t k) {
        const rt::PneumaticCommand u = c.step(in.x[k], in.r[k]);
        benchmark::DoNotOptimize(u.u_p);
        benchmark::DoNotOptimize(u.u_n);
      },
      [&] { return !c.fault(); });
}

void bm_c_electropneumatic(benchmark::State& state, rt::PneumaticLaw law) {
  const rt::ElectropneumaticSmcGains g = smc_test::electropneumatic_gains(law);
  const PneumaticInputs in = pneumatic_inputs(g);
  const smc_electropneumatic_gains cg = smc_test::electropneumatic_c_gains(g);
  // The C API takes x = {y, v, p_P, p_N} and r = {y_d, ẏ_d, ÿ_d, y_d''', p_Pd, ṗ_Pd} as arrays.
  std::vector<double> x(4 * kSamples), r(6 * kSamples);
  for (std::size_t k = 0; k < kSamples; ++k) {
    const rt::PneumaticMeasurement& m = in.x[k];
    const rt::PneumaticReference& ref = in.r[k];
    const double xs[4] = {m.position, m.velocity, m.pressure_p, m.pressure_n};
    const double rs[6] = {ref.position, ref.velocity, ref.acceleration, ref.jerk, ref.pressure, ref.pressure_rate};
    for (std::size_t i = 0; i < 4; ++i) x[4 * k + i] = xs[i];
    for (std::size_t i = 0; i < 6; ++i) r[6 * k + i] = rs[i];
  }
  static smc_electropneumatic c;
  if (smc_electropneumatic_setup(&c, &cg) != SMC_ELECTROPNEUMATIC_OK) {
    state.SkipWithError("smc_electropneumatic_setup rejected the gains");
    return;
  }
  double u[2] = {0.0, 0.0};
  time_steps(
      state,
      [&](std::size_t k) {
        smc_electropneumatic_step(&c, &x[4 * k], &r[6 * k], u);
        benchmark::DoNotOptimize(u[0]);
        benchmark::DoNotOptimize(u[1]);
      },
      [&] { return smc_electropneumatic_fault(&c) == 0; });
}

/// The position reference of seed 004 alone: order-4 lag cascade at 60 rad/s, 1 kHz, fed a
/// sampled 0.1 m sine with 0.1 mm noise (a jittery target exercises the full update).
void bm_lag_cascade_reference(benchmark::State& state) {
  constexpr double ts = 1e-3;
  const double w = cycle_frequency(2.0, ts);
  SensorNoise noise(7u);
  std::vector<double> target(kSamples);
  for (std::size_t k = 0; k < kSamples; ++k) {
    target[k] = 0.1 * std::sin(w * time_of(k, ts)) + noise(1e-4);
  }
  rt::LagCascadeReference f;
  if (!f.setup(4, 60.0, ts)) {
    state.SkipWithError("LagCascadeReference::setup rejected the parameters");
    return;
  }
  time_steps(
      state,
      [&](std::size_t k) {
        const rt::ReferenceSample s = f.step(target[k]);
        benchmark::DoNotOptimize(s.value);
        benchmark::DoNotOptimize(s.rate);
        benchmark::DoNotOptimize(s.acceleration);
        benchmark::DoNotOptimize(s.jerk);
      },
      [&] { return std::isfinite(f.sample().value); });
}

// ------------------------------------------------------------------ registration

void add(const std::string& name, std::function<void(benchmark::State&)> fn) {
  benchmark::RegisterBenchmark(name.c_str(), [fn](benchmark::State& state) { fn(state); })
      ->Unit(benchmark::kNanosecond);
}

void register_benchmarks() {
  using Law = rt::FrictionDriveLaw;
  using Diff = rt::ExciterDifferentiator;
  using Pneu = rt::PneumaticLaw;
  add("DelaySmc", bm_delay_smc);
  add("Pid", bm_pid);
  add("DiscreteSmc", bm_discrete_smc);
  add("ScheduledProportional", bm_scheduled_proportional);
  add("FrictionDriveControl/kinematic", [](benchmark::State& s) { bm_friction_drive(s, Law::kinematic); });
  add("FrictionDriveControl/master_slave", [](benchmark::State& s) { bm_friction_drive(s, Law::master_slave); });
  add("FrictionDriveControl/robust", [](benchmark::State& s) { bm_friction_drive(s, Law::robust); });
  add("IsmcBackstepping/atan_smd", [](benchmark::State& s) { bm_ismc_backstepping(s, Diff::atan_smd); });
  add("IsmcBackstepping/levant", [](benchmark::State& s) { bm_ismc_backstepping(s, Diff::levant); });
  add("ElectropneumaticSmc/classic_smc", [](benchmark::State& s) { bm_electropneumatic(s, Pneu::classic_smc); });
  add("ElectropneumaticSmc/adaptive_smc", [](benchmark::State& s) { bm_electropneumatic(s, Pneu::adaptive_smc); });
  add("LagCascadeReference/order4", bm_lag_cascade_reference);
  add("AtanDifferentiator", bm_atan_differentiator);
  add("LevantDifferentiator", bm_levant_differentiator);
  add("C/smc_delay_smc_step", bm_c_delay_smc);
  add("C/smc_pid_step", bm_c_pid);
  add("C/smc_discrete_smc_step", bm_c_discrete_smc);
  add("C/smc_friction_drive_step/kinematic", [](benchmark::State& s) { bm_c_friction_drive(s, Law::kinematic); });
  add("C/smc_friction_drive_step/master_slave",
      [](benchmark::State& s) { bm_c_friction_drive(s, Law::master_slave); });
  add("C/smc_friction_drive_step/robust", [](benchmark::State& s) { bm_c_friction_drive(s, Law::robust); });
  add("C/smc_ismc_backstepping_step/atan_smd",
      [](benchmark::State& s) { bm_c_ismc_backstepping(s, Diff::atan_smd); });
  add("C/smc_ismc_backstepping_step/levant", [](benchmark::State& s) { bm_c_ismc_backstepping(s, Diff::levant); });
  add("C/smc_electropneumatic_step/classic_smc",
      [](benchmark::State& s) { bm_c_electropneumatic(s, Pneu::classic_smc); });
  add("C/smc_electropneumatic_step/adaptive_smc",
      [](benchmark::State& s) { bm_c_electropneumatic(s, Pneu::adaptive_smc); });
}

}  // namespace

int main(int argc, char** argv) {
  if (!allocation_counter_is_live()) {
    std::fprintf(stderr,
                 "runtime_bench: the counting operator new is not in use (a memory checker replaced it?); "
                 "allocs_per_step would be meaningless\n");
    return 2;
  }
  register_benchmarks();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) {
    return 2;
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
