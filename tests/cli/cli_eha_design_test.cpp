// `synth design`, `verify`, `simulate` on the EHA examples (seed 001): Cases I/II pass and
// emit gains a C firmware compiles and runs through smc_discrete_smc_*; the certified
// Case III box passes at every vertex; the paper's full box is predicted to fail (no
// admissible β) and shown to at its gain-maximising corners; the paper's surface variant,
// a shrunk layer (γ < 1) and a β that does not cover the box are refused; design-file
// errors name file:line:col and the key. Properties through the report's margins only.
#include <cmath>
#include <filesystem>
#include <fstream>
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

const std::string kExamples = std::string(SMCSYNTH_SOURCE_DIR) + "/examples/";
const std::string kEha = kExamples + "eha.toml";

struct EhaExample {
  static std::string path() { return kEha; }
};
using EhaDesign = smc::cli_test::DesignRunSuite<EhaExample>;

TEST_F(EhaDesign, CasesIAndIIPassWithEveryCertificateAndTheSmcTenTimesBetterThanTheSpc) {
  ASSERT_EQ(run_->exit_code, 0) << describe(*run_);
  const auto doc = report_of(*dir_);
  EXPECT_EQ(doc.at("verdict"), "pass");
  ASSERT_GE(doc.at("certificates").size(), 6U);
  for (const auto& c : doc["certificates"]) {
    EXPECT_EQ(c.at("holds"), true) << c.dump();
    EXPECT_GE(c.at("margin").get<double>(), 0.0) << c.dump();
  }
  ASSERT_EQ(doc.at("scenarios").size(), 4U);
  for (const auto& s : doc["scenarios"]) {
    SCOPED_TRACE(s.at("name").get<std::string>());
    for (const auto& r : s.at("requirements")) EXPECT_EQ(r.at("holds"), true) << r.dump();
    // Case I (steps) and II (sines): at least 10x (resp. 20x) below the SPC on P1 and P2.
    EXPECT_LE(metric(s, "tail_error_ratio_to_spc"), 0.1);
    EXPECT_EQ(metric(s, "layer_exits"), 0.0);
  }
  const std::string md = read_text(*dir_ + "/report.md");
  EXPECT_NE(md.find("x100 SPC gains of Case II are unstable"), std::string::npos) << "Case II's x100 SPC reported unstable";
  EXPECT_NE(md.find("| paper | unstable_sliding_dynamics"), std::string::npos) << "the paper's variant shown to fail";
}

TEST_F(EhaDesign, GeneratedHeaderCompilesWithTheRuntimeAndRunsAStep) {
  ASSERT_EQ(run_->exit_code, 0) << describe(*run_);
  const std::string firmware =
      "#include \"gains.h\"\n#include <stdio.h>\n"
      "int main(void) {\n"
      "  smc_discrete_smc c;\n"
      "  smc_discrete_smc_gains g = smcsynth_eha_gains();\n"
      "  const double x[3] = {0.0, 0.0, 0.0}, xd[3] = {0.001, 0.0, 0.0};\n"
      "  double u;\n"
      "  if (smc_discrete_smc_setup(&c, &g) != SMC_DISCRETE_SMC_OK) return 1;\n"
      "  u = smc_discrete_smc_step(&c, x, xd, xd);\n"
      "  printf(\"%s %g\\n\", SMCSYNTH_EHA_GAINS_SHA256, u);\n"
      "  return (u > 0.0 && u <= g.u_max && !smc_discrete_smc_fault(&c)) ? 0 : 2;\n"
      "}\n";
  std::string out;
  ASSERT_EQ(smc::cli_test::build_and_run_firmware(*dir_, firmware, &out), 0) << out;
  const auto gains = nlohmann::json::parse(read_text(*dir_ + "/gains.json"));
  EXPECT_EQ(out.substr(0, 64), gains.at("gains_sha256").get<std::string>()) << out;
  EXPECT_EQ(gains.at("controller"), "discrete_smc");
  EXPECT_LT(gains.at("gains").at("beta").get<double>(), std::sqrt(3.0));
}

TEST_F(EhaDesign, VerifyAcceptsTheGainsAndRejectsATamperedFile) {
  ASSERT_EQ(run_->exit_code, 0) << describe(*run_);
  const auto ok = run_synth({"verify", *dir_ + "/gains.json", "--design", kEha});
  EXPECT_EQ(ok.exit_code, 0) << describe(ok);
  std::string text = read_text(*dir_ + "/gains.json");
  const auto p = text.find("\"beta\": ");
  ASSERT_NE(p, std::string::npos);
  text.replace(p, 9, "\"beta\": 2");
  std::ofstream(*dir_ + "/tampered.json") << text;
  expect_usage_error({"verify", *dir_ + "/tampered.json", "--design", kEha}, "gains_sha256 does not match");
  // A gain set of another recipe is refused with the reason.
  expect_usage_error({"verify", *dir_ + "/gains.json", "--design", kExamples + "spray_boom.toml"}, "eha");
}

TEST_F(EhaDesign, SimulateWritesTheTimeSeriesWithTheLayer) {
  const std::string csv = *dir_ + "/p2.csv";
  const auto r = run_synth({"simulate", kEha, "--scenario", "case-I-step-P2", "--gains", *dir_ + "/gains.json", "--csv", csv});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  std::ifstream in(csv);
  std::string header;
  std::getline(in, header);
  for (const char* col : {"reference", "S", "phi", "load_pressure"}) {
    EXPECT_NE(header.find(col), std::string::npos) << header;
  }
}

TEST(EhaCaseIII, CertifiedBoxPassesAtEveryVertexAndSample) {
  const std::string dir = make_temp_dir();
  const auto r = run_synth({"design", kExamples + "eha_case3.toml", "-o", dir});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  const std::string md = read_text(dir + "/report.md");
  EXPECT_NE(md.find("272 parameter vectors simulated, 0 fail"), std::string::npos) << md.substr(0, 3000);
  std::filesystem::remove_all(dir);
}

TEST(EhaCaseIII, PapersFullBoxIsPredictedToFailAndShownTo) {
  const std::string dir = make_temp_dir();
  const auto r = run_synth({"design", kExamples + "eha_case3_paper_box.toml", "-o", dir});
  EXPECT_EQ(r.exit_code, 1) << describe(r);
  EXPECT_FALSE(std::filesystem::exists(dir + "/gains.h"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/gains.json"));
  EXPECT_NE(r.out.find("NO admissible beta"), std::string::npos) << r.out;
  const auto doc = report_of(dir);
  EXPECT_EQ(doc.at("verdict"), "fail");
  const std::string md = read_text(dir + "/report.md");
  EXPECT_NE(md.find("parameter vectors simulated"), std::string::npos);
  EXPECT_EQ(md.find(", 0 fail;"), std::string::npos) << "some vertices of the full box must fail in simulation";
  std::filesystem::remove_all(dir);
}

TEST(EhaRefusals, PapersSurfaceShrunkLayerAndAnUncoveringBetaAreNotEmitted) {
  const std::string dir = make_temp_dir();
  struct Case {
    std::string file, edit_from, edit_to, reason;
  };
  const std::vector<Case> cases = {
      {kEha, "variant = \"discrete\"", "variant = \"paper\"", "sliding dynamics Schur stable"},
      {kEha, "gamma = 1.0", "gamma = 0.5", "boundary layer invariant"},
      {kExamples + "eha_case3.toml", "\nbeta = 1.25", "\nbeta = 1.05", "input-gain range"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    SCOPED_TRACE(cases[i].edit_to);
    const std::string path = write_text(dir, "d" + std::to_string(i) + ".toml",
                                        text_with(cases[i].file, {{cases[i].edit_from, cases[i].edit_to}}));
    const std::string out = dir + "/o" + std::to_string(i);
    const auto r = run_synth({"design", path, "-o", out});
    EXPECT_EQ(r.exit_code, 1) << describe(r);
    EXPECT_NE(r.out.find("certificate fails: " + cases[i].reason), std::string::npos) << r.out;
    EXPECT_FALSE(std::filesystem::exists(out + "/gains.h"));
  }
  std::filesystem::remove_all(dir);
}

TEST(EhaRefusals, ARequirementOnAMetricTheRunDoesNotProduceFailsInsteadOfAborting) {
  // tail_error_ratio_to_spc needs the SPC baseline: without [baseline.spc] the scenarios
  // fail that requirement (value n/a); the box samples, which run the SMC alone, skip it.
  const std::string dir = make_temp_dir();
  std::string text = text_with(kExamples + "eha_case3.toml",
                               {{"checks = [\"tail_error <= 2e-4\"", "checks = [\"tail_error_ratio_to_spc <= 0.1\", \"tail_error <= 2e-4\""},
                                {"[baseline.spc]\ngain_far = 6980.0\ngain_near = 42800.0\nband = 5e-4\n", ""}});
  const std::string path = write_text(dir, "no_baseline.toml", text);
  const auto r = run_synth({"design", path, "-o", dir + "/o"});
  EXPECT_EQ(r.exit_code, 1) << describe(r);
  EXPECT_NE(r.out.find("requirement fails: tail_error_ratio_to_spc"), std::string::npos) << r.out;
  EXPECT_NE(read_text(dir + "/o/report.md").find("parameter vectors simulated, 0 fail"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir + "/o/gains.h"));
  std::filesystem::remove_all(dir);
}

TEST(EhaDesignFile, ErrorsNameFileLineColumnAndKey) {
  const std::string dir = make_temp_dir();
  auto bad = [&](const std::string& name, const std::string& from, const std::string& to) {
    return write_text(dir, name, text_with(kEha, {{from, to}}));
  };
  expect_usage_error({"design", bad("a.toml", "epsilon = 0.05", "epsilom = 0.05"), "-o", dir + "/o"},
                     "controller.epsilom: unknown key (did you mean 'epsilon'?)");
  expect_usage_error({"design", bad("b.toml", "[0, 0, 1]]", "[0, 0, -1]]"), "-o", dir + "/o"},
                     "surface.Q: must be positive definite");
  expect_usage_error({"design", bad("c.toml", "epsilon = 0.05", "beta = 1.8"), "-o", dir + "/o"}, "controller.beta");
  expect_usage_error({"design", bad("d.toml", "sample_period = 0.001", "sample_period = 0"), "-o", dir + "/o"},
                     "plant.sample_period");
  expect_usage_error({"design", bad("e.toml", "plant = \"P1\"", "plant = \"P3\""), "-o", dir + "/o"}, "scenario");
  expect_usage_error({"design", bad("f.toml", "recipe = \"eha\"", "recipe = \"ehа\""), "-o", dir + "/o"},
                     "design.recipe");
  expect_usage_error({"design", bad("g.toml", "parameter_set = \"seed-001\"", "parameter_set = \"seed-001\"\noverrides = { mass = -20.0 }"), "-o", dir + "/o"},
                     "plant.overrides");
  EXPECT_FALSE(std::filesystem::exists(dir + "/o"));
  std::filesystem::remove_all(dir);
}

}  // namespace
