#!/usr/bin/env bash
# Full test run, as CI does it (.ci/run execs this script):
#   1. install dependencies                      scripts/setup.sh
#   2. build/       Release, tests on, MPI on    every CTest test (unit, CLI incl. mpirun -n 2, packaging)
#   3. build-asan/  clang, -O2, ASan+UBSan,      the runtime, models, verify, synth and CLI tests
#                                                (but three slow spray-boom cases, see below),
#                   libFuzzer instrumentation    and the three fuzz targets for SMCSYNTH_FUZZ_SECONDS
#                                                (60) each from their seed corpus (label fuzz)
#   4. valgrind on the runtime tests (Release build), when valgrind is installed
# Longer fuzzing: scripts/fuzz.sh. Works from any directory. Environment: JOBS (parallelism,
# default nproc), SMCSYNTH_SKIP_ASAN=1 to skip step 3, SMCSYNTH_SKIP_SETUP=1 to skip step 1,
# SMCSYNTH_FUZZ_SECONDS per fuzz target (default 60; 0 skips the fuzz tests).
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
  # One sanitizer build serves the unit tests and the fuzz targets: clang (libFuzzer is
  # clang's), our libraries instrumented for coverage (-fsanitize=fuzzer-no-link), -O2 with
  # line tables only (symbolised reports, a much faster build than full debug info).
  if [[ -f build-asan/CMakeCache.txt ]] && ! grep -q '^CMAKE_CXX_COMPILER:[A-Z]*=.*clang++' build-asan/CMakeCache.txt; then
    step "build-asan/ was configured with another compiler: starting it afresh"
    rm -rf build-asan
  fi
  fuzz_seconds="${SMCSYNTH_FUZZ_SECONDS:-60}"
  step "configure build-asan/ (clang, -O2, SMCSYNTH_SANITIZE=address;undefined, SMCSYNTH_BUILD_FUZZ=ON)"
  cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
        -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -gline-tables-only -DNDEBUG" -DSMCSYNTH_BUILD_TESTS=ON \
        -DSMCSYNTH_SANITIZE="address;undefined" -DSMCSYNTH_BUILD_FUZZ=ON \
        -DSMCSYNTH_FUZZ_SECONDS="$fuzz_seconds"

  step "build build-asan/ (-j${jobs})"
  cmake --build build-asan -j"${jobs}"

  labels='runtime|models|verify|synth|cli|fuzz'
  [[ "$fuzz_seconds" == "0" ]] && labels='runtime|models|verify|synth|cli'
  step "ctest in build-asan/ (labels ${labels//|/, }; fuzz: ${fuzz_seconds} s per target)"
  # Any sanitizer report aborts the test (-fno-sanitize-recover=all), so it fails; a fuzz
  # target's crash, leak, timeout or sanitizer report fails its test (fuzz/run_fuzzer.sh).
  # Left to the Release pass (step 2), for the CI time budget: three cases that each repeat the
  # spray boom's full design several times (1.5-4.5 min apiece under ASan, the spectral check
  # dominating); the same code runs sanitized in SprayBoomDesign.*, SprayBoomDesignFailures.*
  # and the unit-level fault-injection and tuning tests.
  asan_skip='^(CliFaultInjection\.EverySdpFaultStopsTheSprayBoomDesignWithItsEvidence'
  asan_skip+='|SprayBoomTuning\.ImprovesOnTheDesignFileWithEveryCertificateHoldingAndIsDeterministic'
  asan_skip+='|SprayBoomDesignHHat\.EstimateErrorsInsideTheCertifiedRangeStayStable)$'
  ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1}" \
  UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}" \
    ctest --test-dir build-asan --output-on-failure -j"${jobs}" -L "^(${labels})\$" -E "$asan_skip"
fi

if command -v valgrind >/dev/null 2>&1 && [[ -x build/tests/runtime_tests ]]; then
  step "valgrind on the runtime tests (build/tests/runtime_tests)"
  SMCSYNTH_ABUSE_STEPS=10000 valgrind --error-exitcode=1 --leak-check=full --errors-for-leak-kinds=definite \
           --quiet build/tests/runtime_tests --gtest_brief=1
fi

step "all tests passed"
