#!/usr/bin/env bash
# Runtime step benchmarks (bench/runtime_bench.cpp): builds the runtime_bench target in a
# Release build directory, runs it with 5 repetitions and prints one Markdown table on
# stdout: controller | median ns/step | allocations/step | goal | met?, headed by the
# machine, compiler, BLAS and date. Build and benchmark progress go to stderr.
#
#   bench/run_runtime_bench.sh [BUILD_DIR]      (default: build-bench, relative to the repo)
#
# A fresh BUILD_DIR is configured runtime-only (the runtime needs nothing else); an existing
# one keeps its options and gets SMCSYNTH_BUILD_BENCH=ON and CMAKE_BUILD_TYPE=Release.
# Exit status: 0 if every median is within the goal and every allocation count is 0, 1 if
# not (or a benchmark failed), 2 on a usage or build error.
set -euo pipefail

readonly goal_ns=200
readonly repetitions=5

if [[ $# -gt 1 || ${1:-} == -h || ${1:-} == --help ]]; then
  echo "usage: $0 [BUILD_DIR]" >&2
  exit 2
fi

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${1:-build-bench}
[[ $build == /* ]] || build="$repo/$build"

configure=(-DCMAKE_BUILD_TYPE=Release -DSMCSYNTH_BUILD_BENCH=ON)
if [[ ! -f $build/CMakeCache.txt ]]; then
  configure+=(-DSMCSYNTH_RUNTIME_ONLY=ON)
fi
cmake -S "$repo" -B "$build" "${configure[@]}" >&2 || exit 2
cmake --build "$build" --target runtime_bench -j "$(nproc)" >&2 || exit 2

cache="$build/CMakeCache.txt"
cache_value() {  # cache_value NAME: the value of a CMake cache entry (empty if absent)
  sed -n "s/^$1:[A-Z]*=//p" "$cache" | head -n 1
}

sanitize=$(cache_value SMCSYNTH_SANITIZE)
if [[ -n $sanitize ]]; then
  echo "warning: $build is built with SMCSYNTH_SANITIZE=$sanitize; timings are not representative" >&2
fi

json="$build/bench/runtime_bench.json"
"$build/bench/runtime_bench" --benchmark_repetitions="$repetitions" --benchmark_report_aggregates_only=true \
  --benchmark_out="$json" --benchmark_out_format=json >&2 || exit 2

# ------------------------------------------------------------------ environment header
cpu=$(sed -n 's/^model name[[:space:]]*:[[:space:]]*//p' /proc/cpuinfo | head -n 1)
cores=$(grep -c '^processor' /proc/cpuinfo || true)

cxx=$(cache_value CMAKE_CXX_COMPILER)
cxx_version=$("$cxx" --version 2>/dev/null | head -n 1 || true)
cxx_flags="$(cache_value CMAKE_CXX_FLAGS) $(cache_value CMAKE_CXX_FLAGS_RELEASE)"
cxx_flags=$(echo "$cxx_flags" | xargs)

# BLAS: the library the CMake cache found (full builds), else the system alternative.
blas=$(cache_value BLAS_LIBRARIES | cut -d';' -f1)
if [[ -z $blas ]]; then
  blas=$(sed -n 's/^BLAS_[A-Za-z0-9_]*_LIBRARY:FILEPATH=\(\/.*\)$/\1/p' "$cache" | head -n 1)
fi
blas_source="the CMake cache"
if [[ -z $blas ]] && command -v update-alternatives >/dev/null 2>&1; then
  blas=$(update-alternatives --query libblas.so.3-x86_64-linux-gnu 2>/dev/null | sed -n 's/^Value: //p' || true)
  blas_source="update-alternatives libblas.so.3-x86_64-linux-gnu"
fi
if [[ -n $blas ]]; then
  package=$(dpkg -S "$(readlink -f "$blas")" 2>/dev/null | head -n 1 | cut -d: -f1 || true)
  if [[ -n $package ]]; then
    blas="$blas ($package $(dpkg-query -W -f='${Version}' "$package" 2>/dev/null || true))"
  fi
  blas="$blas, via $blas_source"
else
  blas="unknown"
fi

gbench=$(dpkg-query -W -f='${Version}' libbenchmark-dev 2>/dev/null || echo unknown)

echo "- Machine: ${cpu:-unknown CPU}, $cores cores (/proc/cpuinfo)"
echo "- Compiler: ${cxx_version:-$cxx} ($cxx), flags: ${cxx_flags:-none}"
echo "- BLAS: $blas (the runtime itself uses none)"
echo "- Google Benchmark: $gbench (libbenchmark-dev)"
echo "- Date: $(date -u '+%Y-%m-%d %H:%M UTC')"
echo

# ------------------------------------------------------------------------------ table
/usr/bin/python3 - "$json" "$goal_ns" "$repetitions" <<'PY'
import json
import sys

path, goal, repetitions = sys.argv[1], float(sys.argv[2]), int(sys.argv[3])
with open(path, encoding="utf-8") as f:
    document = json.load(f)

to_ns = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}
rows = {}  # run name -> {"median": ns, "allocs": [...], "error": str}
order = []
for b in document.get("benchmarks", []):
    name = b.get("run_name", b.get("name", "?"))
    if name not in rows:
        rows[name] = {"median": None, "allocs": [], "error": None}
        order.append(name)
    row = rows[name]
    if b.get("error_occurred"):
        row["error"] = b.get("error_message", "error")
        continue
    if b.get("run_type") != "aggregate":
        continue
    aggregate = b.get("aggregate_name")
    if aggregate == "median":
        row["median"] = float(b["cpu_time"]) * to_ns[b.get("time_unit", "ns")]
    if aggregate in ("mean", "median") and "allocs_per_step" in b:
        row["allocs"].append(float(b["allocs_per_step"]))

if not order:
    print("no benchmark results in " + path)
    sys.exit(1)

goal_text = "≤ %g ns" % goal
print("| controller | median ns/step | allocations/step | goal (%s) | met? |" % goal_text)
print("|---|---:|---:|---|---|")
failures = []
for name in order:
    row = rows[name]
    median, allocs, error = row["median"], row["allocs"], row["error"]
    if error is not None or median is None or not allocs:
        why = error if error is not None else "no median/allocation aggregate"
        print("| `%s` | – | – | %s | **no** (%s) |" % (name, goal_text, why))
        failures.append(name)
        continue
    worst_allocs = max(allocs)  # the mean is 0 only if every repetition allocated nothing
    met = median <= goal and worst_allocs == 0.0
    allocs_text = "0" if worst_allocs == 0.0 else "%.3g" % worst_allocs
    print("| `%s` | %.1f | %s | %s | %s |" % (name, median, allocs_text, goal_text, "yes" if met else "**no**"))
    if not met:
        failures.append(name)

print()
print("Median CPU time of %d repetitions per step() call; allocations counted by a replaced "
      "global operator new during the timed loops." % repetitions)
if failures:
    print("FAILED (%d of %d): %s" % (len(failures), len(order), ", ".join(failures)))
    sys.exit(1)
print("All %d benchmarks meet the goal with 0 allocations." % len(order))
PY
