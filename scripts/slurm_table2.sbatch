#!/usr/bin/env bash
# Table 2 at normal resolution on a Slurm cluster (docs/cluster.md): the seven mixes calibrated from
# the estimator with the MPI executor, 1 master rank + (ntasks - 1) workers, one DEM thread each.
# Submit from the repository root on a shared filesystem:
#
#   sbatch scripts/slurm_table2.sbatch                      # defaults below
#   sbatch --ntasks=33 --export=ALL,SEEDS=5,RES=normal scripts/slurm_table2.sbatch
#
# Every rank needs: the same demcal binary (built once on the shared filesystem, or installed on
# every node with the same libraries), the working directory, and the packing cache folder (CACHE),
# all on a filesystem every node mounts. Rank 0 writes the report and the histories; the workers
# only read and write packings in CACHE. Resubmitting the same job resumes: finished evaluations are
# replayed from the history files and finished packings come from the cache.
#SBATCH --job-name=demcal-table2
#SBATCH --ntasks=15
#SBATCH --cpus-per-task=1
#SBATCH --time=04:00:00
#SBATCH --output=demcal-table2-%j.log
set -euo pipefail
cd "${SLURM_SUBMIT_DIR:-$(dirname "$0")/..}"
DEMCAL=${DEMCAL:-build/cli/demcal}
RES=${RES:-normal}
SEEDS=${SEEDS:-2}
OUT=${OUT:-table2_$RES}
CACHE=${CACHE:-$OUT/cache}
# HDF5's file locks do not work on every network filesystem (NFS, Lustre without flock); demcal
# never has two writers of one file (packings are written to a temporary name and renamed).
export HDF5_USE_FILE_LOCKING=FALSE
export OMP_NUM_THREADS=1
mkdir -p "$OUT" "$CACHE"
# --cold-starts 0 --no-refit: only the warm calibrations Table 2 needs; the seven run at once and
# share the workers (each evaluation is SEEDS tasks).
LAUNCH=${LAUNCH:-srun --mpi=pmix}
$LAUNCH "$DEMCAL" savings --resolution "$RES" --seeds "$SEEDS" --cold-starts 0 --no-refit \
  --executor mpi --out "$OUT/report" --cache-dir "$CACHE" --json >"$OUT/savings.json"
cp "$OUT/report/table2_dem.csv" "$OUT/dem_table2_$RES.csv"
"$DEMCAL" estimator fit "$OUT/dem_table2_$RES.csv" --save "$OUT/estimator_dem_$RES.json" --json >"$OUT/fit.json"
"$DEMCAL" estimator discover "$OUT/dem_table2_$RES.csv" \
  --exclude paper_pb_strength_mpa,simulated_mpa,rel_error,converged,evaluations --json >"$OUT/discover.json"
echo "done: $OUT/dem_table2_$RES.csv, $OUT/fit.json, $OUT/discover.json"
