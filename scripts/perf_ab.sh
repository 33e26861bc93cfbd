#!/usr/bin/env bash
# Two demcal binaries, interleaved in one sitting (the VM's speed drifts between minutes, so before/after
# figures come from the same loop): coarse Gravel A three times at 1 and at 2 threads, then one normal run
# each at 2 threads. Every run: sigma_pb 24.5 MPa, seed 1, 150 mm cube, 0.5 /s, to 0.7 x peak post-peak.
# Usage: bash scripts/perf_ab.sh BEFORE_BINARY AFTER_BINARY        (NORMAL=0 skips the normal pair)
#   BEFORE_ARGS / AFTER_ARGS: extra simulate flags for one side, e.g.
#   AFTER_ARGS="--test-option time_step_safety=0.5" (the same binary at another setting also works)
# Prints: level threads label genesis_steps test_steps genesis_s test_s wall_s peak_mpa
set -euo pipefail
[ $# -eq 2 ] || { echo "usage: $0 BEFORE_BINARY AFTER_BINARY" >&2; exit 2; }
# libgomp's default spin count, set explicitly so that no run falls back to the passive wait policy
# that demcal chooses under load (cli/omp_wait.hpp; back-to-back runs raise the load).
export GOMP_SPINCOUNT=${GOMP_SPINCOUNT:-300000}
echo "start $(date -u +%FT%TZ), load $(cut -d' ' -f1-3 /proc/loadavg), $(nproc) cores"
row() {  # label binary resolution threads [extra flags]
  # shellcheck disable=SC2086  # the extra flags are meant to split
  "$2" simulate --mix "Gravel A" --pb-strength-mpa 24.5 --resolution "$3" --threads "$4" ${5:-} --quiet --json |
    python3 -c "import json,sys; d=json.load(sys.stdin); print('$3', 't$4', '$1', d['genesis_steps'], d['steps'], round(d['genesis_seconds'], 2), round(d['test_seconds'], 2), round(d['wall_seconds'], 2), repr(d['peak_stress_mpa']))"
}
for t in 1 2; do
  for _ in 1 2 3; do row before "$1" coarse "$t" "${BEFORE_ARGS:-}"; row after "$2" coarse "$t" "${AFTER_ARGS:-}"; done
done
if [ "${NORMAL:-1}" != 0 ]; then row before "$1" normal 2 "${BEFORE_ARGS:-}"; row after "$2" normal 2 "${AFTER_ARGS:-}"; fi
echo "end $(date -u +%FT%TZ), load $(cut -d' ' -f1-3 /proc/loadavg)"
