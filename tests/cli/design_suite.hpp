#pragma once
// Shared by the `synth design` CLI tests: a test suite that runs `synth design FILE -o DIR`
// once (SetUpTestSuite) and removes DIR afterwards, and the firmware check that compiles a
// C99 program against a generated gains.h and links it with the runtime library.
#include <filesystem>
#include <fstream>
#include <string>

#include "synth_runner.hpp"

#ifndef SMCSYNTH_TEST_CXX_COMPILER
#error "SMCSYNTH_TEST_CXX_COMPILER must name the C++ compiler driver"
#endif

namespace smc::cli_test {

/// `Design::path()` names the design file; each Design gets its own static run.
template <class Design>
class DesignRunSuite : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(make_temp_dir());
    run_ = new ::smc::cli_test::Run(run_synth({"design", Design::path(), "-o", *dir_}));
  }
  static void TearDownTestSuite() {
    std::filesystem::remove_all(*dir_);
    delete dir_;
    delete run_;
    dir_ = nullptr;
    run_ = nullptr;
  }
  static std::string* dir_;
  static ::smc::cli_test::Run* run_;  // (qualified: testing::Test::Run() would hide it)
};
template <class Design>
std::string* DesignRunSuite<Design>::dir_ = nullptr;
template <class Design>
::smc::cli_test::Run* DesignRunSuite<Design>::run_ = nullptr;

/// Writes `c_source` to dir/firmware.c, compiles it as C99 (-Wall -Wextra -Werror
/// -pedantic) with dir and the runtime headers on the include path, links it with the
/// runtime library (and the sanitizer runtimes when the library is instrumented) and runs
/// it. Returns 0 on success, else the failing step's status; *out gets its output.
inline int build_and_run_firmware(const std::string& dir, const std::string& c_source, std::string* out) {
  const std::string main_c = dir + "/firmware.c";
  std::ofstream(main_c) << c_source;
  const std::string cxx = SMCSYNTH_TEST_CXX_COMPILER;
  const std::string obj = dir + "/firmware.o", exe = dir + "/firmware";
  if (int rc = shell(cxx + " -x c -std=c99 -Wall -Wextra -Werror -pedantic -I" + dir + " -I" +
                         SMCSYNTH_TEST_RUNTIME_INCLUDE + " -c " + main_c + " -o " + obj,
                     out)) {
    return rc;
  }
  if (int rc = shell(cxx + " " + obj + " " + SMCSYNTH_TEST_RUNTIME_LIB + " " + SMCSYNTH_TEST_LINK_FLAGS + " -o " + exe, out)) {
    return rc;
  }
  return shell(exe, out);
}

}  // namespace smc::cli_test
