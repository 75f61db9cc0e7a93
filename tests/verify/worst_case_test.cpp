// Worst-case search (verify/worst_case.hpp): it finds a planted failure region that random
// sampling with the same budget misses, reports the worst point with its margin and trace,
// is deterministic, and validates its options.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "smc/verify/campaign.hpp"
#include "smc/verify/worst_case.hpp"

namespace {

using smc::verify::SampleOutcome;
using smc::verify::UncertainParameter;
using smc::verify::UncertaintySet;

UncertaintySet box4() {
  UncertaintySet set;
  set.parameters = {UncertainParameter::uniform("mass", 10.0, 20.0), UncertainParameter::uniform("gain", 0.5, 1.5),
                    UncertainParameter::uniform("delay", 0.0, 0.1), UncertainParameter::uniform("friction", 0.0, 50.0),
                    UncertainParameter::fixed("supply", 7e5)};
  return set;
}

/// A smooth margin with a small failure ball (radius 0.05 in normalised units) around a point
/// off the corners: m = |x − c| − 0.05 (relative units), failing inside the ball.
SampleOutcome planted(std::uint64_t, const std::map<std::string, double>& p) {
  const double x[4] = {(p.at("mass") - 10.0) / 10.0, p.at("gain") - 0.5, p.at("delay") / 0.1, p.at("friction") / 50.0};
  const double c[4] = {0.83, 0.21, 0.67, 0.92};
  double d2 = 0.0;
  for (int i = 0; i < 4; ++i) d2 += (x[i] - c[i]) * (x[i] - c[i]);
  SampleOutcome o;
  o.min_margin = std::sqrt(d2) - 0.05;
  o.pass = o.min_margin >= 0.0;
  if (!o.pass) o.failure = "planted region";
  o.metrics = {{"distance", std::sqrt(d2)}};
  EXPECT_EQ(p.at("supply"), 7e5);
  return o;
}

SampleOutcome planted_fixed_guard(std::uint64_t, const std::map<std::string, double>& p) {
  SampleOutcome o;
  o.min_margin = p.at("mass") == 17.0 ? 1.0 : -1.0;
  return o;
}

TEST(WorstCase, FindsAPlantedFailureRegionThatRandomSamplingMisses) {
  const UncertaintySet set = box4();
  smc::verify::WorstCaseOptions options;
  options.global_evaluations = 150;
  options.local_evaluations = 150;
  const auto w = smc::verify::find_worst_case(set, &planted, options);
  EXPECT_EQ(w.status, smc::verify::WorstCaseStatus::counterexample_found) << w.summary();
  EXPECT_FALSE(w.pass);
  EXPECT_LT(w.min_margin, 0.0);
  EXPECT_NEAR(w.parameters.at("mass"), 18.3, 0.5);
  EXPECT_LE(w.evaluations, 300U);
  ASSERT_FALSE(w.trace.empty());
  for (std::size_t i = 1; i < w.trace.size(); ++i) EXPECT_LE(w.trace[i].second, w.trace[i - 1].second);
  // The same budget of random samples: the ball holds ~2.5e-5 of the box, so none fails.
  smc::verify::CampaignOptions mc;
  mc.samples = w.evaluations;
  mc.threads = 1;
  mc.seed = 7;
  const auto c = smc::verify::run_campaign(set, &planted, mc);
  EXPECT_EQ(c.failed, 0U) << c.summary();
  // Deterministic.
  const auto again = smc::verify::find_worst_case(set, &planted, options);
  EXPECT_EQ(again.min_margin, w.min_margin);
  EXPECT_EQ(again.evaluations, w.evaluations);
}

TEST(WorstCase, StopsAtTheFirstCounterexampleAndUsesTheGivenStarts) {
  const UncertaintySet set = box4();
  smc::verify::WorstCaseOptions options;
  options.global_evaluations = 0;
  options.local_evaluations = 200;
  options.stop_at_counterexample = true;
  options.starts = {{{"mass", 18.0}, {"gain", 0.7}, {"delay", 0.07}, {"friction", 45.0}}};
  const auto w = smc::verify::find_worst_case(set, &planted, options);
  EXPECT_EQ(w.status, smc::verify::WorstCaseStatus::counterexample_found) << w.summary();
  EXPECT_EQ(w.failure, "planted region");
}

TEST(WorstCase, RobustSetReportsNoCounterexampleAndFailedSimulationsAreWorst) {
  const UncertaintySet set = box4();
  smc::verify::WorstCaseOptions options;
  options.global_evaluations = 60;
  options.local_evaluations = 40;
  const auto robust = smc::verify::find_worst_case(
      set, [](std::uint64_t, const std::map<std::string, double>& p) {
        SampleOutcome o;
        o.min_margin = 0.2 + 0.01 * p.at("mass");
        return o;
      },
      options);
  EXPECT_EQ(robust.status, smc::verify::WorstCaseStatus::no_counterexample);
  EXPECT_NEAR(robust.min_margin, 0.3, 1e-6);  // at mass = 10
  const auto crash = smc::verify::find_worst_case(
      set, [](std::uint64_t, const std::map<std::string, double>& p) {
        SampleOutcome o;
        o.ok = p.at("delay") < 0.08;
        o.min_margin = 0.5;
        if (!o.ok) o.failure = "integration failed";
        return o;
      },
      options);
  EXPECT_EQ(crash.status, smc::verify::WorstCaseStatus::counterexample_found);
  EXPECT_EQ(crash.failure, "integration failed");
  EXPECT_GE(crash.parameters.at("delay"), 0.08);
}

TEST(WorstCase, OptionsAndTheDegenerateSet) {
  smc::verify::WorstCaseOptions bad;
  bad.global_evaluations = bad.local_evaluations = 0;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  bad = {};
  bad.max_seconds = 0.0;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  UncertaintySet fixed;
  fixed.parameters = {UncertainParameter::fixed("mass", 17.0)};
  const auto w = smc::verify::find_worst_case(fixed, &planted_fixed_guard, {});
  EXPECT_EQ(w.status, smc::verify::WorstCaseStatus::no_dimension);
  EXPECT_EQ(w.evaluations, 1U);
}

}  // namespace
