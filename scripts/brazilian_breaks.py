#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Where and when a Brazilian disc broke: from the HDF5 record of `demcal simulate --test brazilian --h5`
(/breaks, /curve, /particles), the breaks in windows of the loading time t / t_peak, each with its count,
the median distance from the centre along the load |x|/R (0: centre, 1: jaws), the median distance
across it |y|/R (small: one crack along the loaded diameter) and the share in the central half
(|x| < R/2). A split from the centre shows as breaks with small |y|/R whose |x|/R falls below 0.5 as
the peak nears; crushing at the jaws as |x|/R near 1 with no central share.

Usage: /usr/bin/python3 scripts/brazilian_breaks.py run.h5 [more.h5 ...]   (Debian python3-h5py, numpy)
"""
import sys

import h5py
import numpy as np

WINDOWS = [(0.0, 0.5), (0.5, 0.9), (0.9, 1.0), (1.0, 1.1), (1.1, np.inf)]

for path in sys.argv[1:]:
    with h5py.File(path, "r") as h:
        t = h["/breaks/time_s"][()]
        p = h["/breaks/position_m"][()]
        ct = h["/curve/time_s"][()]
        force = h["/curve/force_n"][()]
        pos = h["/particles/position_m"][()]
        width = float(h["/genesis"].attrs["width_m"])
    tp = ct[int(np.argmax(force))]
    # The disc's axis and radius as demcal takes them (the genesis cylinder: axis at x = y = D/2, R = D/2),
    # so the median over all breaks equals /summary break_distance_along_load.
    centre = np.array([0.5 * width, 0.5 * width, 0.0])
    radius = 0.5 * width
    x = np.abs(p[:, 0] - centre[0]) / radius
    y = np.abs(p[:, 1] - centre[1]) / radius
    print(f"{path}: {len(pos)} particles, {len(t)} breaks, {int((t <= tp).sum())} up to the peak "
          f"(t_peak {tp * 1e3:.2f} ms, peak force {force.max() / 1e3:.2f} kN); all breaks: median |x|/R "
          f"{np.median(x):.3f}, |y|/R {np.median(y):.3f}")
    print(f"  {'t / t_peak':<12} {'breaks':>7} {'median |x|/R':>13} {'median |y|/R':>13} {'share |x| < R/2':>16}")
    for lo, hi in WINDOWS:
        m = (t > lo * tp) & (t <= hi * tp)
        if m.any():
            label = f"{lo:.1f}-{hi:.1f}" if np.isfinite(hi) else f"> {lo:.1f}"
            print(f"  {label:<12} {int(m.sum()):>7} {np.median(x[m]):>13.3f} {np.median(y[m]):>13.3f} {np.mean(x[m] < 0.5):>16.2f}")
