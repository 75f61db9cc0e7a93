#!/usr/bin/env bash
# Full test run, as CI does it (.ci/run execs this script):
#   1. install dependencies                      scripts/setup.sh
#   2. build/       Release, tests on, MPI on    every CTest test (unit, CLI incl. mpirun -n 2, packaging)
#   3. build-asan/  RelWithDebInfo, ASan+UBSan   the runtime, models, verify, synth and CLI tests
#   4. valgrind on the runtime tests (Release build), when valgrind is installed
#   5. build-fuzz/  clang, ASan+UBSan+libFuzzer  the fuzz targets, SMCSYNTH_FUZZ_SECONDS (60) each;
#                   only with SMCSYNTH_FUZZ=1 for now (CI time budget, docs/reliability.md)
# Works from any directory. Environment: JOBS (parallelism, default nproc),
# SMCSYNTH_SKIP_ASAN=1 to skip step 3, SMCSYNTH_SKIP_SETUP=1 to skip step 1,
# SMCSYNTH_FUZZ=1 to run step 5, SMCSYNTH_FUZZ_SECONDS per fuzz target (default 60).
set -euo pipefail

repo_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$repo_root"
jobs="${JOBS:-$(nproc 2>/dev/null || echo 2)}"

step() { printf '\n==> [%s] %s\n' "$(date +%H:%M:%S)" "$*"; }

if [[ "${SMCSYNTH_SKIP_SETUP:-0}" != "1" ]]; then
  step "install dependencies (scripts/setup.sh)"
  bash scripts/setup.sh
fi

step "configure build/ (Release, SMCSYNTH_BUILD_TESTS=ON, SMCSYNTH_WITH_MPI=ON)"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DSMCSYNTH_BUILD_TESTS=ON -DSMCSYNTH_WITH_MPI=ON

step "build build/ (-j${jobs})"
cmake --build build -j"${jobs}"

step "ctest in build/ (all tests)"
ctest --test-dir build --output-on-failure -j"${jobs}"

if [[ "${SMCSYNTH_SKIP_ASAN:-0}" != "1" ]]; then
  step "configure build-asan/ (RelWithDebInfo, SMCSYNTH_SANITIZE=address;undefined)"
  cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSMCSYNTH_BUILD_TESTS=ON \
        -DSMCSYNTH_SANITIZE="address;undefined"

  step "build build-asan/ (-j${jobs})"
  cmake --build build-asan -j"${jobs}"

  step "ctest in build-asan/ (labels runtime, models, verify, synth, cli)"
  # Any sanitizer report aborts the test (-fno-sanitize-recover=all), so it fails.
  ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1}" \
  UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}" \
    ctest --test-dir build-asan --output-on-failure -j"${jobs}" \
          -L '^(runtime|models|verify|synth|cli)$'
fi

if command -v valgrind >/dev/null 2>&1 && [[ -x build/tests/runtime_tests ]]; then
  step "valgrind on the runtime tests (build/tests/runtime_tests)"
  SMCSYNTH_ABUSE_STEPS=10000 valgrind --error-exitcode=1 --leak-check=full --errors-for-leak-kinds=definite \
           --quiet build/tests/runtime_tests --gtest_brief=1
fi

if [[ "${SMCSYNTH_FUZZ:-0}" == "1" ]]; then
  step "configure build-fuzz/ (clang, ASan+UBSan, libFuzzer; fuzz targets only)"
  # -O1 with line tables: fast to build, fast enough to fuzz, symbolised reports.
  cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
        -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" -DSMCSYNTH_BUILD_TESTS=OFF \
        -DSMCSYNTH_BUILD_FUZZ=ON -DSMCSYNTH_SANITIZE="address;undefined" \
        -DSMCSYNTH_FUZZ_SECONDS="${SMCSYNTH_FUZZ_SECONDS:-60}"

  step "build build-fuzz/ (-j${jobs})"
  cmake --build build-fuzz -j"${jobs}" --target design_file_fuzzer matrix_fuzzer gains_json_fuzzer

  step "fuzz: each target from its seed corpus (ctest -L fuzz in build-fuzz/)"
  ctest --test-dir build-fuzz --output-on-failure -j"${jobs}" -L fuzz
fi

step "all tests passed"
