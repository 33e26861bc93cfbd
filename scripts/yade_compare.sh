#!/usr/bin/env bash
# Peer comparison: the same bonded cube in YADE (JCFpm) and in demcal, timed in one go.
# Usage: bash scripts/yade_compare.sh [PARTICLES=2000] [THREADS=1] [STEPS=3000]
# DEMCAL_SKIP_BUILD=1 uses the existing build/cli/demcal (no scripts/build.sh). PIN_CPU=K runs both
# codes on vCPU K (taskset): the two vCPUs of the project's VM ran the same step 27 % apart
# (18 December 2026), so unpinned 1-thread figures depend on where the scheduler put each process.
# demcal genesis makes the packing (50 mm cube, Gravel A grading scaled to the count); both codes bond it
# across the same gap, load it between frictionless platens at 0.5 /s with E = 30 GPa, and are timed
# over the same number of steps. Prints ns per interaction-step (interactions = bonds + contacts
# carrying force) for each and the ratio.
set -euo pipefail
cd "$(dirname "$0")/.."
n=${1:-2000}; threads=${2:-1}; steps=${3:-3000}
[ -n "${DEMCAL_SKIP_BUILD:-}" ] || bash scripts/build.sh >/dev/null
if ! command -v yade >/dev/null; then
  echo "installing yade (Debian package)"; SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get install -y -qq --no-install-recommends yade >/dev/null
fi
pin=(); [ -n "${PIN_CPU:-}" ] && pin=(taskset -c "$PIN_CPU")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"${pin[@]}" build/cli/demcal simulate --mix "Gravel A" --pb-strength-mpa 10 --width-mm 50 --height-mm 50 \
  --target-particles "$n" --threads "$threads" --quiet --packing-out "$work/packing.txt" --json > "$work/demcal.json"
# demcal: the step benchmark on exactly this packing is the loading phase of the run above.
read -r dem_n dem_bonds dem_steps dem_secs < <(python3 -c "
import json; j = json.load(open('$work/demcal.json'))
print(j['particles'], j['bonds'], j['steps'] + j['relax_steps'], j['test_seconds'])")
dem_ns=$(python3 -c "print(f'{1e9 * $dem_secs / ($dem_bonds * $dem_steps):.1f}')")
ythreads=""; [ "$threads" -gt 1 ] && ythreads="-j$threads"
yade_line=$("${pin[@]}" yade $ythreads -n -x scripts/yade/jcfpm_steps.py "$work/packing.txt" "$steps" 2>/dev/null | grep YADE_RESULT)
read -r _ y_n y_int y_steps y_secs y_ns <<< "$yade_line"
echo "particles ${dem_n}, threads ${threads}"
echo "demcal : ${dem_bonds} bonds, ${dem_steps} steps (relaxation + loading to 0.7 x post-peak), ${dem_secs} s -> ${dem_ns} ns per interaction-step"
echo "YADE   : ${y_int} interactions, ${y_steps} steps, ${y_secs} s -> ${y_ns} ns per interaction-step"
python3 -c "print(f'ratio YADE / demcal = {$y_ns / $dem_ns:.2f} per interaction-step (each code counts its own interactions: demcal its bonds, YADE every interaction in its list)')"
# Per step on the same packing: independent of how each code counts its interactions. demcal's time
# includes the specimen set-up (bond installation, time step) and the curve recording.
python3 -c "d = 1e6 * $dem_secs / $dem_steps; y = 1e6 * $y_secs / $y_steps; print(f'per step on the same packing: demcal {d:.0f} us, YADE {y:.0f} us, ratio {y / d:.2f}')"
