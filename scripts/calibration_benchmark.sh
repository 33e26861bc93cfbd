#!/usr/bin/env bash
# Calibration benchmark (issue 4; not a CI test): the seven-mix, five-seed warm calibration from the
# estimator, timed from an empty packing cache (every genesis included), then the cold-start
# comparison and the leave-one-out refit pass on the same packings. Prints evaluations, UCS runs and
# wall times; leaves the report (Markdown, CSV, PNG, Table 2 as our DEM sees it) in the output folder.
#
#   scripts/calibration_benchmark.sh [RESOLUTION] [COLD_STARTS]     (defaults: coarse 3)
#   env: DEMCAL=path/to/demcal (default build/cli/demcal), OUT=folder (default bench_calibration_<res>),
#        THREADS=workers (default: all cores), EXTRA="more savings flags", e.g. "--mix 'Crushed A'"
set -euo pipefail
cd "$(dirname "$0")/.."
RES=${1:-coarse}
COLD=${2:-3}
DEMCAL=${DEMCAL:-build/cli/demcal}
OUT=${OUT:-bench_calibration_$RES}
THREADS=${THREADS:-0}
EXTRA=${EXTRA:-}
[ -x "$DEMCAL" ] || { echo "no demcal binary at $DEMCAL (build first: scripts/build.sh)" >&2; exit 2; }
rm -rf "$OUT"
mkdir -p "$OUT"
echo "machine: $(nproc) cores, load average before: $(cut -d' ' -f1-3 /proc/loadavg)"

summary() {  # phase from a savings --json file
  jq -r --arg p "$2" '.[$p] as $s | "\($p): \($s.calibrations) calibrations, \($s.converged) converged, evaluations per mix mean \($s.evaluations_mean | .*100 | round / 100) max \($s.evaluations_max), UCS runs \($s.ucs_runs), wall \($s.wall_seconds | round) s"' "$1"
}

echo "== warm: seven mixes from the estimator, 5 seeds, $RES, empty cache"
start=$(date +%s.%N)
eval "\"$DEMCAL\" savings --resolution \"$RES\" --seeds 5 --cold-starts 0 --no-refit --workers $THREADS \
  --out \"$OUT/report\" --cache-dir \"$OUT/cache\" --json $EXTRA" >"$OUT/warm.json" 2>"$OUT/warm.log"
end=$(date +%s.%N)
cp "$OUT/report/report.md" "$OUT/warm_report.md"
summary "$OUT/warm.json" warm
jq -r '"packings generated \(.packings_generated) (\(.genesis_seconds | round) s of worker time), mean particles \(.mean_particles | round), re-packing at every run would have added \(.repack_seconds_saved | round) s of worker time"' "$OUT/warm.json"
jq -r '.mixes[] | "  \(.mix): \(.warm_evaluations) evaluations, sigma_pb \(.pb_strength_mpa*1000|round/1000) MPa -> \(.simulated_mpa*100|round/100) MPa (target \(.target_mpa)), start \(.warm_start_pb_strength_mpa*100|round/100) MPa"' "$OUT/warm.json"
echo "warm wall time (command): $(echo "$end - $start" | bc) s"

echo "== cold ($COLD random starts per mix) and the leave-one-out refit pass, same packings"
eval "\"$DEMCAL\" savings --resolution \"$RES\" --seeds 5 --cold-starts $COLD --workers $THREADS \
  --out \"$OUT/report\" --cache-dir \"$OUT/cache\" --json $EXTRA" >"$OUT/full.json" 2>"$OUT/full.log"
summary "$OUT/full.json" cold
summary "$OUT/full.json" refit
jq -r '.mixes[] | "  \(.mix): cold evaluations \([.cold[].evaluations] | map(tostring) | join(" ")), refit \(.refit_evaluations)"' "$OUT/full.json"
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "report: $OUT/report/report.md (warm only: $OUT/warm_report.md)"
