#!/usr/bin/env bash
# Longer fuzzing campaigns of the libFuzzer targets (fuzz/README.md):
#   scripts/fuzz.sh [SECONDS_PER_TARGET] [TARGET...]
# Default 1800 s per target, targets design_file matrix gains_json. Builds build-fuzz/ with
# clang, ASan+UBSan and libFuzzer (SMCSYNTH_BUILD_FUZZ=ON), then runs each target from its seed
# corpus; findings (crash-*, leak-*, timeout-*, oom-*) are left in build-fuzz/fuzz/long/<target>/.
# The test suite (scripts/test.sh) runs the same targets, built in build-asan/, for
# SMCSYNTH_FUZZ_SECONDS (60) each.
set -euo pipefail
repo_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$repo_root"
seconds="${1:-1800}"
shift || true
targets=("$@")
[[ ${#targets[@]} -gt 0 ]] || targets=(design_file matrix gains_json)
jobs="${JOBS:-$(nproc 2>/dev/null || echo 2)}"
cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
      -DSMCSYNTH_BUILD_FUZZ=ON -DSMCSYNTH_SANITIZE="address;undefined"
cmake --build build-fuzz -j"$jobs" --target design_file_fuzzer matrix_fuzzer gains_json_fuzzer
status=0
for t in "${targets[@]}"; do
  echo "==> fuzzing $t for $seconds s"
  bash fuzz/run_fuzzer.sh "build-fuzz/fuzz/${t}_fuzzer" "$t" "build-fuzz/fuzz/long/$t" "$seconds" || status=1
done
exit "$status"
