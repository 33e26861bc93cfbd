#!/usr/bin/env python3
"""Summary of scripts/flat_joint_coarse.sh: one CSV row per run, and UCS / sigma_t per material and resolution.

Usage: python3 scripts/flat_joint_summary.py [runs folder] [out.csv]
"""
import csv, glob, json, os, sys

runs = sys.argv[1] if len(sys.argv) > 1 else "docs/validation/flat_joint/runs"
out = sys.argv[2] if len(sys.argv) > 2 else os.path.join(os.path.dirname(runs.rstrip("/")), "coarse_runs.csv")
tests = ["uniaxial", "tension", "brazilian_jaws", "brazilian"]
rows = []
for f in sorted(glob.glob(os.path.join(runs, "*.json"))):
    name = os.path.basename(f)[:-5]
    res = "coarse"
    for level in ("normal", "fine"):  # RES=normal runs of flat_joint_coarse.sh end in _normal
        if name.endswith("_" + level):
            name, res = name[: -len(level) - 1], level
    test = next(t for t in tests if name.endswith("_" + t))
    head = name[: -len(test) - 1] + ("" if res == "coarse" else " (" + res + ")")
    j = json.load(open(f))
    strength = j.get("peak_stress_mpa") if test == "uniaxial" else j.get("tensile_strength_mpa")
    rows.append({
        "run": head, "test": test, "resolution": res, "bond_model": j["bond_model"], "particles": j["particles"], "bonds": j["bonds"],
        "strength_mpa": round(strength, 4), "young_modulus_gpa": round(j["young_modulus_gpa"], 3) if "young_modulus_gpa" in j else "",
        "poisson_ratio": round(j["poisson_ratio"], 4) if "poisson_ratio" in j else "",
        "broken_tension": j["bonds_broken_tension"], "broken_shear": j["bonds_broken_shear"],
        "break_distance_r": round(j["break_distance_along_load"], 3) if "break_distance_along_load" in j else "",
        "steps": j["steps"], "threads": j.get("threads", 1), "wall_s": round(j.get("wall_seconds", float("nan")), 1) if "wall_seconds" in j else "",
        "seed": j.get("seed", 1),
    })
with open(out, "w", newline="") as fh:
    w = csv.DictWriter(fh, fieldnames=list(rows[0].keys()))
    w.writeheader()
    w.writerows(rows)
print(f"{len(rows)} runs -> {out}")
by = {}
for r in rows:
    by.setdefault(r["run"], {})[r["test"]] = r
for run, t in by.items():
    u, s = t.get("uniaxial"), t.get("tension")
    line = f"{run}: "
    if u: line += f"UCS {u['strength_mpa']:.2f} MPa (E {u['young_modulus_gpa']} GPa, nu {u['poisson_ratio']}); "
    if s: line += f"direct tension {s['strength_mpa']:.3f} MPa; "
    if u and s: line += f"UCS/sigma_t {u['strength_mpa'] / s['strength_mpa']:.2f}; "
    for b in ("brazilian", "brazilian_jaws"):
        if b in t:
            line += f"{b} {t[b]['strength_mpa']:.3f} MPa (break distance {t[b]['break_distance_r']} R"
            line += f", UCS/BTS {u['strength_mpa'] / t[b]['strength_mpa']:.1f})" if u else ")"
            line += "; "
    print(line)
