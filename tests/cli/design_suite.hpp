#pragma once
// Shared by the `synth design` CLI tests: a test suite that runs `synth design FILE -o DIR`
// once (SetUpTestSuite) and removes DIR afterwards, and the firmware check that compiles a
// C99 program against a generated gains.h and links it with the runtime library.
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "synth_runner.hpp"

#ifndef SMCSYNTH_TEST_CXX_COMPILER
#error "SMCSYNTH_TEST_CXX_COMPILER must name the C++ compiler driver"
#endif

namespace smc::cli_test {

/// `synth design PATH -o DEST`, computed once per (design file content, synth binary) and
/// shared by the test processes: CTest runs every test case in its own process, so a suite's
/// SetUpTestSuite alone would redo the design for each case (over a minute each under ASan).
/// The first process runs it into a cache directory under a file lock; every process then
/// copies the pristine outputs into its own DEST, so the tests stay isolated.
inline Run cached_design_run(const std::string& path, const std::string& dest) {
  namespace fs = std::filesystem;
  const std::string exe = SMCSYNTH_SYNTH_EXE;
  std::error_code ec;
  const auto stamp = std::to_string(fs::file_size(exe, ec)) + ":" +
                     std::to_string(fs::last_write_time(exe, ec).time_since_epoch().count());
  const std::size_t key = std::hash<std::string>{}(path + "\n" + read_text(path) + "\n" + exe + "\n" + stamp);
  const std::string cache = ::testing::TempDir() + "smcsynth_design_cache_" + std::to_string(key);
  const int lock = ::open((cache + ".lock").c_str(), O_CREAT | O_RDWR, 0600);
  if (lock >= 0) ::flock(lock, LOCK_EX);
  Run run;
  const fs::path done = fs::path(cache) / ".run" / "exit_code";
  if (fs::exists(done)) {
    run.exit_code = std::stoi(read_text(done.string()));
    run.out = read_text(cache + "/.run/out");
    run.err = read_text(cache + "/.run/err");
  } else {
    fs::remove_all(cache, ec);
    fs::create_directories(cache);
    run = run_synth({"design", path, "-o", cache});
    fs::create_directories(cache + "/.run");
    std::ofstream(cache + "/.run/out", std::ios::binary) << run.out;
    std::ofstream(cache + "/.run/err", std::ios::binary) << run.err;
    std::ofstream(done) << run.exit_code;  // last: marks the entry complete
  }
  if (lock >= 0) {
    ::flock(lock, LOCK_UN);
    ::close(lock);
  }
  for (const auto& entry : fs::directory_iterator(cache)) {
    if (entry.path().filename() == ".run") continue;
    fs::copy(entry.path(), fs::path(dest) / entry.path().filename(),
             fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  }
  return run;
}

/// `Design::path()` names the design file; each Design gets its own static run.
template <class Design>
class DesignRunSuite : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(make_temp_dir());
    run_ = new ::smc::cli_test::Run(cached_design_run(Design::path(), *dir_));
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
