#!/usr/bin/env bash
# Both strengths calibrated at once with the flat joint (issue 12 part 5, docs/validation/flat_joint.md):
# `demcal calibrate-properties --bond-model flat-joint` on the Table 2 mixes at coarse resolution, 2 seeds.
# Targets: UCS = fc (Gyurko & Nemes Table 2), direct tension = fc / 10 (TENSILE=fc10, the default) or the lab
# table's tensile_mpa (TENSILE=lab: Eurocode 2 fctm), E = Eurocode 2 Ecm and nu = 0.2 from
# datasets/lab_table2_ec2.csv (derived, not measured). Tolerances: strengths 5 %, E 5 %, nu 5 %.
# Flat-joint microstructure held fixed (Potyondy 2012 style, the set of scripts/flat_joint_coarse.sh):
# phi 35 deg, mu 0.7, 10 % slit contacts; the calibration moves E*, kn/ks, sigma_c and c.
#   warm: each mix starts from the previous mix's calibrated parameters, strengths scaled by the fc ratio and
#         E* by the E-target ratio (the first mix from ANCHOR, below);
#   cold: the command's own start (E* 30 GPa, kn/ks 2, sigma_c from the estimator at fc, c/sigma_c 0.85).
# Usage: bash scripts/flat_joint_table2.sh [build] [out] [warm|cold] "Mix 1,Mix 2,..."
# A finished mix (non-empty JSON) is kept, so the script resumes. All runs go through calib::Executor
# (2 workers x 1 thread); packings are cached in $out/cache and shared by warm and cold.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}; out=${2:-docs/validation/flat_joint/table2}; mode=${3:-warm}
mixes=${4:-Gravel A,Gravel C,Gravel N,Crushed A,Crushed C,Crushed N,Light N}
D="$PWD/$build/cli/demcal"
mkdir -p "$out"
FJ="--bond-model flat-joint --fj-friction-angle-deg 35 --fj-friction 0.7 --fj-bonded-fraction 0.9 --fj-slit-fraction 0.1"
# ANCHOR: start of the first warm mix = "sigma_c c_ratio E_bar kn/ks" (from the coarse Gravel A flat-joint
# run of scripts/flat_joint_coarse.sh, scaled to the first mix's targets; override with ANCHOR="...")
# The anchor applies the command's own prior elasticities (calib/src/properties.cpp: E ~ E*^1 (kn/ks)^-0.3,
# nu ~ (kn/ks)^0.6, sigma_t ~ sigma_c^1, UCS ~ sigma_c^0.5 c^0.5) to that measured point, i.e. the prior
# Newton step the command would take after evaluating it.
RUNS=${RUNS:-docs/validation/flat_joint/runs}
first=${mixes%%,*}
if [ -z "${ANCHOR:-}" ] && [ -s "$RUNS/gravel_a_fj_potyondy_uniaxial.json" ] && [ -s "$RUNS/gravel_a_fj_potyondy_tension.json" ]; then
  read -r afc aE <<< "$(awk -F, -v m="$first" '$1 == m {print $2, $6}' datasets/lab_table2_ec2.csv)"
  ANCHOR=$(python3 - "$RUNS" "$afc" "$aE" <<'PY'
import json, math, sys
runs, fc, E = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
u = json.load(open(f"{runs}/gravel_a_fj_potyondy_uniaxial.json")); t = json.load(open(f"{runs}/gravel_a_fj_potyondy_tension.json"))
sc0, c0, e0, k0 = 24.5, 122.5, 30.0, 2.0                        # the material of those runs
k = k0 * (0.2 / u["poisson_ratio"]) ** (1 / 0.6)
e = e0 * (E / u["young_modulus_gpa"]) * (k / k0) ** 0.3
sc = sc0 * (fc / 10) / t["tensile_strength_mpa"]
c = c0 * math.exp(2 * math.log(fc / u["peak_stress_mpa"]) - math.log(sc / sc0))
print(sc, c / sc, e, k)
PY
)
fi
ANCHOR=${ANCHOR:-"24.5 5 30 2"}
echo "anchor (first warm mix): sigma_c c/sigma_c E* kn/ks = $ANCHOR"
prev=""
IFS=',' read -ra list <<< "$mixes"
for mix in "${list[@]}"; do
  tag=$(echo "$mix" | tr 'A-Z ' 'a-z_')
  f="$out/${tag}_${mode}"
  read -r fc E fctm <<< "$(awk -F, -v m="$mix" '$1 == m {print $2, $6, $3}' datasets/lab_table2_ec2.csv)"
  [ -n "$fc" ] || { echo "no lab row for $mix" >&2; exit 2; }
  if [ "${TENSILE:-fc10}" = lab ]; then ten=$fctm; else ten=$(python3 -c "print(round($fc / 10, 4))"); fi
  start=""
  if [ "$mode" = warm ]; then
    if [ -z "$prev" ]; then
      read -r s r e k <<< "$ANCHOR"
    else
      read -r s r e k <<< "$(python3 - "$prev.json" "$fc" "$E" "$ten" "$prev_fc" "$prev_E" "$prev_ten" <<'PY'
import json, sys
# sigma_t ~ sigma_c and UCS ~ (sigma_c c)^0.5 (the command's prior): both targets' ratios to the previous mix
j = json.load(open(sys.argv[1])); fc, E, ten, pfc, pE, pten = map(float, sys.argv[2:])
s = j["tensile_strength_mpa"] * ten / pten
c = j["cohesion_mpa"] * (fc / pfc) ** 2 / (ten / pten)
print(s, c / s, j["modulus_gpa"] * E / pE, j["stiffness_ratio"])
PY
)"
    fi
    start="--start-pb-strength-mpa $s --start-cohesion-ratio $r --start-modulus-gpa $e --start-stiffness-ratio $k"
  fi
  if [ ! -s "$f.json" ]; then
    echo "$(date -u +%T) $mix $mode: UCS $fc MPa, tension $ten MPa, E $E GPa, nu 0.2; start: ${start:-command defaults}"
    nice -n 10 "$D" calibrate-properties --mix "$mix" $FJ $start --target-ucs-mpa "$fc" --target-tensile-mpa "$ten" \
      --target-e-gpa "$E" --target-poisson 0.2 --strength-tol 0.05 --e-tol 0.05 --poisson-tol 0.05 \
      --seeds 2 --workers 2 --threads 1 --max-evals 8 --resolution coarse --cache-dir "${CACHE:-$out/cache}" \
      --json > "$f.json.tmp" 2> "$f.log" || true
    [ -s "$f.json.tmp" ] && mv "$f.json.tmp" "$f.json"
  fi
  [ -s "$f.json" ] || { echo "$mix $mode: no result (see $f.log)"; continue; }
  python3 - "$f.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
print(f"  converged {j['converged']}, {j['total_evaluations']} evaluations ({', '.join(str(s['evaluations']) for s in j['stages'])} per stage), "
      f"{j['total_runs']} runs, {j['wall_seconds']:.0f} s; UCS {j['ucs_mpa']:.2f}, sigma_t {j['tensile_mpa']:.3f} MPa, "
      f"E {j['young_modulus_gpa']:.2f} GPa, nu {j['poisson_ratio']:.3f}; E* {j['modulus_gpa']:.2f} GPa, kn/ks {j['stiffness_ratio']:.3f}, "
      f"sigma_c {j['tensile_strength_mpa']:.3f}, c {j['cohesion_mpa']:.3f} MPa")
PY
  prev="$f"; prev_fc="$fc"; prev_E="$E"; prev_ten="$ten"
done
