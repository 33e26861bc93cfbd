#!/usr/bin/env bash
# Regenerates the example pictures of docs/visualisation.md into docs/img/ (small, real DEM runs;
# a few minutes on 2 cores). The rendered broken specimen needs ParaView's pvbatch (or pvpython)
# (scripts/check_xdmf.py); it is skipped with a note when pvpython is missing.
# Usage: scripts/make_viz_examples.sh [build dir]
set -euo pipefail
cd "$(dirname "$0")/.."
demcal=${1:-build}/cli/demcal
img=docs/img
work=$(mktemp -d)
mkdir -p "$img"
q="--quiet --threads 1"
"$demcal" simulate --mix "Gravel A" --pb-strength-mpa 24.5 --resolution coarse $q --snapshots 10 \
  --h5 "$work/uniaxial.h5" --plot "$img/uniaxial_stress_strain.png" >/dev/null
"$demcal" simulate --mix "Light N" --pb-strength-mpa 10 --test bending3 --shape prism --width-mm 200 \
  --depth-mm 50 --height-mm 50 --target-particles 800 $q --plot "$img/bending_load_deflection.png" >/dev/null
"$demcal" simulate --mix "Light N" --pb-strength-mpa 10 --test brazilian --width-mm 50 --target-particles 400 \
  --strain-rate-per-s 1 $q --snapshots 5 --h5 "$work/brazilian.h5" --plot "$img/brazilian_stress_closure.png" >/dev/null
"$demcal" calibrate --mix "Light N" --particles 300 --size-mm 50 --seeds 3 --tol 0.05 --h5 "$work/cal.h5" \
  --cache-dir "$work/cache" --plot-dir "$work/cal" >/dev/null 2>&1 || true  # exit 3 (not converged) still plots
cp "$work/cal/convergence.png" "$img/calibration_convergence.png"
cp "$work/cal/curves.png" "$img/calibration_curves.png"
"$demcal" sensitivity --mix "Light N" --particles 300 --size-mm 50 --seeds 1 --pb-strength-mpa 10 \
  --params bond_strength_mpa,bond_modulus_gpa,contact_friction --out "$work/sens" --quiet >/dev/null
cp "$work/sens/sensitivity.png" "$img/sensitivity_tornado.png"
py=$(command -v pvpython || command -v pvbatch || true)
if [ -n "$py" ]; then
  "$py" scripts/check_xdmf.py "$work/brazilian.xdmf"
  "$py" scripts/check_xdmf.py "$work/uniaxial.xdmf" "$img/uniaxial_broken.png"  # needs an X display (Xvfb)
else
  echo "make_viz_examples: no pvpython/pvbatch; $img/uniaxial_broken.png not rendered" >&2
fi
echo "pictures in $img (runs in $work)"
