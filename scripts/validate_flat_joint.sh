#!/usr/bin/env bash
# Issue 16 part 4, the before/after through the tool: `demcal validate` of the seven Table 2 mixes at coarse
# resolution against datasets/lab_table2_ec2.csv (direct tension, splitting, flexural), once with the
# parallel bond calibrated to fc (datasets/dem_table2_coarse.csv: sigma_pb per mix) and once with the flat
# joint calibrated to fc, the lab tensile strength, E and nu (scripts/flat_joint_table2.sh with TENSILE=lab:
# sigma_c, c, E*, kn/ks per mix, written here to datasets/dem_table2_fj_coarse.csv as section.key columns).
# The flat joint's direct tension is its calibration target; splitting and flexural are predictions.
# Usage: bash scripts/validate_flat_joint.sh [build] [calibrations] [out]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}; cal=${2:-docs/validation/flat_joint/table2_ec2}; out=${3:-docs/validation/validate}
D="$PWD/$build/cli/demcal"
mkdir -p "$out"
csv=datasets/dem_table2_fj_coarse.csv
python3 - "$cal" "$csv" <<'PY'
import json, os, sys
cal, out = sys.argv[1], sys.argv[2]
mixes = ["Gravel C", "Gravel A", "Gravel N", "Light N", "Crushed C", "Crushed A", "Crushed N"]
rows = []
for m in mixes:
    f = os.path.join(cal, m.lower().replace(" ", "_") + "_warm.json")
    j = json.load(open(f))
    if not j["converged"]:
        print(f"warning: {m} did not converge ({f})", file=sys.stderr)
    e, k = j["modulus_gpa"], j["stiffness_ratio"]
    # calibrate-properties moves E_c = E_bar = E* and kn/ks of all three together, and the platen modulus
    # in proportion to E_c (defaults 30 GPa each: calib/src/properties.cpp, set_parameter)
    rows.append([m, j["tensile_strength_mpa"], j["cohesion_mpa"], e, e, e, e, k, k, k, j["ucs_mpa"], j["tensile_mpa"],
                 j["young_modulus_gpa"], j["poisson_ratio"], int(j["converged"]), j["total_evaluations"]])
with open(out, "w") as o:
    o.write("# Flat-joint calibrations of Gyurko & Nemes 2018 Table 2 at coarse resolution, 2 seeds (demcal calibrate-properties,\n"
            "# scripts/flat_joint_table2.sh TENSILE=lab): targets UCS = fc, direct tension = EC2 fctm, E = EC2 Ecm, nu = 0.2\n"
            "# (datasets/lab_table2_ec2.csv). pb_strength_mpa is the flat joint's sigma_c; the dotted columns are read by\n"
            "# `demcal validate --calibrated` as per-mix micro-parameters.\n")
    o.write("name,pb_strength_mpa,flat_joint.cohesion_mpa,flat_joint.effective_modulus_gpa,contact.effective_modulus_gpa,"
            "bond.effective_modulus_gpa,wall.modulus_gpa,flat_joint.stiffness_ratio,contact.stiffness_ratio,bond.stiffness_ratio,"
            "ucs_mpa,tensile_mpa,young_modulus_gpa,poisson_ratio,converged,evaluations\n")
    for r in rows:
        o.write(",".join([r[0]] + [f"{v:.6g}" if isinstance(v, float) else str(v) for v in r[1:]]) + "\n")
print(f"wrote {out}")
PY
props=tensile,splitting,flexural
run() {  # tag, extra flags
  local tag=$1; shift
  [ -s "$out/coarse_$tag.json" ] && { echo "kept $out/coarse_$tag.json"; return; }
  nice -n 10 "$D" validate datasets/lab_table2_ec2.csv "$@" --properties "$props" --resolution coarse --seeds 1 \
    --threads "${RUNS_AT_ONCE:-2}" --cache-dir "${CACHE:-$out/cache}" --json > "$out/coarse_$tag.json.tmp" 2> "$out/coarse_$tag.log"
  mv "$out/coarse_$tag.json.tmp" "$out/coarse_$tag.json"
}
run parallel_tension_splitting_flexural --calibrated datasets/dem_table2_coarse.csv
run flat_joint_tension_splitting_flexural --calibrated "$csv" --config "$out/flat_joint.toml"
python3 - "$out/coarse_parallel_tension_splitting_flexural.json" "$out/coarse_flat_joint_tension_splitting_flexural.json" \
  > "$out/flat_joint_before_after.md" <<'PY'
import json, sys
before, after = (json.load(open(p)) for p in sys.argv[1:])
def table(j):
    return {(c["property"], c["mix"]): c for c in j["comparisons"]}
tb, ta = table(before), table(after)
an = lambda j, p: next(a for a in j["analyses"] if a["property"] == p)
print("| property | mix | lab (EC2) MPa | parallel bond DEM MPa | ratio | flat joint DEM MPa | ratio |")
print("|---|---|---|---|---|---|---|")
for prop in ["tensile", "splitting", "flexural"]:
    for (p, m), c in tb.items():
        if p != prop: continue
        d = ta.get((p, m))
        print(f"| {p} | {m} | {c['lab']:.3f} | {c['dem']:.3f} | {c['ratio']:.2f} | "
              + (f"{d['dem']:.3f} | {d['ratio']:.2f} |" if d and d["runs"] else "failed | - |"))
print()
print("| property | model | mean abs error raw | one scale (factor) | LOO mean abs error, one scale | residual search |")
print("|---|---|---|---|---|---|")
for prop in ["tensile", "splitting", "flexural"]:
    for name, j in (("parallel bond", before), ("flat joint", after)):
        a = an(j, prop)
        print(f"| {prop} | {name} | {100 * a['raw']['mean_abs_rel_error']:.1f} % | {100 * a['scaled']['mean_abs_rel_error']:.1f} % "
              f"({a['scale']:.3f}) | {100 * a['scaled']['loo_mean_abs_rel_error']:.1f} % | {a['decision']} |")
PY
cat "$out/flat_joint_before_after.md"
