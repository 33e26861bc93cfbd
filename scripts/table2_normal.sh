#!/usr/bin/env bash
# Table 2 calibrated at normal resolution (issue 14): the seven mixes from the estimator, SEEDS
# packings each (>= 20,000 particles per 150 mm cube), then the estimator refitted on the result and
# `estimator discover` run on it. Not run in CI; about 3 h on a quiet 2-core machine with 2 seeds
# (docs/cluster.md, "Scaling estimate"). Resumable: run it again after an interruption.
#
#   scripts/table2_normal.sh                         # local executor, all cores
#   RANKS=33 scripts/table2_normal.sh                # mpirun -n 33 (1 master + 32 workers)
#   env: DEMCAL, SEEDS (default 2), RES (default normal), OUT (default table2_normal), RANKS (0: local)
# On Slurm use scripts/slurm_table2.sbatch (the same steps under srun).
set -euo pipefail
cd "$(dirname "$0")/.."
DEMCAL=${DEMCAL:-$PWD/build/cli/demcal}
SEEDS=${SEEDS:-2}
RES=${RES:-normal}
OUT=${OUT:-table2_$RES}
RANKS=${RANKS:-0}
[ -x "$DEMCAL" ] || { echo "no demcal binary at $DEMCAL (build first: scripts/build.sh)" >&2; exit 2; }
mkdir -p "$OUT"
launch=()
executor=(--executor local)
if [ "$RANKS" -gt 0 ]; then
  launch=(mpirun -n "$RANKS")
  [ "$(id -u)" -eq 0 ] && launch+=(--allow-run-as-root)
  [ "$RANKS" -gt "$(nproc)" ] && launch+=(--oversubscribe)
  executor=(--executor mpi)
fi
echo "Table 2 at $RES, $SEEDS seeds per mix, ${RANKS:-0} ranks; log: $OUT/savings.log"
"${launch[@]}" "$DEMCAL" savings --resolution "$RES" --seeds "$SEEDS" --cold-starts 0 --no-refit "${executor[@]}" \
  --out "$OUT/report" --cache-dir "$OUT/cache" --json >"$OUT/savings.json" 2>"$OUT/savings.log"
cp "$OUT/report/table2_dem.csv" "datasets/dem_table2_$RES.csv"
"$DEMCAL" estimator fit "datasets/dem_table2_$RES.csv" --save "$OUT/estimator_dem_$RES.json" --json >"$OUT/fit.json"
"$DEMCAL" estimator discover "datasets/dem_table2_$RES.csv" \
  --exclude paper_pb_strength_mpa,simulated_mpa,rel_error,converged,evaluations --json >"$OUT/discover.json"
echo "wrote datasets/dem_table2_$RES.csv; fit: $OUT/fit.json; discover: $OUT/discover.json"
