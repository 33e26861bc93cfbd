#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Bond-strength calibration driven from Python the way GrainLearning does it: a model callback
evaluates a whole batch of parameter sets (here sigma_pb values) in one call, a Bayesian filter
weighs each set by how well its simulated strength matches the lab value, and the next batch is
drawn from the weighted samples with a narrower spread, until the posterior is tight.

The callback runs demcal.ucs_batch: one batch of UCS runs through demcal's executor (the GIL is
released while it runs). Run with the system Python and the build's module on the path:

    PYTHONPATH=build/python /usr/bin/python3 scripts/python/grainlearning_style.py \
        --mix "Gravel A" --particles 500 --size-mm 75 --seeds 2 --batch 4 --iterations 3

Without --target-mpa the target is the mix's fc from the table (--data FILE, default the bundled
Gyurko & Nemes Table 2). Small specimens are far from the 150 mm cube: use them to try the loop,
the resolution of the CLI's `calibrate` for numbers to keep.
"""
import argparse
import json
import math
import sys

import numpy as np

import demcal


def parse_args(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--mix", default="Gravel A")
    p.add_argument("--data", help="mix table CSV (default: the bundled table)")
    p.add_argument("--target-mpa", type=float, help="lab compressive strength (default: the mix's fc)")
    p.add_argument("--particles", type=float, default=500, help="particles per packing (default 500)")
    p.add_argument("--size-mm", type=float, default=75.0, help="cube edge [mm] (default 75)")
    p.add_argument("--seeds", type=int, default=2, help="packings per parameter set (default 2)")
    p.add_argument("--batch", type=int, default=4, help="parameter sets per iteration (default 4)")
    p.add_argument("--iterations", type=int, default=3, help="filter iterations (default 3)")
    p.add_argument("--sigma-rel", type=float, default=0.05, help="relative model+lab error of the likelihood")
    p.add_argument("--workers", type=int, default=0, help="runs at once (default all cores)")
    p.add_argument("--cache-dir", default=".demcal_cache")
    p.add_argument("--out", help="write the iterations as JSON to this file")
    return p.parse_args(argv)


def main(argv):
    a = parse_args(argv)
    common = dict(mix=a.mix, data=a.data, seeds=a.seeds, particles=a.particles, size_mm=a.size_mm,
                  workers=a.workers, cache_dir=a.cache_dir)

    # The lab value: the mix's fc, and the estimator's sigma_pb as the prior's centre (a GrainLearning
    # user would give a range by hand; the estimator gives a better one for free).
    mixes = {m["name"]: m for m in demcal.mix_table(a.data)}
    if a.mix not in mixes:
        raise SystemExit(f"--mix {a.mix!r}: not in the table; known: {', '.join(mixes)}")
    mix = mixes[a.mix]
    target = a.target_mpa if a.target_mpa is not None else mix["fc_mpa"]
    prior = demcal.estimator.predict(aggregate=mix["aggregate"], grading=mix["grading"],
                                     density_kg_m3=mix["density_kg_m3"], fc_mpa=target)["pb_strength_mpa"]

    def dem_model(params):
        """GrainLearning's model callback: params (n x 1, sigma_pb in MPa) -> observations (n x seeds, MPa)."""
        r = demcal.ucs_batch(pb_strength_mpa=params[:, 0], **common)
        return r["peak_stress_mpa"]

    rng = np.random.default_rng(1)
    log_centre, log_spread = math.log(prior), math.log(2.0)  # prior: within a factor 2 of the estimator
    history = []
    for it in range(1, a.iterations + 1):
        params = np.exp(log_centre + log_spread * rng.uniform(-1.0, 1.0, size=(a.batch, 1)))
        params = np.sort(params, axis=0)
        obs = dem_model(params)                      # one batch through the executor
        mean = np.nanmean(obs, axis=1)
        # Gaussian likelihood of the lab value given each parameter set's mean strength.
        log_w = -0.5 * ((mean - target) / (a.sigma_rel * target)) ** 2
        log_w[~np.isfinite(log_w)] = -np.inf
        w = np.exp(log_w - np.max(log_w))
        w /= w.sum()
        ess = 1.0 / np.sum(w ** 2) / a.batch         # effective sample size, as a fraction of the batch
        # Posterior in ln(sigma_pb): weighted mean and spread; the next batch is drawn around it.
        lp = np.log(params[:, 0])
        log_centre = float(np.sum(w * lp))
        log_spread = max(float(np.sqrt(np.sum(w * (lp - log_centre) ** 2))) * 2.0, 0.02)
        # Between the two bracketing sets the strength is nearly linear in sigma_pb: interpolate.
        estimate = math.exp(log_centre)
        order = np.argsort(mean)
        if mean[order[0]] <= target <= mean[order[-1]]:
            estimate = float(np.interp(target, mean[order], params[order, 0]))
            log_centre = math.log(estimate)
        history.append({"iteration": it, "pb_strength_mpa": params[:, 0].tolist(), "mean_peak_mpa": mean.tolist(),
                        "weights": w.tolist(), "ess_fraction": ess, "estimate_mpa": estimate})
        print(f"iteration {it}: sigma_pb " + ", ".join(f"{p:.2f}" for p in params[:, 0]) + " MPa -> mean peak "
              + ", ".join(f"{m:.2f}" for m in mean) + f" MPa (target {target:.2f}); ESS {ess:.2f}; "
              f"estimate {estimate:.3f} MPa, next spread x{math.exp(log_spread):.3f}", flush=True)
    result = {"mix": a.mix, "target_mpa": target, "prior_pb_strength_mpa": prior,
              "pb_strength_mpa": history[-1]["estimate_mpa"], "iterations": history}
    if a.out:
        with open(a.out, "w") as f:
            json.dump(result, f, indent=2)
    print(f"{a.mix}: sigma_pb = {result['pb_strength_mpa']:.3f} MPa for fc = {target:.2f} MPa "
          f"(estimator prior {prior:.3f} MPa)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
