#!/usr/bin/env bash
# Runs one libFuzzer target from its seed corpus for a fixed time.
#   fuzz/run_fuzzer.sh BINARY TARGET WORK_DIR SECONDS
# TARGET is design_file, matrix or gains_json: the seeds are fuzz/corpus/TARGET/ (and, for
# design_file, every examples/*.toml). New inputs go to WORK_DIR/corpus (never into the
# source tree); a crash, leak, sanitizer report, timeout (10 s per input) or memory blow-up
# (4 GiB) is written to WORK_DIR/ and fails the run (libFuzzer's exit code).
set -euo pipefail
bin="$1" target="$2" work="$3" seconds="$4"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
mkdir -p "$work/corpus"
cp "$here/corpus/$target/"* "$work/corpus/"
if [[ "$target" == design_file ]]; then cp "$here/../examples/"*.toml "$work/corpus/"; fi
cd "$work"
ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}" \
UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}" \
  "$bin" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=4096 -print_final_stats=1 \
         -artifact_prefix="$work/" "$work/corpus"
