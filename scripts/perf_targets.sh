#!/usr/bin/env bash
# Issue 13's targets, each with the figure measured now (not a test: run it on a quiet machine).
# Usage: bash scripts/perf_targets.sh [build]      FULL=1 adds yade_compare at 10,000 particles (~15 min)
# Prints one line per target: what, the figure, the target, met / not met. Baseline for "2x fewer genesis
# steps": commit 79351d1 (issue 13's measurements): 16,500 steps at coarse, 9,500 at normal.
# Every run: Gravel A, sigma_pb 24.5 MPa, seed 1, 150 mm cube, 0.5 /s, to 0.7 x peak post-peak.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
D="$PWD/$build/cli/demcal"
# libgomp's default spin count, set explicitly: otherwise demcal switches to the passive wait policy
# when the load is >= 1 (cli/omp_wait.hpp), which back-to-back runs trip, and a 2-thread figure then
# measures futex wake-ups (coarse second core 0.81x passive against 1.19-1.21x spinning, 18 Dec 2026).
export GOMP_SPINCOUNT=${GOMP_SPINCOUNT:-300000}
# The two vCPUs of this VM ran the same 1-thread step 27 % apart, and which one is the slower changes
# within minutes to hours (vCPU 1 on 18 Dec 2026 at 06:20 and 08:36 UTC, vCPU 0 at 08:14 and 08:40: a
# neighbour on the host core's other hyperthread, presumably; no steal time is reported). So every 1-thread figure is taken on one named vCPU: PIN_CPU,
# by default the faster in a short benchmark probe run first; the step benchmark and the normal
# 1-thread run on both, the YADE comparison with both codes on the same one.
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "commit $(git rev-parse --short HEAD)$(git diff --quiet || echo ' (modified)'), $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg), $(date -u +%FT%TZ)"
probe() { taskset -c "$1" "$build/tests/bench_step" --benchmark_filter='Damaged' --benchmark_format=json 2>/dev/null |
  python3 -c "import json,sys; print(min(1e9 * b['ns_per_bond_step'] for b in json.load(sys.stdin)['benchmarks']))"; }
if [ -z "${PIN_CPU:-}" ]; then
  p0=$(probe 0); p1=$(probe 1)
  PIN_CPU=$(python3 -c "print(0 if $p0 <= $p1 else 1)")
  echo "probe: BM_DamagedSpecimenStep/1 $p0 ns on vCPU 0, $p1 ns on vCPU 1: PIN_CPU=$PIN_CPU"
fi
export PIN_CPU
other_cpu=$(( (PIN_CPU + 1) % $(nproc) ))
run() {  # resolution threads tag [vCPU] (1-thread runs on vCPU PIN_CPU unless named)
  local pin=(); [ "$2" = 1 ] && pin=(taskset -c "${4:-$PIN_CPU}")
  "${pin[@]}" "$D" simulate --mix "Gravel A" --pb-strength-mpa 24.5 --resolution "$1" --threads "$2" --quiet --json > "$work/$3.json"
}
run coarse 1 c1
run coarse 2 c2
run normal 2 n2
run normal 1 n1
run normal 1 n1o "$other_cpu"
taskset -c "$PIN_CPU" "$build/tests/bench_step" --benchmark_filter='Damaged|FlatJoint/1' --benchmark_format=json 2>/dev/null > "$work/bench.json"
taskset -c "$other_cpu" "$build/tests/bench_step" --benchmark_filter='Damaged' --benchmark_format=json 2>/dev/null > "$work/bench_other.json"
DEMCAL_SKIP_BUILD=1 bash scripts/yade_compare.sh 2000 1 2000 > "$work/yade2000.txt" 2>&1 || true
[ -n "${FULL:-}" ] && { DEMCAL_SKIP_BUILD=1 bash scripts/yade_compare.sh 10000 1 3000 > "$work/yade10000.txt" 2>&1 || true; }
python3 - "$work" "$PIN_CPU" "$other_cpu" <<'PY'
import json, os, re, sys
w, cpu, other = sys.argv[1], sys.argv[2], sys.argv[3]
j = {t: json.load(open(f"{w}/{t}.json")) for t in ("c1", "c2", "n1", "n1o", "n2")}
def line(what, figure, target, met):
    print(f"{what:<58} {figure:<34} target {target:<14} {'met' if met else 'NOT met'}")
def test_steps(r): return r["steps"] + r["relax_steps"]
# Core time per bond-step of the 1-thread normal test phase (contacts, walls and recording included).
n1 = j["n1"]
ns = 1e9 * n1["test_seconds"] / (n1["bonds"] * test_steps(n1))
line(f"normal, 1 thread on vCPU {cpu}: core time per bond-step ({n1['particles']} particles)", f"{ns:.1f} ns", "<= 30 ns", ns <= 30)
n1o = j["n1o"]
print(f"normal, 1 thread on vCPU {other}: {1e9 * n1o['test_seconds'] / (n1o['bonds'] * test_steps(n1o)):.1f} ns per bond-step, for the record")
for f, c in (("bench.json", cpu), ("bench_other.json", other)):
    for x in json.load(open(f"{w}/{f}"))["benchmarks"]:  # inverted rate counters come out in seconds per item
        if "ns_per_bond_step" in x:
            v = 1e9 * x["ns_per_bond_step"]
            line(f"BM_DamagedSpecimenStep/1 on vCPU {c} (1,986 particles, CPU)", f"{v:.1f} ns per bond-step", "<= 30 ns", v <= 30)
        elif "ns_per_interaction_step" in x:
            print(f"{x['name']:<58} {1e9 * x['ns_per_interaction_step']:.1f} ns per interaction-step (wall), for the record")
for n, f in (("2,000", "yade2000.txt"), ("10,000", "yade10000.txt")):
    p = os.path.join(w, f)
    m = re.search(r"per step on the same packing: demcal (\S+) us, YADE (\S+) us, ratio (\S+)", open(p).read()) if os.path.exists(p) else None
    if m: line(f"yade_compare {n} particles, 1 thread (vCPU {cpu}), per step", f"ratio {m.group(3)} ({m.group(1)} vs {m.group(2)} us)", ">= 10", float(m.group(3)) >= 10)
    elif os.path.exists(p): line(f"yade_compare {n} particles", "no result (see the script's output)", ">= 10", False)
sc = j["n1"]["test_seconds"] / j["n2"]["test_seconds"]
line(f"second core, normal test phase (1 thread on vCPU {cpu} / 2)", f"{sc:.2f}x", ">= 1.8x", sc >= 1.8)
# With vCPUs of unequal speed the 2-thread rate can reach at most the sum of the two 1-thread rates:
# the speed-up on two equal cores is 2 r2 / (r0 + r1) (rates as 1 / test seconds).
so = j["n1o"]["test_seconds"] / j["n2"]["test_seconds"]
print(f"second core, normal: against 1 thread on vCPU {other} {so:.2f}x; on two equal cores 2 r2/(r{cpu} + r{other}) = "
      f"{2 / (1 / sc + 1 / so):.2f}x (ceiling here 1 + r{other}/r{cpu} = {1 + sc / so:.2f}x), for the record")
cc = j["c1"]["test_seconds"] / j["c2"]["test_seconds"]
line(f"second core, coarse test phase (1 thread on vCPU {cpu} / 2)", f"{cc:.2f}x", ">= 1.0x", cc >= 1.0)
for lvl, base in (("c2", 16500), ("n2", 9500)):
    g = j[lvl]["genesis_steps"]
    line(f"genesis steps, {j[lvl]['resolution']} (79351d1: {base})", f"{g} ({base / g:.2f}x fewer)", ">= 2x fewer", base / g >= 2)
for lvl, limit in (("c2", 5), ("n2", 60)):
    t = j[lvl]["wall_seconds"]
    line(f"{j[lvl]['resolution']} run, 2 threads, wall (genesis + test)", f"{t:.1f} s ({j[lvl]['genesis_seconds']:.1f} + {j[lvl]['test_seconds']:.1f})", f"< {limit} s", t < limit)
same = all(j[a]["peak_stress_mpa"] == j[b]["peak_stress_mpa"] for a, b in (("c1", "c2"), ("n1", "n2")))
line("1 vs 2 threads bit-identical peaks (coarse, normal)", f"{j['c1']['peak_stress_mpa']!r}, {j['n1']['peak_stress_mpa']!r}", "identical", same)
PY
