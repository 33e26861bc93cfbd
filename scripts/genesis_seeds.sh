#!/usr/bin/env bash
# Genesis at every level (issue 14): 50 mm cubes of 10,000 Gravel A particles for seeds 1..10 (seed 1
# stopped at step 79 of the radius expansion before the placement fix), then optionally the fine
# level. Each run is genesis plus a UCS stopped at 0.002 % strain (the genesis is what is checked);
# prints one line per seed and exits 1 if any genesis failed.
#
#   scripts/genesis_seeds.sh [FIRST_SEED] [LAST_SEED]      env: DEMCAL, THREADS (default 1), OUT
set -euo pipefail
cd "$(dirname "$0")/.."
DEMCAL=${DEMCAL:-build/cli/demcal}
FIRST=${1:-1}
LAST=${2:-10}
THREADS=${THREADS:-1}
OUT=${OUT:-genesis_seeds}
[ -x "$DEMCAL" ] || { echo "no demcal binary at $DEMCAL (build first: scripts/build.sh)" >&2; exit 2; }
mkdir -p "$OUT"
printf '[test]\nmax_strain = 0.00002\n' >"$OUT/short_ucs.toml"
failed=0
for seed in $(seq "$FIRST" "$LAST"); do
  start=$(date +%s.%N)
  if "$DEMCAL" simulate --config "$OUT/short_ucs.toml" --mix "Gravel A" --width-mm 50 --height-mm 50 \
      --target-particles 10000 --seed "$seed" --threads "$THREADS" --json >"$OUT/seed$seed.json" 2>"$OUT/seed$seed.log" ||
     grep -q '"particles"' "$OUT/seed$seed.json"; then
    end=$(date +%s.%N)
    particles=$(grep -o '"particles": *[0-9]*' "$OUT/seed$seed.json" | head -1 | grep -o '[0-9]*$')
    echo "seed $seed: genesis ok, $particles particles, $(echo "$end - $start" | bc) s (genesis + 0.002 % of UCS)"
  else
    failed=1
    echo "seed $seed: FAILED: $(grep -m1 'failed' "$OUT/seed$seed.log")"
  fi
done
exit $failed
