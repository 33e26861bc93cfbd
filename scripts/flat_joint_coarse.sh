#!/usr/bin/env bash
# Flat joint (Potyondy 2012) beside the parallel bond at coarse resolution (issue 12, docs/validation/flat_joint.md):
# UCS, direct tension, Brazilian with flat platens and with ISRM jaws (radius 1.5 R), one seed, 1 thread per run.
# Each run is one `demcal simulate`; a finished run (non-empty JSON) is kept, so the script resumes.
# Usage: bash scripts/flat_joint_coarse.sh [build] [out] [mix] [parallel runs]   (coarse: 5-60 s per run on a quiet core)
# RES=normal runs the same at normal resolution (20,000-particle cube, the disc at the same particle size);
# its files get the suffix _normal. MATERIALS and TESTS pick a subset.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}; out=${2:-docs/validation/flat_joint}; mix=${3:-Gravel A}; par=${4:-2}
D="$PWD/$build/cli/demcal"
mkdir -p "$out/runs"
tag=$(echo "$mix" | tr 'A-Z ' 'a-z_'); res=${RES:-coarse}
# Material sets. sigma 24.5 MPa is the parallel bond's coarse Gravel A calibration (UCS 34.7 MPa).
declare -A M
M[parallel]="--pb-strength-mpa 24.5"
# the flat joint with this code's defaults (c 0.85 sigma_c, phi 0, mu 0.5, all bonded; PFC 1 x 3 elements)
M[fj_default]="--bond-model flat-joint --pb-strength-mpa 24.5"
# Potyondy 2012 style: cohesion well above the tensile strength (c = 5 sigma_c), a bonded friction angle,
# mu 0.7 on broken elements, 10 % slit (unbonded, closed) contacts
M[fj_potyondy]="--bond-model flat-joint --fj-tensile-strength-mpa 24.5 --fj-cohesion-mpa 122.5 --fj-friction-angle-deg 35 --fj-friction 0.7 --fj-bonded-fraction 0.9 --fj-slit-fraction 0.1"
# the same with 20 % slit contacts (more tension-free interfaces: lowers sigma_t more than the UCS)
M[fj_potyondy_s20]="--bond-model flat-joint --fj-tensile-strength-mpa 24.5 --fj-cohesion-mpa 122.5 --fj-friction-angle-deg 35 --fj-friction 0.7 --fj-bonded-fraction 0.8 --fj-slit-fraction 0.2"
# the coarse Gravel A calibration of scripts/flat_joint_table2.sh (TENSILE=lab: UCS = fc 32 MPa, sigma_t = EC2
# fctm 2.50 MPa, E = Ecm 31.2 GPa, nu 0.2; docs/validation/flat_joint/table2_ec2/gravel_a_warm.json)
M[fj_table2]="--bond-model flat-joint --fj-tensile-strength-mpa 5.73363 --fj-cohesion-mpa 42.2535 --fj-modulus-gpa 52.8508 --fj-stiffness-ratio 2.47406 --fj-friction-angle-deg 35 --fj-friction 0.7 --fj-bonded-fraction 0.9 --fj-slit-fraction 0.1"
# the parallel bond's normal-resolution Gravel A calibration (docs/validation/table2_normal.md)
M[parallel_normal]="--pb-strength-mpa 39.1855"
declare -A T
T[uniaxial]="--test uniaxial"
T[tension]="--test tension"
T[brazilian]="--test brazilian --measure-spheres 5"
T[brazilian_jaws]="--test brazilian --jaw-radius-ratio 1.5 --measure-spheres 5"
jobs=()
for m in ${MATERIALS:-parallel fj_default fj_potyondy fj_potyondy_s20}; do
  for t in ${TESTS:-uniaxial tension brazilian brazilian_jaws}; do
    f="$out/runs/${tag}_${m}_${t}"; [ "$res" = coarse ] || f="${f}_$res"
    [ -s "$f.json" ] && continue
    jobs+=("nice -n 10 '$D' simulate --mix '$mix' ${M[$m]} ${T[$t]} --resolution $res --seed 1 --threads 1 --json --plot '$f.png' > '$f.json.tmp' 2> '$f.log' && mv '$f.json.tmp' '$f.json'; echo \"$m $t rc=\$? \$(date -u +%T)\"")
  done
done
printf '%s\n' "${jobs[@]}" | xargs -d '\n' -P "$par" -I{} bash -c {}
