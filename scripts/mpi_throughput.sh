#!/usr/bin/env bash
# Task throughput of the MPI executor against the local one (issue 14, not a CI test): the same
# sweep (POINTS bond strengths x SEEDS packings of PARTICLES particles, packings cached beforehand,
# so every task is one UCS run) with `--executor local --threads W` and with
# `mpirun -n W+1 ... --executor mpi` (1 master + W workers), back to back, REPEAT times alternating.
# Prints tasks/s of each and the efficiency mpi/local per pair, then the median and the spread.
#
#   scripts/mpi_throughput.sh      env: DEMCAL, W (default 2), REPEAT (default 3), PARTICLES (default 400),
#                                       SEEDS (default 4), VALUES (default 20,30,40), OUT
set -euo pipefail
cd "$(dirname "$0")/.."
DEMCAL=${DEMCAL:-$PWD/build/cli/demcal}
W=${W:-2}
REPEAT=${REPEAT:-3}
PARTICLES=${PARTICLES:-400}
SEEDS=${SEEDS:-4}
VALUES=${VALUES:-20,30,40}
OUT=${OUT:-mpi_throughput}
MPIRUN=(mpirun --oversubscribe --mca btl self,vader,tcp --mca btl_tcp_if_include lo)
[ "$(id -u)" -eq 0 ] && MPIRUN+=(--allow-run-as-root)
mkdir -p "$OUT"
ntasks=$((SEEDS * $(echo "$VALUES" | tr ',' '\n' | wc -l)))
args=(sweep --mix "Crushed N" --seeds "$SEEDS" --size-mm 50 --particles "$PARTICLES" --param bond_strength_mpa
      --values "$VALUES" --cache-dir "$OUT/cache" --quiet --json)
echo "machine: $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg); $ntasks tasks of $PARTICLES particles"
"$DEMCAL" "${args[@]}" --out "$OUT/warm" --workers "$W" --threads 1 >/dev/null  # packings into the cache
effs=()
for i in $(seq 1 "$REPEAT"); do
  t0=$(date +%s.%N)
  "$DEMCAL" "${args[@]}" --out "$OUT/local$i" --workers "$W" --threads 1 >"$OUT/local$i.json"
  t1=$(date +%s.%N)
  "${MPIRUN[@]}" -n $((W + 1)) "$DEMCAL" "${args[@]}" --out "$OUT/mpi$i" --executor mpi >"$OUT/mpi$i.json"
  t2=$(date +%s.%N)
  cmp -s <(grep -v -e wall_seconds -e '"csv"' -e '"h5"' -e '"png"' "$OUT/local$i.json") \
         <(grep -v -e wall_seconds -e '"csv"' -e '"h5"' -e '"png"' "$OUT/mpi$i.json") || echo "  (results differ!)"
  tl=$(echo "$t1 - $t0" | bc); tm=$(echo "$t2 - $t1" | bc)
  eff=$(echo "scale=4; $tl / $tm" | bc)
  effs+=("$eff")
  printf 'pair %d: local %.1f s (%.3f tasks/s), mpi %.1f s (%.3f tasks/s), efficiency %.1f %%; load %s\n' "$i" \
    "$tl" "$(echo "$ntasks / $tl" | bc -l)" "$tm" "$(echo "$ntasks / $tm" | bc -l)" "$(echo "100 * $eff" | bc -l)" \
    "$(cut -d' ' -f1 /proc/loadavg)"
done
printf '%s\n' "${effs[@]}" | sort -n | awk '{a[NR]=$1} END {printf "efficiency median %.1f %%, min %.1f %%, max %.1f %% over %d pairs\n", 100*a[int((NR+1)/2)], 100*a[1], 100*a[NR], NR}'
