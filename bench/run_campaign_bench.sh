#!/usr/bin/env bash
# Campaign throughput: N samples of a 5 s simulated EHA closed loop (seed 001, Case III on the
# paper's model, the ±20 %/±1.2 % box of examples/eha_case3.toml) with 1 and 2 threads; prints
# samples per second, the parallel speed-up, the peak resident memory at N and at 10 N samples
# (streaming statistics: it must not grow with N), and checks the targets of the campaigns
# issue: N = 1000 in under 20 s, speed-up >= 1.8 from 1 to 2 threads. When synth is built
# with MPI (SMCSYNTH_WITH_MPI) and mpirun is installed, also N samples on 2 MPI ranks x 1
# thread, whose statistics must equal the single-process run's, and the worst-case search
# (--worst-case) alone and shared by the 2 ranks.
#
#   bench/run_campaign_bench.sh [BUILD_DIR] [N]      (default build, 1000)
#   BIG=100000 bench/run_campaign_bench.sh           (the memory run at BIG samples, default 10 N)
#
# Exit 1 if a target is missed, 2 on a build or usage error. Timings on a shared machine vary.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$root/build}"
n="${2:-1000}"
synth="$build/synth/synth"
if [[ ! -x "$synth" ]]; then
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null || exit 2
  cmake --build "$build" --target synth -j2 >/dev/null || exit 2
fi
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
# The Case III design with a 5 s first scenario.
sed 's/^duration = 3.0$/duration = 5.0/' "$root/examples/eha_case3.toml" > "$work/eha5.toml"

seconds_of() {  # wall-clock seconds and peak RSS [KiB] of a campaign; optional launcher prefix
  local threads="$1" samples="$2" out="$3"
  shift 3
  /usr/bin/time -f "%e %M" -o "$work/time.txt" "$@" "$synth" campaign "$work/eha5.toml" -o "$out" \
    --samples "$samples" --threads "$threads" --seed 1 --quiet >/dev/null
  cat "$work/time.txt"
}
big="${BIG:-$((10 * n))}"

read -r t1 rss1 < <(seconds_of 1 "$n" "$work/t1")
read -r t2 rss2 < <(seconds_of 2 "$n" "$work/t2")
read -r t10 rss10 < <(seconds_of 2 "$big" "$work/t10")
same_statistics() { cmp -s <(grep -v '"seconds"\|"threads"\|"processes"' "$1") <(grep -v '"seconds"\|"threads"\|"processes"' "$2"); }
if ! same_statistics "$work/t1/campaign.json" "$work/t2/campaign.json"; then
  echo "FAIL: the campaign statistics differ between 1 and 2 threads" >&2
  exit 1
fi
tm=0
wc1=0
wcm=0
worst_case_seconds() { /usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["worst_case"]["seconds"])' "$1"; }
if command -v mpirun >/dev/null 2>&1 && ldd "$synth" | grep -q libmpi; then
  # Root in containers; rss is mpirun's own (the ranks' peak is not in it).
  read -r tm _ < <(seconds_of 1 "$n" "$work/tm" mpirun --allow-run-as-root --oversubscribe -n 2)
  if ! same_statistics "$work/t1/campaign.json" "$work/tm/campaign.json"; then
    echo "FAIL: the campaign statistics differ between 1 process and 2 MPI ranks" >&2
    exit 1
  fi
  # The worst-case search (200 evaluations) alone and shared by 2 ranks.
  "$synth" campaign "$work/eha5.toml" -o "$work/w1" --samples 20 --threads 1 --seed 1 --worst-case --quiet >/dev/null
  mpirun --allow-run-as-root --oversubscribe -n 2 "$synth" campaign "$work/eha5.toml" -o "$work/wm" --samples 20 \
    --threads 1 --seed 1 --worst-case --quiet >/dev/null
  wc1="$(worst_case_seconds "$work/w1/campaign.json")"
  wcm="$(worst_case_seconds "$work/wm/campaign.json")"
fi
/usr/bin/python3 - "$n" "$big" "$t1" "$t2" "$t10" "$rss1" "$rss2" "$rss10" "$tm" "$wc1" "$wcm" <<'PY'
import sys, platform, datetime, os
n, big = int(sys.argv[1]), int(sys.argv[2])
t1, t2, t10, r1, r2, r10, tm, wc1, wcm = map(float, sys.argv[3:])
cpu = next((l.split(':', 1)[1].strip() for l in open('/proc/cpuinfo') if l.startswith('model name')), platform.machine())
print(f"Campaign throughput — {cpu}, {os.cpu_count()} cores, {datetime.datetime.utcnow():%Y-%m-%d %H:%M} UTC")
print(f"EHA Case III, 5 s simulated per sample, {n} samples\n")
print("| threads | samples | wall [s] | samples/s | peak RSS [MiB] |")
print("|---|---|---|---|---|")
print(f"| 1 | {n} | {t1:.2f} | {n / t1:.0f} | {r1 / 1024:.1f} |")
print(f"| 2 | {n} | {t2:.2f} | {n / t2:.0f} | {r2 / 1024:.1f} |")
print(f"| 2 | {big} | {t10:.2f} | {big / t10:.0f} | {r10 / 1024:.1f} |")
if tm > 0:
    print(f"| 2 MPI ranks x 1 | {n} | {tm:.2f} | {n / tm:.0f} | - |")
speedup = t1 / t2
print(f"\nspeed-up 1 -> 2 threads: {speedup:.2f}x (target >= 1.8); {n} samples on 2 threads: {t2:.2f} s (target < 20 s);")
print(f"peak RSS at {big} vs {n} samples: {r10 / r2:.2f}x (streaming statistics: ~1)")
if tm > 0:
    print(f"2 MPI ranks: {t1 / tm:.2f}x the 1-thread rate, statistics identical to the single-process run")
if wc1 > 0 and wcm > 0:
    print(f"worst-case search (200 evaluations): {wc1:.2f} s alone, {wcm:.2f} s shared by 2 MPI ranks ({wc1 / wcm:.2f}x)")
ok = speedup >= 1.8 and t2 < 20.0 and r10 <= 1.5 * r2
print("targets:", "met" if ok else "MISSED")
sys.exit(0 if ok else 1)
PY
