// Reproducible output: the same design file and tool version give byte-identical gain files
// (gains.h, gains.json) at the same SOURCE_DATE_EPOCH, and the gain hash does not depend on
// the date (only the provenance date and the content hash over it change).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "synth_runner.hpp"

namespace smc::cli_test {
namespace {

const std::string kExample = std::string(SMCSYNTH_TEST_DATA_DIR) + "/../../examples/eha.toml";

std::string bytes_of(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::string json_field(const std::string& json, const std::string& key) {
  const auto at = json.find("\"" + key + "\"");
  if (at == std::string::npos) return {};
  const auto colon = json.find(':', at);
  const auto begin = json.find_first_not_of(' ', colon + 1);
  const auto end = json.find_first_of(",\n}", begin);
  return json.substr(begin, end - begin);
}

TEST(Reproducibility, TheSameDesignFileGivesByteIdenticalGainFiles) {
  const std::filesystem::path base = std::filesystem::path(::testing::TempDir()) / "reproducible";
  std::filesystem::remove_all(base);
  // Two runs at the same date: byte-identical gain files. A third at another date: the same
  // gain hash, only the date (and the content hash over it) differ.
  ::setenv("SOURCE_DATE_EPOCH", "1700000000", 1);
  const smc::cli_test::Run a = run_synth({"design", kExample, "-o", (base / "a").string(), "--quiet"});
  const smc::cli_test::Run b = run_synth({"design", kExample, "-o", (base / "b").string(), "--quiet"});
  ::setenv("SOURCE_DATE_EPOCH", "1800000000", 1);
  const smc::cli_test::Run c = run_synth({"design", kExample, "-o", (base / "c").string(), "--quiet"});
  ::unsetenv("SOURCE_DATE_EPOCH");
  ASSERT_EQ(a.exit_code, 0) << describe(a);
  ASSERT_EQ(b.exit_code, 0) << describe(b);
  ASSERT_EQ(c.exit_code, 0) << describe(c);
  for (const char* f : {"gains.h", "gains.json"}) {
    const std::string x = bytes_of(base / "a" / f);
    ASSERT_FALSE(x.empty()) << f;
    EXPECT_EQ(x, bytes_of(base / "b" / f)) << f << " differs between two runs of the same design file";
  }
  const std::string ja = bytes_of(base / "a" / "gains.json"), jc = bytes_of(base / "c" / "gains.json");
  ASSERT_FALSE(json_field(ja, "gains_sha256").empty());
  EXPECT_EQ(json_field(ja, "gains_sha256"), json_field(jc, "gains_sha256")) << "the date entered the gain hash";
  EXPECT_EQ(json_field(ja, "date"), "\"2023-11-14\"") << "SOURCE_DATE_EPOCH sets the provenance date";
  EXPECT_EQ(json_field(jc, "date"), "\"2027-01-15\"");
  EXPECT_NE(json_field(ja, "content_sha256"), json_field(jc, "content_sha256")) << "the content hash covers the date";
}

}  // namespace
}  // namespace smc::cli_test
