// Gain sets: gains.json round trip, tamper/truncation detection, reproducibility, and a
// gains.h that compiles as C99 and C++17 with -Wall -Wextra -Werror -pedantic against the
// runtime's C API and sets up the controller it names.
#include "smc/synth/emit/gain_set.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "smc/synth/emit/atomic_file.hpp"

#ifndef SMCSYNTH_TEST_CXX_COMPILER
#error "SMCSYNTH_TEST_CXX_COMPILER must name the C++ compiler driver"
#endif
#ifndef SMCSYNTH_TEST_RUNTIME_INCLUDE
#error "SMCSYNTH_TEST_RUNTIME_INCLUDE must name runtime/include"
#endif

namespace {

using namespace smc::synth::emit;

GainSet example() {
  GainSet g;
  g.controller = "delay_smc";
  g.recipe = "spray_boom";
  g.system = "spray-boom pressure valve (test)";
  const std::pair<const char*, double> values[] = {{"km", 2.0},  {"c0", 2.72}, {"c1", 2.72},   {"e", 1.5},
                                                   {"h_hat", 0.35}, {"a", 10.0}, {"m1", 5.0}, {"u_max", 12.0},
                                                   {"ts", 0.001}, {"x_hat_initial", 0.1 + 0.2}};
  for (const auto& [n, v] : values) g.gains.push_back({n, v, "unit", "the " + std::string(n)});
  g.certificates.push_back({"observer gain", "jensen-rc", true, 0.25, "E = 1.5 < 2.0"});
  g.certificates.push_back({"predictor", "E h_hat < pi/2", true, 0.66, ""});
  g.provenance = {"0.1.0", "examples/spray_boom.toml", std::string(64, 'a'), "2026-12-13"};
  return g;
}

std::string replace_once(std::string s, const std::string& from, const std::string& to) {
  const auto p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  if (p != std::string::npos) s.replace(p, from.size(), to);
  return s;
}

std::string load_error(const std::string& text) {
  try {
    load_gains_json(text, "gains.json");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "accepted";
}

TEST(GainSet, JsonRoundTripKeepsEveryValueExactly) {
  const GainSet g = example();
  const std::string text = to_gains_json(g);
  const GainSet back = load_gains_json(text, "gains.json");
  ASSERT_EQ(back.gains.size(), g.gains.size());
  for (std::size_t i = 0; i < g.gains.size(); ++i) {
    EXPECT_EQ(back.gains[i].name, g.gains[i].name);
    EXPECT_EQ(back.gains[i].value, g.gains[i].value) << "full precision: " << g.gains[i].name;
  }
  EXPECT_EQ(back.gains_sha256(), g.gains_sha256());
  EXPECT_EQ(to_gains_json(back), text) << "re-emission is byte-identical";
  EXPECT_EQ(to_gains_json(g), text) << "deterministic";
}

TEST(GainSet, TamperedValueCertificateOrTruncationIsRejected) {
  const std::string text = to_gains_json(example());
  EXPECT_NE(load_error(replace_once(text, "\"e\": 1.5", "\"e\": 2.5")).find("gains_sha256 does not match"),
            std::string::npos);
  EXPECT_NE(load_error(replace_once(text, "\"holds\": true", "\"holds\": false")).find("content_sha256"),
            std::string::npos);
  EXPECT_NE(load_error(text.substr(0, text.size() / 2)).find("not valid JSON"), std::string::npos);
  // A number beyond double range (found by fuzz/gains_json_fuzzer) is an input error too.
  EXPECT_NE(load_error(replace_once(text, "\"e\": 1.5", "\"e\": 1.5e999999")).find("number overflow"), std::string::npos);
  EXPECT_NE(load_error(replace_once(text, "smcsynth.gains/1", "smcsynth.gains/9")).find("schema"), std::string::npos);
  EXPECT_NE(load_error(replace_once(text, "\"recipe\"", "\"recipee\"")).find("missing field 'recipe'"),
            std::string::npos);
  EXPECT_EQ(load_error(text), "accepted");
}

TEST(GainSet, ValidationNamesTheField) {
  GainSet g = example();
  g.gains[3].value = std::nan("");
  EXPECT_THROW(to_gains_json(g), std::invalid_argument);
  g = example();
  g.gains[0].name = "bad name";
  try {
    to_gains_header(g);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'bad name'"), std::string::npos) << e.what();
  }
}

TEST(GainSet, SourceDateEpochFixesTheDate) {
  ::setenv("SOURCE_DATE_EPOCH", "1781308800", 1);  // 2026-06-13T00:00:00Z
  EXPECT_EQ(provenance_date(), "2026-06-13");
  ::setenv("SOURCE_DATE_EPOCH", "yesterday", 1);
  EXPECT_THROW(provenance_date(), std::invalid_argument);
  ::unsetenv("SOURCE_DATE_EPOCH");
  EXPECT_EQ(provenance_date().size(), 10u);
}

TEST(GainSet, AtomicWriteLeavesNoTemporaryFiles) {
  const auto dir = std::filesystem::temp_directory_path() / "smcsynth_atomic_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  write_file_atomic((dir / "gains.json").string(), "first");
  write_file_atomic((dir / "gains.json").string(), "second");
  std::ifstream in(dir / "gains.json");
  std::string content((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(content, "second");
  int files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1);
  EXPECT_THROW(write_file_atomic((dir / "missing" / "x.json").string(), "x"), std::runtime_error);
  std::filesystem::remove_all(dir);
}

int compile(const std::string& args) {
  const std::string cmd = std::string(SMCSYNTH_TEST_CXX_COMPILER) + " " + args + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  if (p == nullptr) return -1;
  char buf[512];
  std::string out;
  while (std::fgets(buf, sizeof buf, p) != nullptr) out += buf;
  const int rc = ::pclose(p);
  if (rc != 0) ADD_FAILURE() << cmd << "\n" << out;
  return rc;
}

TEST(GainSet, HeaderCompilesAsC99AndCxx17AndSetsUpTheController) {
  const auto dir = std::filesystem::temp_directory_path() / "smcsynth_gains_h_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "gains.h") << to_gains_header(example());
  // A consumer that sets the controller up with the emitted gains and runs one step.
  std::ofstream(dir / "use.c") << "#include \"gains.h\"\n"
                                  "int main(void) {\n"
                                  "  smc_delay_smc c;\n"
                                  "  smc_delay_smc_gains g = smcsynth_spray_boom_gains();\n"
                                  "  if (smc_delay_smc_setup(&c, &g) != 0) return 1;\n"
                                  "  (void)smc_delay_smc_step(&c, 0.0, 1.0);\n"
                                  "  return (SMCSYNTH_SPRAY_BOOM_E == 1.5 && sizeof(SMCSYNTH_SPRAY_BOOM_GAINS_SHA256) == 65) ? 0 : 2;\n"
                                  "}\n";
  const std::string inc = std::string(" -I") + dir.string() + " -I" + SMCSYNTH_TEST_RUNTIME_INCLUDE + " ";
  const std::string strict = " -Wall -Wextra -Werror -pedantic -fsyntax-only ";
  EXPECT_EQ(compile("-x c -std=c99" + strict + inc + (dir / "use.c").string()), 0);
  EXPECT_EQ(compile("-x c++ -std=c++17" + strict + inc + (dir / "use.c").string()), 0);
  std::filesystem::remove_all(dir);
}

}  // namespace
