// Design files with physically impossible or contradictory values (issue "Reliability"):
// each of the five examples, mutated one value at a time, must be rejected when it is read,
// with one line naming file:line:column, the key and what was expected. The mutations: a
// non-positive mass or sample period, h_min > h_max, a weight matrix that is not positive
// definite, ragged or of the wrong size or with NaN, reversed ranges, a misspelt key (with
// the nearest valid key suggested), an unstable surface pole.
#include <gtest/gtest.h>

#include "test_files.hpp"

#include <fstream>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "smc/synth/recipes/eha.hpp"
#include "smc/synth/recipes/electropneumatic.hpp"
#include "smc/synth/recipes/friction_drive.hpp"
#include "smc/synth/recipes/hydraulic_exciter.hpp"
#include "smc/synth/recipes/spray_boom.hpp"

namespace smc::synth::recipes {
namespace {

const std::string kExamples = std::string(SMCSYNTH_TEST_DATA_DIR) + "/../../examples/";

using smc_test::text_of;

struct Mutation {
  std::string from, to;
  std::vector<std::string> expected;  ///< substrings of the one-line message
};

using Reader = std::function<void(const std::string&)>;

/// Applies each mutation to `example` and checks the reader's message.
void expect_rejections(const std::string& example, const Reader& read, const std::vector<Mutation>& mutations) {
  const std::string text = text_of(kExamples + example);
  ASSERT_FALSE(text.empty()) << example;
  EXPECT_NO_THROW(read(kExamples + example)) << "the unmodified example must be accepted";
  int n = 0;
  for (const auto& m : mutations) {
    const auto at = text.find(m.from);
    ASSERT_NE(at, std::string::npos) << example << ": " << m.from;
    const std::string path = ::testing::TempDir() + "invalid_" + std::to_string(n++) + "_" + example;
    std::ofstream(path) << text.substr(0, at) + m.to + text.substr(at + m.from.size());
    try {
      read(path);
      ADD_FAILURE() << example << ": accepted " << m.to;
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.find('\n'), std::string::npos) << "one line: " << what;
      EXPECT_EQ(what.rfind(path + ":", 0), 0U) << "names the file first: " << what;
      for (const auto& s : m.expected) EXPECT_NE(what.find(s), std::string::npos) << m.to << " -> " << what;
    }
  }
}

TEST(DesignFileValidation, SprayBoom) {
  expect_rejections("spray_boom.toml", [](const std::string& p) { (void)read_spray_boom_design(p); },
                    {{"sample_period = 0.001", "sample_period = 0.0", {"controller.sample_period"}},
                     {"sample_period = 0.001", "sample_period = -0.001", {"controller.sample_period"}},
                     {"h_min = 0.15", "h_min = 0.3", {"h_min"}},
                     {"h_min = 0.15", "h_min = -0.1", {"delay.h_min"}},
                     {"u_max = 12.0", "u_max = 0.0", {"controller.u_max"}},
                     {"gain_margin = 0.4", "gain_margin = 1.5", {"controller.gain_margin"}},
                     {"gain_margin = 0.4", "gain_margni = 0.4", {"gain_margni", "did you mean 'gain_margin'"}},
                     {"tolerance = 1e-4", "tolerance = nan", {"certificates.tolerance"}}});
}

TEST(DesignFileValidation, Eha) {
  expect_rejections("eha.toml", [](const std::string& p) { (void)read_eha_design(p); },
                    {{"sample_period = 0.001", "sample_period = 0.0", {"plant.sample_period"}},
                     {"Q = [[2.94e7, 0, 0], [0, 1.29e5, 0], [0, 0, 1]]", "Q = [[2.94e7, 0, 0], [0, -1.29e5, 0], [0, 0, 1]]",
                      {"surface.Q"}},
                     {"Q = [[2.94e7, 0, 0], [0, 1.29e5, 0], [0, 0, 1]]", "Q = [[2.94e7, 0, 0], [0, 1.29e5], [0, 0, 1]]",
                      {"surface.Q"}},
                     {"Q = [[2.94e7, 0, 0], [0, 1.29e5, 0], [0, 0, 1]]", "Q = [[2.94e7, 0], [0, 1.29e5]]", {"surface.Q"}},
                     {"Q = [[2.94e7, 0, 0], [0, 1.29e5, 0], [0, 0, 1]]", "Q = [[nan, 0, 0], [0, 1.29e5, 0], [0, 0, 1]]",
                      {"surface.Q"}},
                     {"Q = [[2.94e7, 0, 0], [0, 1.29e5, 0], [0, 0, 1]]", "Q = [[2.94e7, 0, 0], [0, 1.29e5, 0], [0, 0, \"x\"]]",
                      {"surface.Q"}},
                     {"epsilon = 0.05", "epsilon = -0.05", {"controller.epsilon"}},
                     {"u_max = 1000.0", "u_max = -1000.0", {"controller.u_max"}},
                     {"parameter_set = \"seed-001\"", "parameter_set = \"seed-001\"\noverrides = { mass = -20.0 }",
                      {"plant.overrides", "mass"}},
                     {"duration = 3.0", "duration = 0.0", {"duration"}}});
}

TEST(DesignFileValidation, FrictionDrive) {
  expect_rejections("friction_drive.toml", [](const std::string& p) { (void)read_friction_drive_design(p); },
                    {{"sample_period = 0.001", "sample_period = 0.0", {"controller.sample_period"}},
                     {"u_max = 20.0", "u_max = -20.0", {"controller.u_max"}},
                     {"k = 0.1 ", "k = -0.1 ", {"controller.k"}},
                     {"torque_bound = 1.0", "torque_bound = -1.0", {"disturbance.torque_bound"}},
                     {"parameter_set = \"seed-002\"", "parameter_set = \"seed-002\"\noverrides = { slave_radius = 0.0 }",
                      {"plant.overrides", "slave_radius"}},
                     {"law = \"robust\"", "law = \"robusst\"", {"controller.law"}}});
}

TEST(DesignFileValidation, HydraulicExciter) {
  expect_rejections("hydraulic_exciter.toml", [](const std::string& p) { (void)read_hydraulic_exciter_design(p); },
                    {{"sample_period = 1e-4", "sample_period = 0.0", {"controller.sample_period"}},
                     {"poles = [-20.0, -20.0]", "poles = [20.0, -20.0]", {"surface.poles"}},
                     {"poles = [-20.0, -20.0]", "poles = [-20.0]", {"surface.poles"}},
                     {"phi = 0.015", "phi = 0.0", {"controller.phi"}},
                     {"mass = 0.1 ", "mass = -0.1 ", {"uncertainty.mass"}},
                     {"parameter_set = \"seed-003\"", "parameter_set = \"seed-003\"\noverrides = { mass = -1.0 }",
                      {"plant.overrides", "mass"}},
                     {"k_e = 200.0", "k_ee = 200.0", {"k_ee", "did you mean 'k_e'"}}});
}

TEST(DesignFileValidation, Electropneumatic) {
  expect_rejections("electropneumatic.toml", [](const std::string& p) { (void)read_electropneumatic_design(p); },
                    {{"sample_period = 1e-3", "sample_period = 0.0", {"controller.sample_period"}},
                     {"c1_range = [100.0, 2500.0]", "c1_range = [2500.0, 100.0]", {"c1_range"}},
                     {"fit_range = [1e5, 7e5]", "fit_range = [7e5, 1e5]", {"fit_range"}},
                     {"theta_bound1 = 300.0", "theta_bound1 = -300.0", {"theta_bound1"}},
                     {"poles = [-20.0, -20.0]", "poles = [20.0, 20.0]", {"surface.poles"}},
                     {"parameter_set = \"seed-004\"", "parameter_set = \"seed-004\"\noverrides = { mass = -17.0 }",
                      {"plant.overrides", "mass"}},
                     {"max_relative_error = 0.1", "max_relative_error = 0.0", {"max_relative_error"}}});
}

}  // namespace
}  // namespace smc::synth::recipes
