#!/usr/bin/env bash
# Two demcal binaries, interleaved in one sitting (the VM's speed drifts between minutes, so before/after
# figures come from the same loop): coarse Gravel A three times at 1 and at 2 threads, then one normal run
# each at 2 threads. Every run: sigma_pb 24.5 MPa, seed 1, 150 mm cube, 0.5 /s, to 0.7 x peak post-peak.
# Usage: bash scripts/perf_ab.sh BEFORE_BINARY AFTER_BINARY        (NORMAL=0 skips the normal pair)
# Prints: level threads label genesis_steps genesis_s test_s wall_s peak_mpa
set -euo pipefail
[ $# -eq 2 ] || { echo "usage: $0 BEFORE_BINARY AFTER_BINARY" >&2; exit 2; }
echo "start $(date -u +%FT%TZ), load $(cut -d' ' -f1-3 /proc/loadavg), $(nproc) cores"
row() {  # label binary resolution threads
  "$2" simulate --mix "Gravel A" --pb-strength-mpa 24.5 --resolution "$3" --threads "$4" --quiet --json |
    python3 -c "import json,sys; d=json.load(sys.stdin); print('$3', 't$4', '$1', d['genesis_steps'], round(d['genesis_seconds'], 2), round(d['test_seconds'], 2), round(d['wall_seconds'], 2), repr(d['peak_stress_mpa']))"
}
for t in 1 2; do
  for _ in 1 2 3; do row before "$1" coarse "$t"; row after "$2" coarse "$t"; done
done
if [ "${NORMAL:-1}" != 0 ]; then row before "$1" normal 2; row after "$2" normal 2; fi
echo "end $(date -u +%FT%TZ), load $(cut -d' ' -f1-3 /proc/loadavg)"
