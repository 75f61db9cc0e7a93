// Uncertainty sets and the deterministic sampler (verify/uncertainty.hpp): validation messages
// naming the field, nominal point and box corners, a sample stream that depends only on
// (seed, index), distributions within bounds and with the right moments, the unit-cube map.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "smc/verify/uncertainty.hpp"

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

using smc::verify::UncertainParameter;
using smc::verify::UncertaintySet;

UncertaintySet three_kinds() {
  UncertaintySet set;
  set.parameters = {UncertainParameter::uniform("mass", 1.0, 3.0),
                    UncertainParameter::normal("friction", 10.0, 2.0, 7.0, 14.0),
                    UncertainParameter::fixed("gain", 0.5)};
  return set;
}

/// Message of the std::invalid_argument thrown by f ("" if none).
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(UncertaintyParameter, FactoriesValidateAndMessagesNameTheField) {
  EXPECT_NO_THROW(three_kinds().validate());
  EXPECT_NO_THROW(UncertainParameter::normal("x", 0.0, 1.0).validate());
  EXPECT_NO_THROW(UncertainParameter::uniform("x", 2.0, 2.0).validate());  // degenerate box side

  const auto msg = [](const UncertainParameter& p) { return error_of([&] { p.validate(); }); };
  EXPECT_TRUE(contains(msg(UncertainParameter::uniform("", 0.0, 1.0)), "UncertainParameter.name:"));
  const std::string reversed = msg(UncertainParameter::uniform("mass", 3.0, 1.0));
  EXPECT_TRUE(contains(reversed, "UncertainParameter.high:")) << reversed;
  EXPECT_TRUE(contains(reversed, "'mass'")) << reversed;
  EXPECT_TRUE(contains(msg(UncertainParameter::uniform("m", -kInf, 1.0)), "UncertainParameter.low:"));
  EXPECT_TRUE(contains(msg(UncertainParameter::uniform("m", 0.0, kNaN)), "UncertainParameter.high:"));
  EXPECT_TRUE(contains(msg(UncertainParameter::normal("n", kNaN, 1.0)), "UncertainParameter.mean:"));
  EXPECT_TRUE(contains(msg(UncertainParameter::normal("n", 0.0, 0.0)), "UncertainParameter.std_dev:"));
  EXPECT_TRUE(contains(msg(UncertainParameter::normal("n", 0.0, -1.0)), "UncertainParameter.std_dev:"));
  EXPECT_TRUE(contains(msg(UncertainParameter::normal("n", 0.0, 1.0, 1.0, 1.0)), "UncertainParameter.high:"));
  // [5σ, 6σ] holds ~3e-7 of the probability: rejection sampling would only clamp.
  const std::string far = msg(UncertainParameter::normal("n", 0.0, 1.0, 5.0, 6.0));
  EXPECT_TRUE(contains(far, "UncertainParameter.low:")) << far;
  EXPECT_TRUE(contains(msg(UncertainParameter::fixed("f", kInf)), "UncertainParameter.value:"));
}

TEST(UncertaintySet, ValidateReportsDuplicatesAndBadVertices) {
  UncertaintySet dup = three_kinds();
  dup.parameters.push_back(UncertainParameter::uniform("mass", 0.0, 1.0));
  const std::string d = error_of([&] { dup.validate(); });
  EXPECT_TRUE(contains(d, "UncertaintySet.parameters: duplicate name 'mass'")) << d;

  UncertaintySet v = three_kinds();
  v.vertices = {{{"mass", 1.0}}, {{"mass", 2.0}, {"damping", 1.0}}};
  const std::string unknown = error_of([&] { v.validate(); });
  EXPECT_TRUE(contains(unknown, "UncertaintySet.vertices[1]: unknown parameter 'damping'")) << unknown;

  v.vertices = {{{"mass", 5.0}}};
  const std::string outside = error_of([&] { v.validate(); });
  EXPECT_TRUE(contains(outside, "UncertaintySet.vertices[0]: 'mass' = 5 lies outside [1, 3]")) << outside;
  v.vertices = {{{"friction", 6.0}}};
  EXPECT_TRUE(contains(error_of([&] { v.validate(); }), "UncertaintySet.vertices[0]"));
  v.vertices = {{{"gain", 0.6}}};
  EXPECT_TRUE(contains(error_of([&] { v.validate(); }), "fixed value"));
  v.vertices = {{{"mass", kNaN}}};
  EXPECT_TRUE(contains(error_of([&] { v.validate(); }), "must be finite"));
  v.vertices = {{{"mass", 3.0}, {"friction", 7.0}, {"gain", 0.5}}};
  EXPECT_NO_THROW(v.validate());

  UncertaintySet bad_param = three_kinds();
  bad_param.parameters[1].std_dev = 0.0;
  EXPECT_TRUE(contains(error_of([&] { bad_param.validate(); }), "UncertainParameter.std_dev:"));
  EXPECT_NO_THROW(UncertaintySet{}.validate());
}

TEST(UncertaintySet, NominalCompleteAndBoxVertices) {
  UncertaintySet set = three_kinds();
  set.parameters.push_back(UncertainParameter::uniform("stiffness", -1.0, 1.0));
  const auto nominal = set.nominal();
  EXPECT_EQ(nominal.at("mass"), 2.0);
  EXPECT_EQ(nominal.at("friction"), 10.0);
  EXPECT_EQ(nominal.at("gain"), 0.5);
  EXPECT_EQ(nominal.at("stiffness"), 0.0);
  EXPECT_EQ(set.dimension(), 3U);

  const auto completed = set.complete({{"mass", 1.5}});
  EXPECT_EQ(completed.size(), 4U);
  EXPECT_EQ(completed.at("mass"), 1.5);
  EXPECT_EQ(completed.at("stiffness"), 0.0);
  EXPECT_THROW(set.complete({{"nope", 1.0}}), std::invalid_argument);

  const auto corners = set.box_vertices();
  ASSERT_EQ(corners.size(), 4U);  // mass × stiffness
  EXPECT_EQ(corners[0].at("mass"), 1.0);
  EXPECT_EQ(corners[0].at("stiffness"), -1.0);
  EXPECT_EQ(corners[1].at("mass"), 3.0);
  EXPECT_EQ(corners[1].at("stiffness"), -1.0);
  EXPECT_EQ(corners[2].at("mass"), 1.0);
  EXPECT_EQ(corners[2].at("stiffness"), 1.0);
  EXPECT_EQ(corners[3].at("mass"), 3.0);
  for (const auto& c : corners) {
    EXPECT_EQ(c.at("friction"), 10.0);
    EXPECT_EQ(c.at("gain"), 0.5);
  }
  EXPECT_EQ(UncertaintySet{}.box_vertices().size(), 1U);

  UncertaintySet many;
  for (int i = 0; i < 17; ++i) many.parameters.push_back(UncertainParameter::uniform("p" + std::to_string(i), 0, 1));
  const std::string too_many = error_of([&] { many.box_vertices(); });
  EXPECT_TRUE(contains(too_many, "UncertaintySet.parameters:")) << too_many;
  many.parameters.pop_back();
  EXPECT_EQ(many.box_vertices().size(), 65536U);
}

TEST(UncertaintySampling, StreamDependsOnlyOnSeedAndIndex) {
  const UncertaintySet set = three_kinds();
  const auto alone = smc::verify::sample(set, 42, 17);
  for (std::uint64_t i = 0; i < 40; ++i) (void)smc::verify::sample(set, 42, i);
  const auto after_others = smc::verify::sample(set, 42, 17);
  EXPECT_EQ(alone, after_others);  // exact: std::map<std::string, double> ==
  EXPECT_NE(smc::verify::sample(set, 43, 17), alone);
  EXPECT_NE(smc::verify::sample(set, 42, 18), alone);
  EXPECT_EQ(alone.at("gain"), 0.5);

  // A parameter's values do not depend on the other parameters of the set.
  UncertaintySet more = set;
  more.parameters.insert(more.parameters.begin(), UncertainParameter::normal("extra", 0.0, 1.0));
  const auto with_extra = smc::verify::sample(more, 42, 17);
  EXPECT_EQ(with_extra.at("mass"), alone.at("mass"));
  EXPECT_EQ(with_extra.at("friction"), alone.at("friction"));

  // Seeds 0 and index 0 are ordinary.
  EXPECT_NE(smc::verify::sample(set, 0, 0), smc::verify::sample(set, 0, 1));
  EXPECT_NE(smc::verify::sample(set, 0, 0), smc::verify::sample(set, 1, 0));
}

TEST(UncertaintySampling, DistributionsStayInBoundsWithTheRightMoments) {
  UncertaintySet set;
  set.parameters = {UncertainParameter::uniform("u", -2.0, 6.0), UncertainParameter::normal("n", 3.0, 0.5),
                    UncertainParameter::normal("t", 0.0, 1.0, -1.0, 1.0)};
  const int n = 20000;
  double sum_u = 0, sum_n = 0, sum_n2 = 0, sum_t = 0, sum_t2 = 0;
  for (int i = 0; i < n; ++i) {
    const auto p = smc::verify::sample(set, 2024, static_cast<std::uint64_t>(i));
    const double u = p.at("u"), x = p.at("n"), t = p.at("t");
    ASSERT_GE(u, -2.0);
    ASSERT_LE(u, 6.0);
    ASSERT_GE(t, -1.0);
    ASSERT_LE(t, 1.0);
    sum_u += u;
    sum_n += x;
    sum_n2 += x * x;
    sum_t += t;
    sum_t2 += t * t;
  }
  const double dn = n;
  // Uniform: mean 2, σ = 8/√12 ≈ 2.31 → standard error 0.016.
  EXPECT_NEAR(sum_u / dn, 2.0, 0.07);
  // Normal N(3, 0.5²): standard error of the mean 0.0035, of σ ≈ 0.0025.
  const double mean_n = sum_n / dn;
  EXPECT_NEAR(mean_n, 3.0, 0.015);
  EXPECT_NEAR(std::sqrt(sum_n2 / dn - mean_n * mean_n), 0.5, 0.012);
  // Standard normal truncated to [−1, 1]: mean 0, σ² = 1 − 2φ(1)/(2Φ(1) − 1) = 0.291125.
  const double mean_t = sum_t / dn;
  EXPECT_NEAR(mean_t, 0.0, 0.016);
  EXPECT_NEAR(std::sqrt(sum_t2 / dn - mean_t * mean_t), std::sqrt(0.291125), 0.01);
}

TEST(UncertaintySampling, UnitSampleAndFromUnit) {
  const UncertaintySet set = three_kinds();
  const auto u = smc::verify::unit_sample(set, 9, 3);
  ASSERT_EQ(u.size(), 2U);
  for (const double x : u) {
    EXPECT_GE(x, 0.0);
    EXPECT_LT(x, 1.0);
  }
  EXPECT_EQ(u, smc::verify::unit_sample(set, 9, 3));
  EXPECT_NE(u, smc::verify::unit_sample(set, 9, 4));

  const auto low = smc::verify::from_unit(set, {0.0, 0.0});
  EXPECT_EQ(low.at("mass"), 1.0);
  EXPECT_NEAR(low.at("friction"), 7.0, 1e-9);  // truncation bound (mean − 1.5σ)
  EXPECT_EQ(low.at("gain"), 0.5);
  const auto high = smc::verify::from_unit(set, {1.0, 1.0});
  EXPECT_EQ(high.at("mass"), 3.0);
  EXPECT_NEAR(high.at("friction"), 14.0, 1e-9);
  // Untruncated normal: the median at 1/2, ±6σ at the cube's faces, Φ⁻¹(0.975) = 1.959964.
  UncertaintySet normal;
  normal.parameters = {UncertainParameter::normal("n", 1.0, 2.0)};
  EXPECT_NEAR(smc::verify::from_unit(normal, {0.5}).at("n"), 1.0, 1e-12);
  EXPECT_NEAR(smc::verify::from_unit(normal, {0.0}).at("n"), 1.0 - 12.0, 1e-9);
  const double p975 = (0.975 - std::erfc(6.0 / std::sqrt(2.0)) / 2) / (1.0 - std::erfc(6.0 / std::sqrt(2.0)));
  EXPECT_NEAR(smc::verify::from_unit(normal, {p975}).at("n"), 1.0 + 2.0 * 1.959964, 1e-5);

  EXPECT_THROW(smc::verify::from_unit(set, {0.5}), std::invalid_argument);
  EXPECT_THROW(smc::verify::from_unit(set, {0.5, 1.5}), std::invalid_argument);
  EXPECT_THROW(smc::verify::from_unit(set, {kNaN, 0.5}), std::invalid_argument);
}

}  // namespace
