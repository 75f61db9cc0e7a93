// `synth design`, `verify`, `simulate` on the hydraulic-exciter example (seed 003): every
// certificate holds, the profiles are tracked at every vertex of the ±10 % box, the ISMC has
// no reaching phase while the conventional SMC has one, the force follows the ideal force,
// and the emitted gains compile and run through smc_ismc_backstepping_*; a too-thin layer
// and a slow valve are refused; design-file errors name file:line:col and the key.
#include <filesystem>
#include <string>
#include <vector>

#include "cli_json.hpp"
#include "design_suite.hpp"
#include "synth_runner.hpp"

namespace {

using smc::cli_test::describe;
using smc::cli_test::expect_usage_error;
using smc::cli_test::make_temp_dir;
using smc::cli_test::metric;
using smc::cli_test::read_text;
using smc::cli_test::report_of;
using smc::cli_test::run_synth;
using smc::cli_test::text_with;
using smc::cli_test::write_text;

const std::string kExample = std::string(SMCSYNTH_SOURCE_DIR) + "/examples/hydraulic_exciter.toml";

struct ExciterExample {
  static std::string path() { return kExample; }
};
using ExciterDesign = smc::cli_test::DesignRunSuite<ExciterExample>;

TEST_F(ExciterDesign, PassesWithEveryCertificateAndTracksBothPaperProfiles) {
  ASSERT_EQ(run_->exit_code, 0) << describe(*run_);
  const auto doc = report_of(*dir_);
  EXPECT_EQ(doc.at("verdict"), "pass");
  ASSERT_GE(doc.at("certificates").size(), 10U);
  for (const auto& c : doc["certificates"]) {
    EXPECT_EQ(c.at("holds"), true) << c.dump();
    EXPECT_GE(c.at("margin").get<double>(), 0.0) << c.dump();
  }
  ASSERT_EQ(doc.at("scenarios").size(), 4U);
  for (const auto& s : doc["scenarios"]) {
    SCOPED_TRACE(s.at("name").get<std::string>());
    for (const auto& r : s.at("requirements")) EXPECT_EQ(r.at("holds"), true) << r.dump();
    // s(t) = 0 from t = 0: far inside the layer from the first sample.
    EXPECT_LT(metric(s, "max_s_initial"), 0.2 * 0.015);
    EXPECT_EQ(metric(s, "reaching_time"), 0.0);
    EXPECT_LT(metric(s, "max_valve_input"), 0.5);
  }
  // Bump and random profiles tracked; the force follows the ideal force outside the transients.
  for (std::size_t i : {std::size_t{0}, std::size_t{1}}) {
    EXPECT_LT(metric(doc["scenarios"][i], "max_error"), 5e-4);
    EXPECT_LT(metric(doc["scenarios"][i], "rms_force_error"), 50.0);
  }
  const std::string md = read_text(*dir_ + "/report.md");
  EXPECT_NE(md.find("16 vertices, 0 fail"), std::string::npos) << "the +-10 % box holds at every vertex";
  EXPECT_NE(md.find("| offset-start | conventional |"), std::string::npos);
  EXPECT_NE(md.find("| bump | Levant RED |"), std::string::npos);
  EXPECT_NE(md.find("0 (ideal valve)"), std::string::npos);
  // The conventional SMC with the same gains shows a reaching phase the ISMC does not.
  const auto row = [&](const std::string& prefix) {
    const auto p = md.find(prefix);
    EXPECT_NE(p, std::string::npos) << prefix;
    const std::string line = md.substr(p + prefix.size(), md.find('\n', p) - p - prefix.size());
    return std::stod(line.substr(0, line.find('|')));
  };
  const double ismc = row("| offset-start | integral (ISMC) | ");
  const double conventional = row("| offset-start | conventional | ");
  EXPECT_GT(conventional, 10.0 * ismc) << md;
  EXPECT_GT(conventional, 0.015) << "the conventional surface starts outside the layer";
}

TEST_F(ExciterDesign, GeneratedHeaderCompilesWithTheRuntimeAndRunsAStep) {
  ASSERT_EQ(run_->exit_code, 0) << describe(*run_);
  const std::string firmware =
      "#include \"gains.h\"\n#include <stdio.h>\n"
      "int main(void) {\n"
      "  smc_ismc_backstepping c;\n"
      "  smc_ismc_backstepping_gains g = smcsynth_hydraulic_exciter_gains();\n"
      "  const double x[4] = {0.0, 0.0, 5.0e6, 3.5e6}, r[3] = {0.001, 0.0, 0.0};\n"
      "  double u;\n"
      "  if (smc_ismc_backstepping_setup(&c, &g) != SMC_ISMC_BACKSTEPPING_OK) return 1;\n"
      "  u = smc_ismc_backstepping_step(&c, x, r);\n"
      "  printf(\"%s %g\\n\", SMCSYNTH_HYDRAULIC_EXCITER_GAINS_SHA256, u);\n"
      "  return (u >= -g.u_max && u <= g.u_max && !smc_ismc_backstepping_fault(&c)) ? 0 : 2;\n"
      "}\n";
  std::string out;
  ASSERT_EQ(smc::cli_test::build_and_run_firmware(*dir_, firmware, &out), 0) << out;
  const auto gains = nlohmann::json::parse(read_text(*dir_ + "/gains.json"));
  EXPECT_EQ(out.substr(0, 64), gains.at("gains_sha256").get<std::string>()) << out;
}

TEST_F(ExciterDesign, VerifyAndSimulateUseTheGains) {
  ASSERT_EQ(run_->exit_code, 0) << describe(*run_);
  const auto ok = run_synth({"verify", *dir_ + "/gains.json", "--design", kExample});
  EXPECT_EQ(ok.exit_code, 0) << describe(ok);
  const std::string csv = *dir_ + "/run.csv";
  const auto r = run_synth({"simulate", kExample, "--scenario", "bump", "--gains", *dir_ + "/gains.json", "--csv", csv});
  EXPECT_EQ(r.exit_code, 0) << describe(r);
  const std::string text = read_text(csv);
  EXPECT_NE(text.substr(0, 300).find("xr,s,u_ideal,force,ee,u_dot,u_dot_fd,saturated"), std::string::npos) << text.substr(0, 300);
}

TEST(ExciterRefusals, ThinLayerAndSlowValveAreNotEmitted) {
  const std::string dir = make_temp_dir();
  struct Case {
    std::vector<std::pair<std::string, std::string>> edits;
    std::string reason;
  };
  const std::vector<Case> cases = {
      {{{"phi = 0.015 ", "phi = 0.005 "}}, "sliding-layer loop slower than the valve"},
      {{{"parameter_set = \"seed-003\"", "parameter_set = \"seed-003\"\noverrides = { valve_lag = 0.003 }"}},
       "valve lag negligible"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    SCOPED_TRACE(cases[i].reason);
    std::vector<std::pair<std::string, std::string>> edits = cases[i].edits;
    edits.push_back({"vertices = true", "vertices = false"});
    const std::string path = write_text(dir, "d" + std::to_string(i) + ".toml", text_with(kExample, edits));
    const auto r = run_synth({"design", path, "-o", dir + "/o" + std::to_string(i)});
    EXPECT_EQ(r.exit_code, 1) << describe(r);
    EXPECT_NE(r.out.find("certificate fails: " + cases[i].reason), std::string::npos) << r.out;
    EXPECT_FALSE(std::filesystem::exists(dir + "/o" + std::to_string(i) + "/gains.h"));
  }
  std::filesystem::remove_all(dir);
}

TEST(ExciterDesignFile, ErrorsNameFileLineColumnAndKey) {
  const std::string dir = make_temp_dir();
  auto bad = [&](const std::string& name, const std::string& from, const std::string& to) {
    return write_text(dir, name, text_with(kExample, {{from, to}}));
  };
  expect_usage_error({"design", bad("a.toml", "k_e = 200.0", "k_ee = 200.0"), "-o", dir + "/o"},
                     "controller.k_ee: unknown key (did you mean 'k_e'?)");
  expect_usage_error({"design", bad("b.toml", "poles = [-20.0, -20.0]", "poles = [-20.0, 5.0]"), "-o", dir + "/o"},
                     "surface.poles");
  expect_usage_error({"design", bad("c.toml", "profile = \"bump\"", "profile = \"pothole\""), "-o", dir + "/o"},
                     "profile");
  expect_usage_error({"design", bad("d.toml", "road_class = \"B\"", "road_class = \"Z\""), "-o", dir + "/o"},
                     "road_class");
  expect_usage_error({"design", bad("e.toml", "area = 0.1", "area = 0.7"), "-o", dir + "/o"}, "uncertainty.area");
  expect_usage_error({"design", bad("f.toml", "parameter_set = \"seed-003\"", "parameter_set = \"seed-003\"\noverrides = { mass = -1 }"),
                      "-o", dir + "/o"},
                     "plant.overrides");
  EXPECT_FALSE(std::filesystem::exists(dir + "/o"));
  std::filesystem::remove_all(dir);
}

}  // namespace
