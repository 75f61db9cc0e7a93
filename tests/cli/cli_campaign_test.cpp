// `synth campaign FILE -o DIR`: a deterministic Monte Carlo campaign with the worst-case search,
// its files (campaign.json, campaign.md, worst.json), replaying the worst point with
// `synth simulate --params`, and usage errors.
#include <filesystem>
#include <string>

#include "cli_json.hpp"
#include "synth_runner.hpp"

namespace {

using smc::cli_test::describe;
using smc::cli_test::expect_usage_error;
using smc::cli_test::make_temp_dir;
using smc::cli_test::read_text;
using smc::cli_test::run_synth;
using smc::cli_test::write_text;

const std::string kEha = std::string(SMCSYNTH_SOURCE_DIR) + "/examples/eha_case3.toml";

TEST(CampaignCommand, RunsDeterministicallyWritesItsFilesAndTheWorstPointReplays) {
  const std::string dir = make_temp_dir();
  const auto a = run_synth({"campaign", kEha, "-o", dir + "/a", "--samples", "24", "--threads", "1", "--seed", "4",
                            "--worst-case", "--quiet"});
  ASSERT_EQ(a.exit_code, 0) << describe(a);
  EXPECT_NE(a.out.find("24 samples: 24 passed"), std::string::npos) << a.out;
  EXPECT_NE(a.out.find("worst case: no_counterexample"), std::string::npos) << a.out;
  const auto b = run_synth({"campaign", kEha, "-o", dir + "/b", "--samples", "24", "--threads", "2", "--seed", "4", "--quiet"});
  ASSERT_EQ(b.exit_code, 0) << describe(b);
  auto ja = nlohmann::json::parse(read_text(dir + "/a/campaign.json"));
  auto jb = nlohmann::json::parse(read_text(dir + "/b/campaign.json"));
  EXPECT_EQ(ja.at("metrics"), jb.at("metrics")) << "statistics must not depend on the thread count";
  EXPECT_EQ(ja.at("worst"), jb.at("worst"));
  EXPECT_EQ(ja.at("samples"), 24);
  EXPECT_TRUE(ja.contains("worst_case"));
  EXPECT_NE(read_text(dir + "/a/campaign.md").find("| metric | mean |"), std::string::npos);
  const std::string csv = dir + "/worst.csv";
  const auto r = run_synth({"simulate", kEha, "--scenario", "case-III-step-P1", "--params", dir + "/a/worst.json", "--csv", csv});
  EXPECT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_TRUE(std::filesystem::exists(csv));
  std::filesystem::remove_all(dir);
}

TEST(CampaignCommand, UsageErrors) {
  const std::string dir = make_temp_dir();
  const std::string no_campaign = std::string(SMCSYNTH_SOURCE_DIR) + "/examples/eha.toml";
  expect_usage_error({"campaign", no_campaign, "-o", dir + "/o"}, "has no [campaign] table");
  expect_usage_error({"campaign", kEha, "-o", dir + "/o", "--samples", "0"}, "--samples");
  const std::string bad = write_text(dir, "bad.json", "{\"parameters\": {\"plant.mass\": \"heavy\"}}");
  expect_usage_error({"simulate", kEha, "--params", bad}, "parameters.plant.mass: expected a number");
  const std::string unknown = write_text(dir, "unknown.json", "{\"parameters\": {\"scenario.colour\": 1}}");
  expect_usage_error({"simulate", kEha, "--params", unknown}, "unknown scenario field");
  std::filesystem::remove_all(dir);
}

}  // namespace
