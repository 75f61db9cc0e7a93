// `synth design`, `verify`, `simulate` on the electropneumatic example (seed 004): every
// certificate holds, the adaptive SMC with moving surface chatters far less than the classic
// SMC and tracks at least as well, both hold the pressure within 100 mbar, the nonlinear
// opening law breaks only the classic pressure loop, and the emitted gains compile and run
// through smc_electropneumatic_*; design-file errors name file:line:col and the key.
// (One TEST_F for the design run: ctest runs every test case in its own process.)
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

const std::string kExample = std::string(SMCSYNTH_SOURCE_DIR) + "/examples/electropneumatic.toml";

struct PneumaticExample {
  static std::string path() { return kExample; }
};
using PneumaticDesign = smc::cli_test::DesignRunSuite<PneumaticExample>;

TEST_F(PneumaticDesign, PassesReproducesTheComparisonAndTheGainsRunOnTheRuntime) {
  ASSERT_EQ(run_->exit_code, 0) << describe(*run_);
  const auto doc = report_of(*dir_);
  EXPECT_EQ(doc.at("verdict"), "pass");
  ASSERT_GE(doc.at("certificates").size(), 7U);
  for (const auto& c : doc["certificates"]) EXPECT_EQ(c.at("holds"), true) << c.dump();
  ASSERT_EQ(doc.at("scenarios").size(), 4U);
  for (const auto& s : doc["scenarios"]) {
    SCOPED_TRACE(s.at("name").get<std::string>());
    for (const auto& r : s.at("requirements")) EXPECT_EQ(r.at("holds"), true) << r.dump();
    EXPECT_GE(metric(s, "chattering_ratio"), 10.0);
    EXPECT_LE(metric(s, "max_pressure_error"), 1e4);
    EXPECT_LE(metric(s, "projection_excess"), 1e-9);
    EXPECT_EQ(metric(s, "singular_samples"), 0.0);
  }
  const auto& sine = doc["scenarios"][0];
  EXPECT_LE(metric(sine, "position_error_ratio"), 1.0);
  EXPECT_LE(metric(sine, "baseline_max_pressure_error"), 1e4);
  const auto& nonlinear = doc["scenarios"][3];
  EXPECT_GT(metric(nonlinear, "baseline_max_pressure_error"), 1e4) << "the classic SMC's pressure loop fails there";
  const std::string md = read_text(*dir_ + "/report.md");
  EXPECT_NE(md.find("| sine | SMC (classic) |"), std::string::npos) << md.substr(0, 2000);
  EXPECT_NE(md.find("| nonlinear-opening | ASMC (moving surface) |"), std::string::npos);

  // The emitted header compiles as C with the runtime and runs a sample.
  const std::string firmware =
      "#include \"gains.h\"\n#include <stdio.h>\n"
      "int main(void) {\n"
      "  smc_electropneumatic c;\n"
      "  smc_electropneumatic_gains g = smcsynth_electropneumatic_gains();\n"
      "  const double x[4] = {0.001, 0.0, 3.0e5, 3.7e5}, r[6] = {0.0, 0.0, 0.0, 0.0, 3.0e5, 0.0};\n"
      "  double u[2];\n"
      "  if (smc_electropneumatic_setup(&c, &g) != SMC_ELECTROPNEUMATIC_OK) return 1;\n"
      "  smc_electropneumatic_step(&c, x, r, u);\n"
      "  printf(\"%s %g %g\\n\", SMCSYNTH_ELECTROPNEUMATIC_GAINS_SHA256, u[0], u[1]);\n"
      "  return (u[0] >= -g.u_max && u[0] <= g.u_max && u[1] >= -g.u_max && u[1] <= g.u_max &&\n"
      "          g.law == SMC_PNEUMATIC_LAW_ADAPTIVE_SMC && !smc_electropneumatic_fault(&c)) ? 0 : 2;\n"
      "}\n";
  std::string out;
  ASSERT_EQ(smc::cli_test::build_and_run_firmware(*dir_, firmware, &out), 0) << out;
  const auto gains = nlohmann::json::parse(read_text(*dir_ + "/gains.json"));
  EXPECT_EQ(out.substr(0, 64), gains.at("gains_sha256").get<std::string>()) << out;

  // verify re-checks the gain set; simulate writes the loop's signals.
  const auto ok = run_synth({"verify", *dir_ + "/gains.json", "--design", kExample});
  EXPECT_EQ(ok.exit_code, 0) << describe(ok);
  const std::string csv = *dir_ + "/run.csv";
  const auto r = run_synth({"simulate", kExample, "--scenario", "filtered-steps", "--gains", *dir_ + "/gains.json", "--csv", csv});
  EXPECT_EQ(r.exit_code, 0) << describe(r);
  const std::string text = read_text(csv);
  EXPECT_NE(text.substr(0, 400).find("y_d,p_Pd,e_y,e_p,s1,s2,u_P,u_N,kp1,kd1,kp2,kd2,c1,c2,det_g,invertible,saturated"),
            std::string::npos)
      << text.substr(0, 400);
}

TEST(PneumaticRefusals, AClassicDesignWithTooSmallAnEta1IsNotEmitted) {
  const std::string dir = make_temp_dir();
  const std::string path = write_text(
      dir, "d.toml",
      text_with(kExample, {{"law = \"adaptive\"", "law = \"classic\""}, {"eta1 = 70.0", "eta1 = 20.0"},
                           {"duration = 20.0", "duration = 2.0"}, {"settle_time = 10.0", "settle_time = 1.0"}}));
  const auto r = run_synth({"design", path, "-o", dir + "/o"});
  EXPECT_EQ(r.exit_code, 1) << describe(r);
  EXPECT_NE(r.out.find("certificate fails: reaching condition eta_i > D_i"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(dir + "/o/gains.h"));
  std::filesystem::remove_all(dir);
}

TEST(PneumaticDesignFile, ErrorsNameFileLineColumnAndKey) {
  const std::string dir = make_temp_dir();
  auto bad = [&](const std::string& name, const std::string& from, const std::string& to) {
    return write_text(dir, name, text_with(kExample, {{from, to}}));
  };
  expect_usage_error({"design", bad("a.toml", "gamma_c1 = 1e5", "gamma_cl = 1e5"), "-o", dir + "/o"},
                     "adaptation.gamma_cl: unknown key (did you mean 'gamma_c1'?)");
  expect_usage_error({"design", bad("b.toml", "poles = [-20.0, -20.0]", "poles = [-20.0, 5.0]"), "-o", dir + "/o"},
                     "surface.poles");
  expect_usage_error({"design", bad("c.toml", "c1_range = [100.0, 2500.0]", "c1_range = [500.0, 2500.0]"), "-o", dir + "/o"},
                     "adaptation.c1_range: must contain c1");
  expect_usage_error({"design", bad("d.toml", "theta_bound1 = 300.0", "theta_bound1 = 5.0"), "-o", dir + "/o"},
                     "adaptation.theta_bound1");
  expect_usage_error({"design", bad("e.toml", "amplitude = 0.1\n", "amplitude = 0.1\noffset = 0.2\n"), "-o", dir + "/o"},
                     "amplitude: the reference leaves the stroke");
  expect_usage_error({"design", bad("f.toml", "operating_range = [2e5, 5.5e5]", "operating_range = [2e5, 7.5e5]"),
                      "-o", dir + "/o"},
                     "identification.operating_range");
  expect_usage_error({"design", bad("g.toml", "law = \"adaptive\"", "law = \"fuzzy\""), "-o", dir + "/o"}, "controller.law");
  expect_usage_error({"design", bad("h.toml", "parameter_set = \"seed-004\"      #", "overrides = { mass = -1 }\nparameter_set = \"seed-004\" #"),
                      "-o", dir + "/o"},
                     "plant.overrides");
  EXPECT_FALSE(std::filesystem::exists(dir + "/o"));
  std::filesystem::remove_all(dir);
}

}  // namespace
