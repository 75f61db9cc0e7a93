// Closed-loop metrics on synthetic signals with known answers, and requirement margins.
#include "smc/verify/metrics.hpp"
#include "smc/verify/requirement.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>

namespace {

using namespace smc::verify;

const double kPi = std::acos(-1.0);

// A series with y(t), r(t), one command u(t) and optionally s(t) sampled every dt on [0, T].
TimeSeries synthetic(double T, double dt, const std::function<double(double)>& y,
                     const std::function<double(double)>& r,
                     const std::function<double(double)>& u = [](double) { return 0.0; },
                     const std::function<double(double)>* s = nullptr) {
  TimeSeries ts;
  ts.command_names = {"u"};
  ts.command.assign(1, {});
  if (s != nullptr) {
    ts.signal_names = {"s"};
    ts.signals.assign(1, {});
  }
  const auto n = static_cast<std::size_t>(std::llround(T / dt));
  for (std::size_t k = 0; k <= n; ++k) {
    const double t = dt * static_cast<double>(k);
    ts.time.push_back(t);
    ts.reference.push_back(r(t));
    ts.output.push_back(y(t));
    ts.measurement.push_back(y(t));
    ts.command[0].push_back(u(t));
    if (s != nullptr) ts.signals[0].push_back((*s)(t));
  }
  return ts;
}

double one(double) { return 1.0; }

TEST(Metrics, DefaultOptionsValidate) { EXPECT_NO_THROW(MetricOptions{}.validate()); }

TEST(Metrics, FirstOrderStepResponse) {
  const double tau = 0.4;
  const TimeSeries ts = synthetic(4.0, 1e-4, [&](double t) { return 1.0 - std::exp(-t / tau); }, one);
  MetricOptions o;
  o.settling_fraction = 0.02;
  const Metrics m = compute_metrics(ts, {0.0}, o);
  ASSERT_EQ(m.segments.size(), 1U);
  const SegmentMetrics& s = m.segments[0];
  EXPECT_NEAR(s.rise_time, tau * std::log(9.0), 1e-6);
  EXPECT_NEAR(s.settling_time, tau * std::log(50.0), 1e-6);
  EXPECT_EQ(s.overshoot_percent, 0.0);
  EXPECT_NEAR(s.step, 1.0, 1e-15);
  EXPECT_NEAR(s.max_error, 1.0, 1e-15);
  // ∫ e² = τ/2 (1 − e^(−2T/τ)) on [0, 4]; the SSE over the last 20 %: mean of e^(−t/τ).
  EXPECT_NEAR(s.rms_error, std::sqrt(tau / 2.0 * (1.0 - std::exp(-2.0 * 4.0 / tau)) / 4.0), 1e-7);
  const double sse = tau * (std::exp(-3.2 / tau) - std::exp(-4.0 / tau)) / 0.8;
  EXPECT_NEAR(s.steady_state_error, sse, 1e-9);
  EXPECT_FALSE(s.limit_cycle.detected);
  // Without a sliding variable the sliding metrics do not apply.
  EXPECT_TRUE(std::isnan(s.reaching_time));
}

TEST(Metrics, SecondOrderUnderdampedOvershoot) {
  const double zeta = 0.3, wn = 5.0;
  const double wd = wn * std::sqrt(1.0 - zeta * zeta);
  const auto y = [&](double t) {
    return 1.0 - std::exp(-zeta * wn * t) *
                     (std::cos(wd * t) + zeta / std::sqrt(1.0 - zeta * zeta) * std::sin(wd * t));
  };
  const TimeSeries ts = synthetic(6.0, 1e-4, y, one);
  const Metrics m = compute_metrics(ts, {0.0}, MetricOptions{});
  const double expected = 100.0 * std::exp(-zeta * kPi / std::sqrt(1.0 - zeta * zeta));
  EXPECT_NEAR(m.segments[0].overshoot_percent, expected, 1e-4);
  // The error decays: no limit cycle even though it oscillates.
  EXPECT_FALSE(m.segments[0].limit_cycle.detected);
}

TEST(Metrics, NegativeStepsAndSegments) {
  // 2 → 3 at t = 1 → 2 at t = 5, first-order responses with τ = 0.2 from the last level.
  const double tau = 0.2;
  const auto r = [](double t) { return t < 1.0 ? 2.0 : (t < 5.0 ? 3.0 : 2.0); };
  const auto y = [&](double t) {
    if (t < 1.0) return 2.0;
    if (t < 5.0) return 3.0 - std::exp(-(t - 1.0) / tau);
    const double y5 = 3.0 - std::exp(-4.0 / tau);
    return 2.0 + (y5 - 2.0) * std::exp(-(t - 5.0) / tau);
  };
  const TimeSeries ts = synthetic(9.0, 1e-4, y, r);
  const Metrics m = compute_metrics(ts, {0.0, 1.0, 5.0}, MetricOptions{});
  ASSERT_EQ(m.segments.size(), 3U);
  EXPECT_TRUE(std::isnan(m.segments[0].rise_time));  // no step in the first segment
  EXPECT_NEAR(m.segments[1].rise_time, tau * std::log(9.0), 1e-6);
  EXPECT_NEAR(m.segments[2].rise_time, tau * std::log(9.0), 1e-6);
  EXPECT_NEAR(m.segments[2].step, -1.0, 1e-6);
  EXPECT_EQ(m.segments[2].overshoot_percent, 0.0);
  const MetricTable table = m.table();
  EXPECT_NEAR(table.value("segment2.rise_time"), tau * std::log(9.0), 1e-6);
  EXPECT_NEAR(table.value("rise_time"), tau * std::log(9.0), 1e-6);  // worst over segments
  EXPECT_EQ(table.value("segments"), 3.0);
  EXPECT_THROW((void)table.value("segment7.rise_time"), std::invalid_argument);
  EXPECT_THROW((void)table.value("risetime"), std::invalid_argument);
}

TEST(Metrics, NeverSettledAndNeverRisenAreInfinite) {
  const TimeSeries ts = synthetic(2.0, 1e-3, [](double t) { return 0.5 * t / 2.0; }, one);
  const Metrics m = compute_metrics(ts, {0.0}, MetricOptions{});
  EXPECT_TRUE(std::isinf(m.segments[0].rise_time));
  EXPECT_TRUE(std::isinf(m.segments[0].settling_time));
}

TEST(Metrics, ControlEffortAndChattering) {
  // u alternates ±2 every sample of 1 ms: ∫u² = 4 T, ∫|u| = 2 T, total variation 4/sample.
  const double dt = 1e-3, T = 1.0;
  const TimeSeries ts = synthetic(
      T, dt, [](double) { return 1.0; }, one,
      [dt](double t) { return (std::llround(t / dt) % 2 == 0) ? 2.0 : -2.0; });
  const Metrics m = compute_metrics(ts, {0.0}, MetricOptions{});
  EXPECT_NEAR(m.overall.control_effort_l2, 4.0 * T, 1e-9);
  EXPECT_NEAR(m.overall.control_effort_l1, 2.0 * T, 1e-9);
  EXPECT_NEAR(m.overall.chattering_index, 4.0 / dt, 1e-6);
  const TimeSeries calm = synthetic(T, dt, [](double) { return 1.0; }, one, [](double) { return 0.7; });
  const Metrics c = compute_metrics(calm, {0.0}, MetricOptions{});
  EXPECT_EQ(c.overall.chattering_index, 0.0);
  EXPECT_NEAR(c.overall.control_effort_l2, 0.49 * T, 1e-12);
}

TEST(Metrics, ReachingTimeAndSlidingStatistics) {
  // s = 1 − t until 0.997, then a residual 0.003 + 0.002 sin(2π 50 t) (never below 0.001).
  const std::function<double(double)> s = [](double t) {
    return t < 0.997 ? 1.0 - t : 0.003 + 0.002 * std::sin(2.0 * kPi * 50.0 * (t - 0.997));
  };
  const TimeSeries ts = synthetic(3.0, 1e-4, [](double) { return 1.0; }, one,
                                  [](double) { return 0.0; }, &s);
  MetricOptions o;
  o.sliding_band = 0.01;
  const Metrics m = compute_metrics(ts, {0.0}, o);
  EXPECT_NEAR(m.segments[0].reaching_time, 0.99, 1e-9);
  EXPECT_NEAR(m.segments[0].s_max, 1.0, 1e-12);
  EXPECT_NEAR(m.segments[0].s_max_after_reaching, 0.01, 1e-9);  // the entry into the band
  // After reaching, the rms is the residual's, sqrt(0.003² + 0.002²/2) ≈ 0.00332, plus the
  // short entry from 0.01 to 0.003.
  EXPECT_NEAR(m.segments[0].s_rms_after_reaching, std::sqrt(9e-6 + 2e-6), 1e-4);
  o.sliding_band = 0.0;
  EXPECT_THROW((void)compute_metrics(ts, {0.0}, o), std::invalid_argument);
  o.sliding_band = 5e-4;
  EXPECT_TRUE(std::isinf(compute_metrics(ts, {0.0}, o).segments[0].reaching_time));
}

TEST(Metrics, SustainedOscillationIsALimitCycle) {
  const double amplitude = 0.05, period = 0.37;
  const TimeSeries ts = synthetic(
      10.0, 1e-3, [&](double t) { return 1.0 + amplitude * std::sin(2.0 * kPi * t / period); }, one);
  MetricOptions o;
  o.limit_cycle_threshold = 0.01;
  const Metrics m = compute_metrics(ts, {0.0}, o);
  const LimitCycle& lc = m.segments[0].limit_cycle;
  EXPECT_TRUE(lc.detected);
  EXPECT_NEAR(lc.period, period, 0.01 * period);
  EXPECT_NEAR(lc.amplitude, amplitude, 0.01 * amplitude);
  EXPECT_GE(lc.crossings, 20U);
  EXPECT_EQ(m.table().value("limit_cycle"), 1.0);
  // A threshold above the amplitude: not a limit cycle.
  o.limit_cycle_threshold = 0.06;
  EXPECT_FALSE(compute_metrics(ts, {0.0}, o).segments[0].limit_cycle.detected);
}

TEST(Metrics, LimitCycleSurvivesADriftingMean) {
  // A ramp under the oscillation is removed by the detrending (the least-squares line also
  // picks up a little of the sine, which biases the amplitude by a few per cent).
  std::vector<double> t, v;
  for (int k = 0; k <= 5000; ++k) {
    const double tk = 1e-3 * k;
    t.push_back(tk);
    v.push_back(0.3 * tk + 0.02 * std::sin(2.0 * kPi * tk / 0.5));
  }
  const LimitCycle lc = detect_limit_cycle(t, v, 0.01, MetricOptions{});
  EXPECT_TRUE(lc.detected);
  EXPECT_NEAR(lc.period, 0.5, 0.005);
  EXPECT_NEAR(lc.amplitude, 0.02, 0.003);
}

TEST(Metrics, DecayingOscillationIsNotALimitCycle) {
  const double period = 0.37;
  const TimeSeries ts = synthetic(
      10.0, 1e-3,
      [&](double t) { return 1.0 + 0.5 * std::exp(-t / 3.0) * std::sin(2.0 * kPi * t / period); },
      one);
  MetricOptions o;
  o.limit_cycle_threshold = 0.01;  // the final-window amplitude (≥ 0.09) is above it
  const Metrics m = compute_metrics(ts, {0.0}, o);
  const LimitCycle& lc = m.segments[0].limit_cycle;
  EXPECT_GT(lc.amplitude, 0.05);
  EXPECT_GE(lc.crossings, 4U);
  EXPECT_LT(lc.sustain_ratio, 0.7);  // e^(−2.5/3) ≈ 0.43 between the window's halves
  EXPECT_FALSE(lc.detected);
}

TEST(Metrics, NoiseBelowTheHysteresisIsNotCounted) {
  std::vector<double> t, v;
  for (int k = 0; k <= 4000; ++k) {
    t.push_back(1e-3 * k);
    v.push_back((k % 2 == 0 ? 1.0 : -1.0) * 0.004);  // ±0.004 alternating, below h = 0.005
  }
  const LimitCycle lc = detect_limit_cycle(t, v, 0.01, MetricOptions{});
  EXPECT_EQ(lc.crossings, 0U);
  EXPECT_FALSE(lc.detected);
}

TEST(Metrics, InvalidInputsThrow) {
  const TimeSeries ts = synthetic(1.0, 0.1, [](double) { return 1.0; }, one);
  EXPECT_THROW((void)compute_metrics(ts, std::vector<double>{}, MetricOptions{}), std::invalid_argument);
  EXPECT_THROW((void)compute_metrics(ts, {0.5, 0.2}, MetricOptions{}), std::invalid_argument);
  MetricOptions bad;
  bad.steady_state_fraction = 0.0;
  EXPECT_THROW((void)compute_metrics(ts, {0.0}, bad), std::invalid_argument);
  TimeSeries broken = ts;
  broken.output.pop_back();
  EXPECT_THROW((void)compute_metrics(broken, {0.0}, MetricOptions{}), std::invalid_argument);
}

TEST(Requirements, MarginSignsAndRelativeMargins) {
  const RequirementCheck inside = check_requirement({"settling_time", Comparison::at_most, 0.8}, 0.6);
  EXPECT_TRUE(inside.holds);
  EXPECT_NEAR(inside.margin, 0.2, 1e-15);
  EXPECT_NEAR(inside.relative_margin, 0.25, 1e-15);
  const RequirementCheck outside = check_requirement({"settling_time", Comparison::at_most, 0.8}, 1.0);
  EXPECT_FALSE(outside.holds);
  EXPECT_NEAR(outside.margin, -0.2, 1e-15);
  EXPECT_NEAR(outside.relative_margin, -0.25, 1e-15);
  const RequirementCheck low = check_requirement({"phase_margin", Comparison::at_least, 40.0}, 30.0);
  EXPECT_FALSE(low.holds);
  EXPECT_NEAR(low.margin, -10.0, 1e-15);
  const RequirementCheck high = check_requirement({"phase_margin", Comparison::at_least, 40.0}, 50.0);
  EXPECT_TRUE(high.holds);
  EXPECT_NEAR(high.relative_margin, 0.25, 1e-15);
  const RequirementCheck edge = check_requirement({"x", Comparison::at_most, 1.0}, 1.0);
  EXPECT_TRUE(edge.holds);
  EXPECT_EQ(edge.margin, 0.0);
  const RequirementCheck never = check_requirement({"x", Comparison::at_most, 1.0},
                                                   std::numeric_limits<double>::infinity());
  EXPECT_FALSE(never.holds);
  EXPECT_TRUE(std::isinf(never.margin) && never.margin < 0.0);
  const RequirementCheck undefined = check_requirement({"x", Comparison::at_most, 1.0}, std::nan(""));
  EXPECT_FALSE(undefined.holds);
  EXPECT_TRUE(std::isnan(undefined.margin));
  EXPECT_NE(undefined.summary().find("undefined"), std::string::npos);
  const RequirementCheck zero = check_requirement({"x", Comparison::at_most, 0.0}, -0.5);
  EXPECT_TRUE(zero.holds);
  EXPECT_TRUE(std::isnan(zero.relative_margin));
  EXPECT_NE(outside.summary().find("violated"), std::string::npos);
  EXPECT_NE(inside.summary().find("holds"), std::string::npos);
}

TEST(Requirements, ParseAndCheckAgainstAMetricTable) {
  const Requirement r = Requirement::parse("  segment1.overshoot_percent<= 5 ");
  EXPECT_EQ(r.metric, "segment1.overshoot_percent");
  EXPECT_EQ(r.comparison, Comparison::at_most);
  EXPECT_EQ(r.limit, 5.0);
  EXPECT_EQ(Requirement::parse("limit_cycle >= 1").comparison, Comparison::at_least);
  EXPECT_THROW((void)Requirement::parse("rise_time < 1"), std::invalid_argument);
  EXPECT_THROW((void)Requirement::parse("rise_time <= one"), std::invalid_argument);
  EXPECT_THROW((void)Requirement::parse("<= 1"), std::invalid_argument);

  MetricTable table;
  table.add("rise_time", 0.3);
  table.add("limit_cycle", 0.0);
  const RequirementReport ok = check_requirements(
      {Requirement::parse("rise_time <= 0.5"), Requirement::parse("limit_cycle <= 0")}, table);
  EXPECT_TRUE(ok.all_hold());
  EXPECT_NEAR(ok.worst_relative_margin(), 0.4, 1e-12);
  const RequirementReport bad = check_requirements({Requirement::parse("rise_time <= 0.2")}, table);
  EXPECT_FALSE(bad.all_hold());
  EXPECT_NE(bad.summary().find("0/1"), std::string::npos);
  EXPECT_THROW((void)check_requirements({Requirement::parse("settling <= 1")}, table),
               std::invalid_argument);
  // A metric the run did not produce: a failing NaN check, or no check.
  const std::vector<Requirement> two = {Requirement::parse("settling <= 1"), Requirement::parse("rise_time <= 0.5")};
  const RequirementReport failed = check_requirements(two, table, MissingMetric::fail);
  ASSERT_EQ(failed.checks.size(), 2U);
  EXPECT_FALSE(failed.checks[0].holds);
  EXPECT_TRUE(std::isnan(failed.checks[0].value));
  EXPECT_TRUE(failed.checks[1].holds);
  const RequirementReport skipped = check_requirements(two, table, MissingMetric::skip);
  ASSERT_EQ(skipped.checks.size(), 1U);
  EXPECT_EQ(skipped.checks[0].requirement.metric, "rise_time");
}

}  // namespace
