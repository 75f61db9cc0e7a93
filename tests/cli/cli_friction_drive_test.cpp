// `synth design`, `verify`, `simulate` on the friction-drive example (seed 002): the robust
// law passes with every certificate, the regime study agrees with the prediction, the laws of
// Thm 1/2 converge with non-increasing Lyapunov functions, and the emitted gains compile and
// run through smc_friction_drive_*; a bound in the bistable regime is refused unless the
// requirements give up slip recovery, a bound without equilibrium and the P law under a torque
// are refused; design-file errors name file:line:col and the key.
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

const std::string kExample = std::string(SMCSYNTH_SOURCE_DIR) + "/examples/friction_drive.toml";

struct FrictionDriveExample {
  static std::string path() { return kExample; }
};
using FrictionDriveDesign = smc::cli_test::DesignRunSuite<FrictionDriveExample>;

TEST_F(FrictionDriveDesign, PassesWithEveryCertificateAndReproducesThePaper) {
  ASSERT_EQ(run_->exit_code, 0) << describe(*run_);
  const auto doc = report_of(*dir_);
  EXPECT_EQ(doc.at("verdict"), "pass");
  ASSERT_GE(doc.at("certificates").size(), 6U);
  for (const auto& c : doc["certificates"]) {
    EXPECT_EQ(c.at("holds"), true) << c.dump();
    EXPECT_GE(c.at("margin").get<double>(), 0.0) << c.dump();
  }
  ASSERT_EQ(doc.at("scenarios").size(), 3U);
  for (const auto& s : doc["scenarios"]) {
    SCOPED_TRACE(s.at("name").get<std::string>());
    for (const auto& r : s.at("requirements")) EXPECT_EQ(r.at("holds"), true) << r.dump();
    EXPECT_LT(metric(s, "final_speed_error"), 1e-3);
  }
  // Ideal: F -> 0; disturbed: F -> tau/r = 2 N.
  EXPECT_LT(std::abs(metric(doc["scenarios"][0], "final_force")), 1e-3);
  EXPECT_NEAR(metric(doc["scenarios"][1], "final_force"), 2.0, 1e-3);
  const std::string md = read_text(*dir_ + "/report.md");
  EXPECT_NE(md.find("| 1 | recovering |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 1.6 | bistable |"), std::string::npos);
  EXPECT_NE(md.find("| 2.1 | no_equilibrium |"), std::string::npos);
  EXPECT_EQ(md.find("| NO"), std::string::npos) << "every regime and the P-law stall agree with the prediction";
  EXPECT_NE(md.find("| kinematic (Thm 1) |"), std::string::npos);
  EXPECT_NE(md.find("| master_slave (Thm 2) |"), std::string::npos);
  EXPECT_NE(md.find("| disturbed | 1 | 5.6 |"), std::string::npos) << "the P law's predicted stall";
}

TEST_F(FrictionDriveDesign, GeneratedHeaderCompilesWithTheRuntimeAndRunsAStep) {
  ASSERT_EQ(run_->exit_code, 0) << describe(*run_);
  const std::string firmware =
      "#include \"gains.h\"\n#include <stdio.h>\n"
      "int main(void) {\n"
      "  smc_friction_drive c;\n"
      "  smc_friction_drive_gains g = smcsynth_friction_drive_gains();\n"
      "  double u;\n"
      "  if (g.law != SMC_FRICTION_DRIVE_LAW_ROBUST) return 3;\n"
      "  if (smc_friction_drive_setup(&c, &g) != SMC_FRICTION_DRIVE_OK) return 1;\n"
      "  u = smc_friction_drive_step(&c, 0.0, 0.0, 2.0);\n"
      "  printf(\"%s %g\\n\", SMCSYNTH_FRICTION_DRIVE_GAINS_SHA256, u);\n"
      "  return (u > 0.0 && u <= g.u_max && !smc_friction_drive_fault(&c)) ? 0 : 2;\n"
      "}\n";
  std::string out;
  ASSERT_EQ(smc::cli_test::build_and_run_firmware(*dir_, firmware, &out), 0) << out;
  const auto gains = nlohmann::json::parse(read_text(*dir_ + "/gains.json"));
  EXPECT_EQ(out.substr(0, 64), gains.at("gains_sha256").get<std::string>()) << out;
}

TEST_F(FrictionDriveDesign, VerifyAndSimulateUseTheGains) {
  ASSERT_EQ(run_->exit_code, 0) << describe(*run_);
  const auto ok = run_synth({"verify", *dir_ + "/gains.json", "--design", kExample});
  EXPECT_EQ(ok.exit_code, 0) << describe(ok);
  expect_usage_error({"verify", *dir_ + "/gains.json", "--design", std::string(SMCSYNTH_SOURCE_DIR) + "/examples/eha.toml"},
                     "friction_drive");
  const std::string csv = *dir_ + "/run.csv";
  const auto r = run_synth({"simulate", kExample, "--scenario", "disturbed", "--gains", *dir_ + "/gains.json", "--csv", csv});
  EXPECT_EQ(r.exit_code, 0) << describe(r);
  const std::string text = read_text(csv);
  EXPECT_EQ(text.rfind("t,reference,measurement,output,u,slave_speed,master_speed,bristle_force,e,e1,eta,saturated", 0), 0U)
      << text.substr(0, 200);
}

TEST(FrictionDriveTuned, TuningTableImprovesTheKickedSettlingAndTheDesignPasses) {
  const std::string dir = make_temp_dir();
  const std::string file = std::string(SMCSYNTH_SOURCE_DIR) + "/examples/friction_drive_tuned.toml";
  const auto r = run_synth({"design", file, "-o", dir});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  const auto doc = report_of(dir);
  EXPECT_EQ(doc.at("verdict"), "pass");
  for (const auto& c : doc["certificates"]) EXPECT_EQ(c.at("holds"), true) << c.dump();
  const auto gains = nlohmann::json::parse(read_text(dir + "/gains.json")).at("gains");
  const double kp = gains.at("kp").get<double>(), ki = gains.at("ki").get<double>();
  EXPECT_TRUE(kp != 0.5 || ki != 0.5) << "the design file's gains are the start, not the result";
  EXPECT_GE(kp, 0.1);
  EXPECT_LE(kp, 2.0);
  EXPECT_GE(ki, 0.1);
  EXPECT_LE(ki, 2.0);
  const std::string md = read_text(dir + "/report.md");
  EXPECT_NE(md.find("Tuning: the design file's values against the tuned ones"), std::string::npos) << md;
  EXPECT_NE(md.find("tuning: improved"), std::string::npos);
  // The tuned gains verify against the design file.
  const auto ok = run_synth({"verify", dir + "/gains.json", "--design", file});
  EXPECT_EQ(ok.exit_code, 0) << describe(ok);
  std::filesystem::remove_all(dir);
}

TEST(FrictionDriveKinematic, ThmOneLawPassesWithItsLyapunovFunctionAndRejectsTheTorque) {
  const std::string dir = make_temp_dir();
  const auto r = run_synth({"design", std::string(SMCSYNTH_SOURCE_DIR) + "/examples/friction_drive_kinematic.toml", "-o", dir});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  const auto doc = report_of(dir);
  ASSERT_EQ(doc.at("scenarios").size(), 2U);
  const auto& ideal = doc["scenarios"][0];
  bool lyapunov = false;
  for (const auto& q : ideal.at("requirements")) {
    if (q.at("name").get<std::string>().rfind("lyapunov_rise (Thm 1)", 0) == 0) lyapunov = q.at("holds").get<bool>();
  }
  EXPECT_TRUE(lyapunov) << ideal.dump();
  EXPECT_NEAR(metric(doc["scenarios"][1], "final_force"), 2.0, 1e-3);
  EXPECT_LT(metric(doc["scenarios"][1], "final_speed_error"), 1e-3);
  EXPECT_NE(read_text(dir + "/gains.h").find("SMCSYNTH_FRICTION_DRIVE_LAW (0)"), std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(FrictionDriveRefusals, RegimesOfTheBoundAndThePLawUnderATorque) {
  const std::string dir = make_temp_dir();
  struct Case {
    std::vector<std::pair<std::string, std::string>> edits;
    int exit_code;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {{{"torque_bound = 1.0", "torque_bound = 1.6"}}, 1, "certificate fails: disturbance regime"},
      {{{"torque_bound = 1.0", "torque_bound = 1.6"}, {"recover_from_slip = true", "recover_from_slip = false"}}, 0, ""},
      {{{"torque_bound = 1.0", "torque_bound = 2.1"}}, 1, "NO EQUILIBRIUM"},
      // The P law has no integral and no regime study.
      {{{"law = \"robust\"", "law = \"master_slave\""},
        {"kp = 0.5 ", "#"},
        {"ki = 0.5 ", "#"},
        {"[regimes]\ntorques", "[verification]\n#"},
        {"duration = 80.0 ", "compare_laws = true #"}},
       1, "rho^2 tau/(r^2 k) = omega_d + 3.6 rad/s"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    SCOPED_TRACE(i);
    const std::string text = text_with(kExample, cases[i].edits);
    const std::string path = write_text(dir, "d" + std::to_string(i) + ".toml", text);
    const std::string out = dir + "/o" + std::to_string(i);
    const auto r = run_synth({"design", path, "-o", out});
    EXPECT_EQ(r.exit_code, cases[i].exit_code) << describe(r);
    if (!cases[i].expected.empty()) {
      EXPECT_NE(r.out.find(cases[i].expected), std::string::npos) << r.out;
    }
    EXPECT_EQ(std::filesystem::exists(out + "/gains.h"), cases[i].exit_code == 0);
  }
  std::filesystem::remove_all(dir);
}

TEST(FrictionDriveDesignFile, ErrorsNameFileLineColumnAndKey) {
  const std::string dir = make_temp_dir();
  auto bad = [&](const std::string& name, const std::string& from, const std::string& to) {
    return write_text(dir, name, text_with(kExample, {{from, to}}));
  };
  expect_usage_error({"design", bad("a.toml", "u_max = 20.0", "u_maxx = 20.0"), "-o", dir + "/o"},
                     "controller.u_maxx: unknown key (did you mean 'u_max'?)");
  expect_usage_error({"design", bad("b.toml", "k = 0.1 ", "k = -0.1 "), "-o", dir + "/o"}, "controller.k");
  expect_usage_error({"design", bad("c.toml", "law = \"robust\"", "law = \"pid\""), "-o", dir + "/o"}, "controller.law");
  expect_usage_error({"design", bad("d.toml", "torque = 1.0\n", "torque = 1.5\n"), "-o", dir + "/o"},
                     "exceeds disturbance.torque_bound");
  expect_usage_error({"design", bad("e.toml", "parameter_set = \"seed-002\"", "parameter_set = \"seed-002\"\noverrides = { slave_inertia = 0 }"),
                      "-o", dir + "/o"},
                     "plant.overrides");
  expect_usage_error({"design", bad("f.toml", "kick = [10.0, 0.5, 5.0]", "kick = [10.0, 0.5]"), "-o", dir + "/o"}, "kick");
  EXPECT_FALSE(std::filesystem::exists(dir + "/o"));
  std::filesystem::remove_all(dir);
}

}  // namespace
