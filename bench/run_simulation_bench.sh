#!/usr/bin/env bash
# Simulation speed: the real-time factor (simulated seconds per wall-clock second) of every
# seed's first scenario with its designed gains, through `synth simulate` (process start,
# design-file parsing and CSV writing included, so the figure is a lower bound of the
# integrator's own speed). Prints one Markdown table.
#
#   bench/run_simulation_bench.sh [BUILD_DIR]      (default build)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$root/build}"
synth="$build/synth/synth"
[[ -x "$synth" ]] || { echo "run_simulation_bench.sh: build $synth first" >&2; exit 2; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
echo "| seed | example | first scenario | simulated [s] | wall [s] | real-time factor |"
echo "|---|---|---|---|---|---|"
for entry in "000 spray_boom" "001 eha" "002 friction_drive" "003 hydraulic_exciter" "004 electropneumatic"; do
  read -r seed name <<<"$entry"
  file="$root/examples/$name.toml"
  "$synth" design "$file" -o "$work/$name" --quiet >/dev/null
  scenario="$(/usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['scenarios'][0]['name'])" "$work/$name/report.json")"
  best=""
  for _ in 1 2 3; do
    start=$(date +%s.%N)
    "$synth" simulate "$file" --gains "$work/$name/gains.json" --scenario "$scenario" --csv "$work/$name.csv" 2>/dev/null
    end=$(date +%s.%N)
    wall=$(/usr/bin/python3 -c "print(f'{$end - $start:.4f}')")
    if [[ -z "$best" ]] || /usr/bin/python3 -c "import sys; sys.exit(0 if $wall < $best else 1)"; then best="$wall"; fi
  done
  simulated="$(tail -n 1 "$work/$name.csv" | cut -d, -f1)"
  /usr/bin/python3 - "$seed" "$name" "$scenario" "$simulated" "$best" <<'PY'
import sys
seed, name, scenario, simulated, wall = sys.argv[1:]
print(f"| {seed} | {name} | {scenario} | {float(simulated):.2f} | {float(wall):.3f} | {float(simulated) / float(wall):.0f} |")
PY
done
