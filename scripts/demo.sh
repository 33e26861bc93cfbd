#!/usr/bin/env bash
# The README's demo: installs what is missing, builds, then runs the main job on the bundled data
# (datasets/no_fines_concrete.csv, [GyurkoNemes2018] Tables 1-2). Outputs go to out/demo/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh >/dev/null
bin=build/cli/demcal
out=out/demo
mkdir -p "$out"
echo "== 1. Estimator: the paper's Table 3 beside our own Ceres fit, with diagnostics"
"$bin" estimator fit --save "$out/estimator_params.json"
echo
echo "== 2. DEM: uniaxial compression of a 150 mm Gravel A cube at the paper's bond strength (coarse)"
"$bin" simulate --mix "Gravel A" --pb-strength-mpa 24.5 --resolution coarse --h5 "$out/gravel_a.h5"
echo
if "$bin" calibrate --help >/dev/null 2>&1; then
  echo "== 3. Calibration: bond strength of Crushed A warm-started by the estimator (coarse, 2 packings)"
  # --restart: a history from the same inputs resumes; one from other inputs (an older demcal's
  # defaults) is discarded instead of stopping the demo
  "$bin" calibrate --mix "Crushed A" --start estimator --seeds 2 --resolution coarse --restart \
    --h5 "$out/crushed_a_calibration.h5"
  echo
fi
echo "== 4. Closing the loop: residual analysis of the estimator on Table 2"
"$bin" estimator discover --plot-dir "$out"
echo
echo "outputs in $out/"
