#!/usr/bin/env bash
# Simulation speed against SciPy at equal accuracy: the EHA (seed 001) Case III closed loop
# (examples/eha_case3.toml, scenario case-III-step-P1: plant P1, 1 mm step, 10 m/s^3 7 Hz
# disturbance, 3 s, Ts = 1 ms) through `synth simulate`, and the same loop written again in
# Python with scipy.integrate.solve_ivp (bench/eha_solve_ivp_reference.py). Prints the
# reported metrics of both sides with their relative difference, the largest deviation of the
# trajectories, and the wall times with the speed-up.
#
#   bench/run_solve_ivp_bench.sh [BUILD_DIR] [RUNS]      (default build, 20)
#
# Our time, two figures:
#   in-process  `synth campaign --threads 1` on a copy of the design whose only campaign
#               parameter is the nominal mass (low = high = 20 kg), so every sample is the
#               nominal run: its in-process "seconds" / samples. Includes the metrics and the
#               campaign statistics of each sample, so it is an upper bound of the simulation.
#   command     the whole `synth simulate ... --csv` command (process start, design parsing
#               and CSV writing included), median of RUNS by hyperfine (bash `date` loop if
#               hyperfine is missing).
# SciPy's time: time.perf_counter() around the simulation only, median of 5 runs.
# GAINS=path/gains.json skips the design step; SCIPY_ARGS adds options of the Python script
# (e.g. SCIPY_ARGS="--method DOP853 --rtol 1e-10").
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$root/build}"
runs="${2:-20}"
synth="$build/synth/synth"
[[ -x "$synth" ]] || { echo "run_solve_ivp_bench.sh: build $synth first" >&2; exit 2; }
design="$root/examples/eha_case3.toml"
scenario="case-III-step-P1"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

# 1. Gains (and report.json, our metrics as computed in C++).
report=""
if [[ -n "${GAINS:-}" ]]; then
  gains="$GAINS"
  [[ -f "$(dirname "$gains")/report.json" ]] && report="$(dirname "$gains")/report.json"
else
  "$synth" design "$design" -o "$work/design" --quiet >/dev/null
  gains="$work/design/gains.json"
  report="$work/design/report.json"
fi

# 2. Our run (the CSV the comparison reads).
"$synth" simulate "$design" --gains "$gains" --scenario "$scenario" --csv "$work/ours.csv" 2>"$work/simulate.txt" || {
  cat "$work/simulate.txt" >&2
  echo "run_solve_ivp_bench.sh: synth simulate failed" >&2
  exit 1
}

# 3a. In-process time: a campaign of the nominal run only.
samples=$((runs * 25))
/usr/bin/python3 - "$design" "$work/nominal.toml" "$scenario" <<'PY'
import sys
src, dst, scenario = sys.argv[1:]
text = open(src).read()
head = text.split("[[campaign.parameter]]")[0]
if "\n[campaign]" not in "\n" + head:
    head += f'\n[campaign]\nsamples = 0\nscenario = "{scenario}"\n'
head += '\n[[campaign.parameter]]\nname = "plant.mass"\ndistribution = "uniform"\nlow = 20.0\nhigh = 20.0\n'
open(dst, "w").write(head)
PY
"$synth" campaign "$work/nominal.toml" -o "$work/campaign" --gains "$gains" --scenario "$scenario" \
  --samples "$samples" --threads 1 --quiet >/dev/null
inproc="$(/usr/bin/python3 -c "import json,sys; c=json.load(open(sys.argv[1])); print(c['seconds'] / c['samples'])" "$work/campaign/campaign.json")"

# 3b. Whole-command time.
cmd=("$synth" simulate "$design" --gains "$gains" --scenario "$scenario" --csv "$work/timed.csv")
if command -v hyperfine >/dev/null; then
  hyperfine -N --warmup 3 --runs "$runs" --export-json "$work/hyperfine.json" "${cmd[*]}" >/dev/null 2>&1
  whole="$(/usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['results'][0]['median'])" "$work/hyperfine.json")"
  whole_how="hyperfine, median of $runs"
else
  : >"$work/times.txt"
  for _ in $(seq "$runs"); do
    start=$(date +%s.%N)
    "${cmd[@]}" 2>/dev/null
    end=$(date +%s.%N)
    echo "$end - $start" | /usr/bin/python3 -c "import sys; print(eval(sys.stdin.read()))" >>"$work/times.txt"
  done
  whole="$(/usr/bin/python3 -c "import statistics,sys; print(statistics.median(float(l) for l in open(sys.argv[1])))" "$work/times.txt")"
  whole_how="bash date loop, median of $runs"
fi

# 4. The SciPy reference.
report_args=()
[[ -n "$report" ]] && report_args=(--report "$report")
# shellcheck disable=SC2086
/usr/bin/python3 "$root/bench/eha_solve_ivp_reference.py" "$gains" --design "$design" --scenario "$scenario" \
  --repeat 5 --compare "$work/ours.csv" "${report_args[@]}" --json "$work/scipy.json" ${SCIPY_ARGS:-} >"$work/scipy.txt"

# 5. The table.
/usr/bin/python3 - "$work/scipy.json" "$inproc" "$whole" "$whole_how" "$samples" "$(cat "$work/simulate.txt")" <<'PY'
import json, math, os, platform, sys
res = json.load(open(sys.argv[1]))
inproc, whole = float(sys.argv[2]), float(sys.argv[3])
whole_how, samples, summary = sys.argv[4], int(sys.argv[5]), sys.argv[6]
names = ["rise_time", "settling_time", "overshoot_percent", "steady_state_error", "max_error", "rms_error",
         "control_effort_l2", "control_effort_l1", "chattering_index", "limit_cycle", "limit_cycle_amplitude",
         "tail_error", "layer_exits", "saturated_samples"]
ours = res["ours_metrics"]
ref = res["report_metrics"] or {}
sp = res["metrics"]
def f(v):
    return "-" if v is None or (isinstance(v, float) and math.isnan(v)) else f"{v:.9g}"
cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), platform.machine())
print(f"EHA {res['scenario']} ({res['duration']:g} s simulated) - {cpu}, {os.cpu_count()} cores")
print(f"ours: {summary.split('; time series')[0]}")
print(f"SciPy: solve_ivp {res['method']}, rtol {res['rtol']:g}, atol {res['atol']}, max_step {res['max_step']:g} s; "
      f"{res['stats']['calls']} calls, {res['stats']['nfev']} derivative evaluations, {res['stats']['events']} sign switches\n")
print("| metric | ours | SciPy | rel. difference |")
print("|---|---|---|---|")
worst = 0.0
for n in names:
    a, b = ours[n], sp[n]
    if a is None or b is None or (isinstance(a, float) and math.isnan(a)):
        d = "-"
    elif a == b:
        d = "0"
    else:
        rel = abs(a - b) / max(abs(a), abs(b))
        worst = max(worst, rel)
        d = f"{rel:.1e}"
    print(f"| {n} | {f(a)} | {f(b)} | {d} |")
dev = res["max_deviation"]
print(f"\nworst relative metric difference {worst:.1e}; max |y_SciPy - y_ours| {dev.get('output', float('nan')):.2e} m, "
      f"max |u_SciPy - u_ours| {dev.get('u', float('nan')):.2e} rad/s")
if ref:
    same = all((ours[n] == ref.get(n)) or (ours[n] is None and ref.get(n) is None) or
               (isinstance(ours[n], float) and math.isnan(ours[n]) and ref.get(n) is not None and math.isnan(ref[n]))
               for n in names)
    print("metric code check: the script's metrics of our CSV " + ("equal" if same else "DIFFER from") +
          " report.json's (C++)")
sp_t = res["wall_median"]
print("\n| run | wall [s] | SciPy / ours |")
print("|---|---|---|")
print(f"| ours, in-process (campaign --threads 1, {samples} nominal samples, per sample) | {inproc:.3e} | {sp_t / inproc:.0f}x |")
print(f"| ours, whole `synth simulate` command ({whole_how}) | {whole:.3e} | {sp_t / whole:.0f}x |")
print(f"| SciPy solve_ivp (perf_counter, median of {len(res['wall_runs'])}) | {sp_t:.3e} | 1 |")
PY
