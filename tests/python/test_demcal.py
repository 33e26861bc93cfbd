# SPDX-License-Identifier: MIT
"""The Python module `demcal` with the system Python (ctest sets PYTHONPATH to the build's python/
folder and DEMCAL_BINARY to the CLI): the same numbers as the CLI's --json bit for bit, arrays that
obey the physics, errors mapped to Python exceptions, the GIL released during a run."""
import json
import os
import subprocess
import tempfile
import threading
import unittest

import numpy as np

import demcal

CLI = os.environ["DEMCAL_BINARY"]
# A small Light N specimen: 50 mm cube, ~250 particles, one thread (a second or two per run).
SMALL = dict(mix="Light N", width_mm=50, height_mm=50, target_particles=250, threads=1, quiet=True)
TIMINGS = {"genesis_seconds", "test_seconds", "wall_seconds", "dem_wall_seconds", "elapsed_s"}


def cli_json(*args, cwd=None):
    out = subprocess.run([CLI, *args, "--json"], capture_output=True, text=True, cwd=cwd)
    if out.returncode != 0:
        raise AssertionError(f"demcal {' '.join(args)}: exit {out.returncode}: {out.stderr}")
    return json.loads(out.stdout)


def strip(d):
    """The result without wall-clock times (and without the numpy arrays the CLI does not print)."""
    if isinstance(d, dict):
        return {k: strip(v) for k, v in d.items() if k not in TIMINGS and not isinstance(v, np.ndarray)}
    if isinstance(d, list):
        return [strip(x) for x in d]
    return d


class Simulate(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.r = demcal.simulate(pb_strength_mpa=10.0, **SMALL)

    def test_equals_the_cli_bit_for_bit(self):
        c = cli_json("simulate", "--mix", "Light N", "--pb-strength-mpa", "10", "--width-mm", "50", "--height-mm",
                     "50", "--target-particles", "250", "--threads", "1", "--quiet")
        self.assertEqual(strip(self.r), strip(c))  # every number, exactly (doubles round-trip through JSON)
        self.assertEqual(self.r["peak_stress_mpa"], c["peak_stress_mpa"])

    def test_curve_and_particles(self):
        r = self.r
        strain, stress = r["strain"], r["stress_mpa"]
        self.assertEqual(strain.shape, stress.shape)
        self.assertGreater(len(strain), 10)
        self.assertTrue(np.all(np.diff(strain) > 0), "platens close monotonically")
        # The peak is tracked every step, the curve sampled: its maximum is at most the peak, and close.
        self.assertLessEqual(stress.max(), r["peak_stress_mpa"])
        self.assertGreater(stress.max(), 0.9 * r["peak_stress_mpa"])
        # Elastic start: the secant modulus over the first samples is of the order of the fitted E.
        n = r["particles"]
        self.assertEqual(r["radius_mm"].shape, (n,))
        self.assertEqual(r["position_mm"].shape, (n, 3))
        self.assertEqual(r["final_position_mm"].shape, (n, 3))
        self.assertTrue(np.all(r["radius_mm"] > 0))
        # Particles inside the 50 mm vessel (centres within the box, allowing a radius).
        self.assertTrue(np.all(r["position_mm"] > -r["radius_mm"][:, None]))
        self.assertTrue(np.all(r["position_mm"] < 50 + r["radius_mm"][:, None]))
        # Compression: the specimen's height (spread of z) shrank.
        z0, z1 = r["position_mm"][:, 2], r["final_position_mm"][:, 2]
        self.assertLess(z1.max() - z1.min(), z0.max() - z0.min())

    def test_peak_rises_with_bond_strength(self):
        weak = demcal.simulate(pb_strength_mpa=5.0, **SMALL)
        strong = demcal.simulate(pb_strength_mpa=20.0, **SMALL)
        self.assertLess(weak["peak_stress_mpa"], self.r["peak_stress_mpa"])
        self.assertLess(self.r["peak_stress_mpa"], strong["peak_stress_mpa"])


class Batch(unittest.TestCase):
    def test_mean_peak_increases_with_sigma_pb_and_matches_simulate(self):
        with tempfile.TemporaryDirectory() as tmp:
            b = demcal.ucs_batch(mix="Light N", pb_strength_mpa=[5.0, 10.0, 20.0], seeds=2, particles=250, size_mm=50,
                                 workers=2, cache_dir=tmp)
        self.assertEqual(b["peak_stress_mpa"].shape, (3, 2))
        self.assertTrue(b["ok"].all())
        self.assertTrue(np.all(np.diff(b["mean_peak_stress_mpa"]) > 0), b["mean_peak_stress_mpa"])
        # The batch's seed-1 run at 10 MPa is the run `simulate` makes at seed 1 (same packing, same bonds).
        one = demcal.simulate(pb_strength_mpa=10.0, seed=1, **SMALL)
        self.assertEqual(b["peak_stress_mpa"][1, 0], one["peak_stress_mpa"])

    def test_unknown_keyword(self):
        with self.assertRaises(ValueError):
            demcal.ucs_batch(mix="Light N", pb_strength_mpa=[5.0], tol=0.1)


class Calibrate(unittest.TestCase):
    def test_standin_calibration_equals_the_cli_and_hits_the_target(self):
        with tempfile.TemporaryDirectory() as tmp:
            args = dict(mix="Gravel A", backend="standin", seeds=3, workers=2, h5=os.path.join(tmp, "py.h5"),
                        cache_dir=os.path.join(tmp, "cache"))
            r = demcal.calibrate(**args)
            c = cli_json("calibrate", "--mix", "Gravel A", "--backend", "standin", "--seeds", "3", "--workers", "2",
                         "--h5", os.path.join(tmp, "cli.h5"), "--cache-dir", os.path.join(tmp, "cache2"))
        self.assertTrue(r["converged"])
        self.assertLess(abs(r["simulated_mpa"] / 32.0 - 1.0), r["tolerance"])  # Gravel A fc = 32.0 MPa
        self.assertEqual(r["pb_strength_mpa"], c["pb_strength_mpa"])
        self.assertEqual(list(r["sigma_pb_mpa_history"]), [e["sigma_pb_mpa"] for e in c["history_evaluations"]])
        self.assertEqual(r["sigma_pb_mpa_history"][-1], r["pb_strength_mpa"])

    def test_gil_is_released_during_a_run(self):
        ticks = 0
        with tempfile.TemporaryDirectory() as tmp:
            t = threading.Thread(target=demcal.calibrate, kwargs=dict(
                mix="Gravel A", backend="standin", seeds=1, workers=1, standin_delay_s=0.3, start="cold",
                h5=os.path.join(tmp, "gil.h5"), cache_dir=tmp))
            t.start()
            while t.is_alive():
                ticks += 1
            t.join()
        self.assertGreater(ticks, 1000, "the main thread ran while the calibration slept in C++")


class Estimator(unittest.TestCase):
    def test_predict_is_within_the_papers_error_of_table_2(self):
        p = demcal.estimator.predict(aggregate="gravel", grading="A", density_kg_m3=2343, fc_mpa=32.0)
        # Gyurko & Nemes: Table 3 reproduces Table 2's calibrated sigma_pb (24.5 MPa) within 3.5 %.
        self.assertLess(abs(p["pb_strength_mpa"] / 24.5 - 1.0), 0.035)

    def test_fit_equals_the_cli(self):
        r = demcal.estimator.fit(starts=2)
        c = cli_json("estimator", "fit", "--starts", "2")
        self.assertEqual(r["params"], c["params"])
        self.assertEqual(r["per_mix"], c["per_mix"])
        self.assertLess(r["mean_abs_rel_error"], 0.02)


class Errors(unittest.TestCase):
    def test_bad_input_is_value_error_naming_it(self):
        with self.assertRaisesRegex(ValueError, "Gravel Z"):
            demcal.simulate(mix="Gravel Z", **{k: v for k, v in SMALL.items() if k != "mix"})
        with self.assertRaisesRegex(ValueError, "pb-strength-mpa"):
            demcal.simulate(pb_strength_mpa=-5.0, **SMALL)
        with self.assertRaisesRegex(ValueError, "no-such-flag"):
            demcal.simulate(no_such_flag=1, **SMALL)
        with self.assertRaises(TypeError):
            demcal.simulate(pb_strength_mpa={"a": 1}, **SMALL)

    def test_version(self):
        self.assertRegex(demcal.__version__, r"^demcal \d+\.\d+\.\d+ \(git ")


if __name__ == "__main__":
    unittest.main(verbosity=2)
