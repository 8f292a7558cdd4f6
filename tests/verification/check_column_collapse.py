#!/usr/bin/python3
"""The collapse of a column of aluminium bars (cases/column_collapse.toml, mohr_coulomb,
phi = 19.8 deg, c = 0) against measured deposits.
usage: check_column_collapse.py RUN_DIR A DX [--toe]

References, with a = h0 / d0 (d0 = 0.2 m, the column against the wall on the left):
- a = 0.5, Bui, Fukagawa, Sako & Ohno (2008), Int. J. Numer. Anal. Meth. Geomech. 32:1537,
  the experiment's final surface, read off their figure as the KratosMultiphysics/Examples
  repository re-plots it (mpm/validation/granular_flow_2D/granular_flow_2D_results.png;
  0.05 m = 73.2 px, so about 1 mm per reading): y = 0.096 / 0.077 / 0.048 / 0.021 m at
  x = 0.04 / 0.10 / 0.20 / 0.30 m, the top at the wall untouched (0.100 m), and the deposit's
  centroid at 0.0344 m (0.689 of the column's 0.05 m: the potential energy released).
- a >= 0.65, Nguyen, Bui & Fukagawa, "Failure mechanism of true 2D granular flows"
  (arXiv:1512.05180), their fits to aluminium-bar collapses: h0 / h = 1.42 a^(2/3), and the
  run-out (d - d0) / d0 = 3.25 a^0.96 up to a = 1.5, 3.80 a^0.73 above.

Checks, with their tolerances:
- At rest: no soil particle faster than 1 % of sqrt(g h0), none through the floor or the wall
  (below y = 0 or left of x = 0 by more than dx / 2), and the mechanical energy (kinetic plus
  potential, history.csv) never above its start by more than 1e-6 of the energy released:
  the column starts unstressed, plasticity and viscosity only take energy out, and elastic
  strain energy, which history.csv does not count, is never negative (so kinetic plus
  potential may rise as the strain unloads, but not above the start).
- The final height at the wall (the highest particle within d0 / 4 of it, plus dx / 2):
  within 2 % of h0 at a = 0.5 (the experiment leaves the top as it was) and within 5 % of the
  fit at a >= 0.65 (the fit passes through data scattered by some +-5 %).
- a = 0.5: the surface (the top particle within dx / 2 of each x, plus dx / 2) within 7.5 mm
  of the experiment's at x = 0.04-0.30 m, 1.5 dx at the test's dx = 5 mm: a top particle's
  centre places the surface to within dx / 2, a staircase at the slope's angle adds up to
  dx / 2 more, and the reading 1 mm. Measured: at most 7.4 mm off at x = 0.10 m, 5.2 / 2.8 mm
  at dx = 2.5 / 1.67 mm. The centroid's height within 15 % of the experiment's (measured
  0.774 against 0.689 at dx = 5 mm; 0.738 and 0.719 at 2.5 and 1.67 mm): the thin tail of the
  deposit, one or two bars thick beyond x = 0.36 m, is the last to be resolved.
The run-out (where the deposit ends: the first empty dx-wide column from the wall out, so
that a few particles thrown ahead do not count) is printed, and with --toe (a = 0.5) checked
against the experiment's toe, 0.42-0.44 m as read off the figure: within that band widened by
the reading (1 mm) and dx / 2 each side. It is resolved only at fine spacings, because the
experiment's front is one to three bars (1-5 mm) thick: 0.33 / 0.36 / 0.38 / 0.398 / 0.422 /
0.436 m at dx = 5 / 2.5 / 1.67 / 1.25 / 0.83 / 0.625 mm (cases/README.md; still growing), so
the default test at 5 mm prints it and the long one (test_column_collapse_fine.sh, dx = 0.83
mm) checks it.
"""
import csv
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "apps",
                                "iksph"))
from iksph_results import last_frame, read_frame  # noqa: E402

D0 = 0.2
EXPERIMENT_SURFACE = [(0.04, 0.096), (0.10, 0.077), (0.20, 0.048), (0.30, 0.021)]
EXPERIMENT_CENTROID_RATIO = 0.0344 / 0.05
EXPERIMENT_TOE = (0.42, 0.44)  # m, a = 0.5
SURFACE_TOLERANCE = 0.0075  # m
READING = 0.001  # m: one reading off the experiment's figure


def surface_at(x, y, where, dx):
    near = np.abs(x - where) < dx / 2
    return y[near].max() + dx / 2 if near.any() else 0.0


def energy_excess(run_dir):
    """How far kinetic + potential energy (history.csv) rises above its start, and the
    energy the collapse released (the start minus the smallest total)."""
    with open(os.path.join(run_dir, "history.csv")) as f:
        total = [float(r["total_energy"]) for r in csv.DictReader(f)]
    return max(total) - total[0], total[0] - min(total)


def main(run_dir, a, dx, check_toe=False):
    h0 = a * D0
    start, start_arrays = read_frame(run_dir, "frames/frame_000000.vtu")
    points, arrays = last_frame(run_dir)
    soil = arrays["role"] == 0
    x, y = points[soil, 0], points[soil, 1]
    failures = []

    speed = np.linalg.norm(arrays["velocity"][soil], axis=1).max()
    if speed > 0.01 * math.sqrt(9.81 * h0):
        failures.append(f"still moving at {speed:.3g} m/s")
    if y.min() < -dx / 2 or x.min() < -dx / 2:
        failures.append(f"a particle went through the floor or the wall: x {x.min():.4f}, "
                        f"y {y.min():.4f} m")
    excess, released = energy_excess(run_dir)
    print(f"energy released {released:.3f} J/m, largest excess over the start {excess:.3g} J/m")
    if excess > 1e-6 * released:
        failures.append(f"the mechanical energy rose {excess:.3g} J/m above its start")

    height = y[x < D0 / 4].max() + dx / 2
    expected = 1.0 if a < 0.65 else 1.0 / (1.42 * a ** (2 / 3))
    bound = 0.02 if a < 0.65 else 0.05
    print(f"a = {a}: final height {height / h0:.3f} h0 (expected {expected:.3f} +- {bound:.0%})")
    if abs(height / h0 - expected) > bound * expected:
        failures.append(f"final height {height / h0:.3f} h0, expected {expected:.3f}")

    occupied = np.bincount(np.floor(np.maximum(x, 0) / dx).astype(int))
    reach = (int(np.argmax(occupied == 0)) if (occupied == 0).any() else len(occupied)) * dx
    fit = 3.25 * a ** 0.96 if a <= 1.5 else 3.80 * a ** 0.73
    print(f"run-out (d - d0) / d0 = {(reach - D0) / D0:.2f} (toe at {reach:.4f} m)"
          + ("" if check_toe else ", not checked") + (f"; their fit {fit:.2f}" if a >= 0.65 else ""))
    if check_toe:
        low, high = (EXPERIMENT_TOE[0] - READING - dx / 2, EXPERIMENT_TOE[1] + READING + dx / 2)
        if not low <= reach <= high:
            failures.append(f"toe at {reach:.4f} m, the experiment's {EXPERIMENT_TOE[0]}-"
                            f"{EXPERIMENT_TOE[1]} m (within {low:.4f}-{high:.4f})")

    if a == 0.5:
        for where, measured in EXPERIMENT_SURFACE:
            top = surface_at(x, y, where, dx)
            print(f"surface at x = {where:.2f} m: {top:.4f} m, experiment {measured:.3f} m")
            if abs(top - measured) > SURFACE_TOLERANCE:
                failures.append(f"surface at x = {where} m is {top:.4f} m, experiment {measured}")
        start_soil = start_arrays["role"] == 0
        ratio = y.mean() / start[start_soil, 1].mean()
        print(f"centroid height {ratio:.3f} of the column's, experiment "
              f"{EXPERIMENT_CENTROID_RATIO:.3f}")
        if abs(ratio - EXPERIMENT_CENTROID_RATIO) > 0.15 * EXPERIMENT_CENTROID_RATIO:
            failures.append(f"centroid ratio {ratio:.3f}, "
                            f"experiment {EXPERIMENT_CENTROID_RATIO:.3f}")

    for f in failures:
        print("FAIL:", f)
    return 1 if failures else 0


if __name__ == "__main__":
    if len(sys.argv) not in (4, 5) or (len(sys.argv) == 5 and sys.argv[4] != "--toe"):
        sys.exit(__doc__)
    if len(sys.argv) == 5 and float(sys.argv[2]) != 0.5:
        sys.exit("--toe: the experiment's toe is for a = 0.5")
    sys.exit(main(sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), len(sys.argv) == 5))
