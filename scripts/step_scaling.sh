#!/usr/bin/env bash
# The step benchmark's core time per bond-step (BM_DamagedSpecimenStep/1, 1 thread) against the particle
# count, for one or more bench_step binaries interleaved in one sitting (this VM's speed drifts within
# minutes, so an A/B comes from the same loop). Not a test: run it on a quiet machine.
# Usage: bash scripts/step_scaling.sh [BENCH_STEP_BINARY ...]      (default: build/tests/bench_step)
#   COUNTS="2000 5000 10000 20000" (particles), ROUNDS=3, PIN_CPU=0 (every run on that vCPU)
# Prints per binary and count: particles, intact bonds, min and median ns per bond-step over ROUNDS x 2
# repetitions of 4,000 steps each (the minimum is the figure least touched by a neighbour's load).
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -gt 0 ] || set -- build/tests/bench_step
echo "commit $(git rev-parse --short HEAD)$(git diff --quiet || echo ' (modified)'), vCPU ${PIN_CPU:-0}, load $(cut -d' ' -f1-3 /proc/loadavg), $(date -u +%FT%TZ)"
COUNTS=${COUNTS:-2000 5000 10000 20000} ROUNDS=${ROUNDS:-3} PIN_CPU=${PIN_CPU:-0} python3 - "$@" <<'EOF'
import json, os, statistics, subprocess, sys
bins, cpu, rounds = sys.argv[1:], os.environ["PIN_CPU"], int(os.environ["ROUNDS"])
res = {}
for n in os.environ["COUNTS"].split():
    for _ in range(rounds):
        for b in bins:
            out = subprocess.run(["taskset", "-c", cpu, b, "--benchmark_filter=BM_DamagedSpecimenStep",
                                  "--benchmark_repetitions=2", "--benchmark_format=json"],
                                 env=dict(os.environ, DEMCAL_BENCH_PARTICLES=n), capture_output=True, text=True, check=True)
            for r in json.loads(out.stdout)["benchmarks"]:
                if r.get("run_type") == "iteration":
                    res.setdefault((b, n), []).append((r["ns_per_bond_step"] * 1e9, r["particles"], r["intact_bonds"]))
print(f"{'binary':40s} {'particles':>9s} {'bonds':>7s} {'min ns':>7s} {'median':>7s}  runs")
for (b, n), v in res.items():
    ns = [x[0] for x in v]
    print(f"{b:40s} {v[0][1]:9.0f} {v[0][2]:7.0f} {min(ns):7.2f} {statistics.median(ns):7.2f}  {' '.join(f'{x:.1f}' for x in ns)}")
EOF
