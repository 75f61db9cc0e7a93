#!/usr/bin/env bash
# Every benchmark of bench/, one after the other, into one Markdown report headed by the
# machine, the BLAS in use, the compiler and the date. Printed, and written into
# docs/performance.md between the markers "<!-- bench:run_all begin -->" and "... end -->"
# (replacing the previous run; --no-docs leaves the docs alone).
#
#   bench/run_all.sh [BUILD_DIR] [--no-docs] [--quick]
#
# BUILD_DIR (default build) is configured with SMCSYNTH_BUILD_BENCH=ON and built if needed.
# --quick: fewer repeats and sizes up to n = 40 (a few minutes instead of about a quarter of an
# hour); the campaign bench then runs 200 samples. Needs python3-cvxopt, numpy and scipy
# (scripts/setup.sh --with-python-generators); a bench whose peer is missing reports that and
# the run goes on. Exit 1 if any bench failed or missed its target, after running them all.
# Run on an otherwise idle machine: the figures are wall-clock times.
set -uo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="$root/build"
docs=1
quick=0
for arg in "$@"; do
  case "$arg" in
    --no-docs) docs=0 ;;
    --quick) quick=1 ;;
    -*) echo "run_all.sh: unknown option '$arg'" >&2; exit 2 ;;
    *) build="$(cd "$arg" 2>/dev/null && pwd || echo "$arg")" ;;
  esac
done
py=/usr/bin/python3

echo "==> configure and build $build (Release, SMCSYNTH_BUILD_BENCH=ON)" >&2
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DSMCSYNTH_BUILD_BENCH=ON >/dev/null || exit 2
cmake --build "$build" -j"$(nproc)" --target synth runtime_bench synthesis_growth_bench >/dev/null || exit 2

report="$(mktemp)"
trap 'rm -f "$report"' EXIT
failed=()

blas_path="$(readlink -f /etc/alternatives/libblas.so.3-x86_64-linux-gnu 2>/dev/null || echo unknown)"
blas_pkg="$(dpkg -S "$blas_path" 2>/dev/null | cut -d: -f1 | head -1)"
blas_ver="$( [[ -n "$blas_pkg" ]] && dpkg-query -W -f='${Version}' "$blas_pkg" 2>/dev/null)"
cpu="$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//')"
cxx="$(grep -m1 '^CMAKE_CXX_COMPILER:' "$build/CMakeCache.txt" | cut -d= -f2)"
octave="$(octave-cli --version 2>/dev/null | head -1 | awk '{print $NF}')"
{
  echo "### Full run of bench/run_all.sh"
  echo
  echo "- Date: $(date -u '+%Y-%m-%d %H:%M UTC')"
  echo "- Machine: ${cpu:-$(uname -m)}, $(nproc) cores, $(awk '/MemTotal/ {printf "%.0f GiB", $2/1048576}' /proc/meminfo)"
  echo "- BLAS: $blas_path${blas_pkg:+ ($blas_pkg $blas_ver)}"
  echo "- Compiler: $("${cxx:-c++}" --version | head -1), Release"
  echo "- Peers: CVXOPT $($py -c 'import cvxopt; print(cvxopt.__version__)' 2>/dev/null || echo absent), SciPy $($py -c 'import scipy; print(scipy.__version__)' 2>/dev/null || echo absent), Octave ${octave:-absent}"
  echo "- Commit: $(git -C "$root" rev-parse --short HEAD 2>/dev/null)$(git -C "$root" diff --quiet 2>/dev/null || echo ' (with local changes)')"
  echo
} >>"$report"

section() {  # section TITLE COMMAND...: runs COMMAND, its stdout into the report in a code block
  local title="$1"
  shift
  echo "==> $title" >&2
  {
    echo "#### $title"
    echo
    echo '```'
  } >>"$report"
  if ! "$@" >>"$report" 2> >(tail -5 >&2); then
    failed+=("$title")
    echo "(failed or missed its target)" >>"$report"
  fi
  {
    echo '```'
    echo
  } >>"$report"
}

if [[ $quick -eq 1 ]]; then
  sizes=(2 5 10 20 40) repeat=3 campaign_n=200
else
  sizes=(2 5 10 20 40 60) repeat=5 campaign_n=1000
fi

section "Runtime: ns per step() (Google Benchmark)" bash "$root/bench/run_runtime_bench.sh" "$build"
section "LMI and Riccati growth vs CVXOPT and SciPy" \
  $py "$root/bench/synthesis_growth_bench.py" --bench "$build/bench/synthesis_growth_bench" --repeat "$repeat" \
  --sizes "${sizes[@]}"
section "Observer-gain ladder (delay bisection) vs CVXOPT" \
  $py "$root/bench/observer_gain_bench.py" --synth "$build/synth/synth" --repeat "$repeat"
section "DARE vs SciPy and Octave control" \
  $py "$root/bench/riccati_bench.py" --synth "$build/synth/synth" --repeat "$repeat"
section "Simulation: real-time factor per seed" bash "$root/bench/run_simulation_bench.sh" "$build"
section "Simulation vs SciPy solve_ivp (EHA)" bash "$root/bench/run_solve_ivp_bench.sh" "$build"
section "Campaigns: throughput, threads, MPI ranks, memory" bash "$root/bench/run_campaign_bench.sh" "$build" "$campaign_n"

if [[ ${#failed[@]} -gt 0 ]]; then
  printf 'Failed or missed a target: %s\n\n' "$(IFS=';'; echo "${failed[*]}")" >>"$report"
fi
cat "$report"

if [[ $docs -eq 1 ]]; then
  doc="$root/docs/performance.md"
  begin='<!-- bench:run_all begin -->'
  end='<!-- bench:run_all end -->'
  $py - "$doc" "$report" "$begin" "$end" <<'PY'
import sys
doc, report, begin, end = sys.argv[1:]
text = open(doc, encoding="utf-8").read()
body = open(report, encoding="utf-8").read()
block = f"{begin}\n{body}{end}"
if begin in text and end in text:
    head, rest = text.split(begin, 1)
    text = head + block + rest.split(end, 1)[1]
else:
    text = text.rstrip("\n") + "\n\n## Latest full benchmark run\n\n" + block + "\n"
tmp = doc + ".tmp"
open(tmp, "w", encoding="utf-8").write(text)
import os
os.replace(tmp, doc)
PY
  echo "==> written into docs/performance.md" >&2
fi
[[ ${#failed[@]} -eq 0 ]]
