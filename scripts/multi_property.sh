#!/usr/bin/env bash
# Multi-property calibration on our own DEM (docs/validation.md "Multi-property calibration"):
#  1. the "truth": Gravel A at E_c = E_bar 30 GPa, kn/ks 2, sigma_c 20 MPa, c 25 MPa, coarse, seeds 1-3;
#     its mean E, nu, UCS and direct-tension strength are measured with `demcal simulate`;
#  2. `demcal calibrate-properties` from a start far from it (E_bar 20 GPa, kn/ks 1.4, sigma_c from the
#     estimator, c / sigma_c 0.85) must recover the truth from those four numbers;
#  3. a lab-like target set (E 30 GPa, nu 0.20, fc of the mix, tensile = fc / 10): the UCS / tensile
#     ratio of 10 is beyond the parallel-bond model (docs/validation.md, ratio ~3) -> reported as not reached.
# Usage: bash scripts/multi_property.sh [build] [out] [recover|lab|all]   (~15-30 min on 2 cores)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}; out=${2:-out/multi_property}; what=${3:-all}
[ -x "$build/cli/demcal" ] || bash scripts/build.sh >/dev/null
mkdir -p "$out"
D="$PWD/$build/cli/demcal"
if [ "$what" = all ] || [ "$what" = recover ]; then
  cat > "$out/truth.toml" <<T
mix = "Gravel A"
[bond]
tensile_strength_mpa = 20
cohesion_mpa = 25
T
  for s in 1 2 3; do
    for t in uniaxial tension; do
      [ -s "$out/truth_${t}_$s.json" ] || "$D" simulate --config "$out/truth.toml" --test $t --seed $s --threads 2 --quiet --json > "$out/truth_${t}_$s.json"
    done
  done
  read -r E NU UCS TEN < <(python3 - "$out" <<'PY'
import json, sys, statistics as st
o = sys.argv[1]
u = [json.load(open(f"{o}/truth_uniaxial_{s}.json")) for s in (1, 2, 3)]
t = [json.load(open(f"{o}/truth_tension_{s}.json")) for s in (1, 2, 3)]
print(st.mean(j["young_modulus_gpa"] for j in u), st.mean(j["poisson_ratio"] for j in u),
      st.mean(j["peak_stress_mpa"] for j in u), st.mean(j["tensile_strength_mpa"] for j in t))
PY
)
  echo "truth targets (mean of seeds 1-3): E $E GPa, nu $NU, UCS $UCS MPa, direct tension $TEN MPa"
  "$D" calibrate-properties --mix "Gravel A" --target-e-gpa "$E" --target-poisson "$NU" --target-ucs-mpa "$UCS" \
    --target-tensile-mpa "$TEN" --start-modulus-gpa 20 --start-stiffness-ratio 1.4 --seeds 3 --workers 2 \
    --cache-dir "$out/cache" --h5 "$out/recover.h5" --json > "$out/recover.json" 2> "$out/recover.log" || true
  python3 - "$out/recover.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
print(f"recovered (truth: E_bar 30 GPa, kn/ks 2, sigma_c 20 MPa, c 25 MPa): E_bar {j['modulus_gpa']:.2f} GPa, "
      f"kn/ks {j['stiffness_ratio']:.3f}, sigma_c {j['tensile_strength_mpa']:.3f} MPa, c {j['cohesion_mpa']:.3f} MPa; "
      f"converged {j['converged']}, {j['total_evaluations']} evaluations, {j['total_runs']} runs, {j['wall_seconds']:.0f} s")
for s in j["stages"]:
    print(f"  {s['name']}: {s['evaluations']} evaluations, {s['status']}, Jacobian {s['jacobian']}, cond {s['jacobian_condition']}")
for k, v in j["targets"].items():
    print(f"  {k}: target {v['target_si']:.6g}, simulated {v['simulated_si']:.6g}, error {100*v['rel_error']:+.2f} %")
PY
fi
if [ "$what" = all ] || [ "$what" = lab ]; then
  "$D" calibrate-properties --mix "Gravel A" --target-e-gpa 30 --target-poisson 0.2 --target-ucs-mpa 32 \
    --target-tensile-mpa 3.2 --seeds 3 --workers 2 --max-evals 8 --cache-dir "$out/cache" --h5 "$out/lab.h5" \
    --json > "$out/lab.json" 2> "$out/lab.log" || true
  python3 - "$out/lab.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
print(f"lab-like targets: converged {j['converged']}, E_bar {j['modulus_gpa']:.2f} GPa, kn/ks {j['stiffness_ratio']:.3f}, "
      f"sigma_c {j['tensile_strength_mpa']:.3f} MPa, c {j['cohesion_mpa']:.3f} MPa, {j['total_evaluations']} evaluations, {j['wall_seconds']:.0f} s")
for s in j["stages"]:
    print(f"  {s['name']}: {s['evaluations']} evaluations, {s['status']}")
for k, v in j["targets"].items():
    print(f"  {k}: target {v['target_si']:.6g}, simulated {v['simulated_si']}, error {v['rel_error']}")
PY
fi
