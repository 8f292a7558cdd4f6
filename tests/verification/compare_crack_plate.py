#!/usr/bin/python3
"""The SPH crack plate (cases/crack_plate.toml) against its CalculiX reference
(cases/reference/crack_plate): the principal stresses along the line through the crack tips and
along the crack's normal through its centre.

usage: compare_crack_plate.py RUN_DIR REFERENCE_DIR

SPH values are particle values, which are kernel averages over about h; so the FE field is
compared in its kernel-smoothed form (profile_*_h0.013.csv, h = 1.3 dx). The particles nearest
each line lie 0.0035 m either side of it (the crack is centred half a spacing off the lattice's
diagonal); each pair straddling the line is averaged, which is the value on the line to second
order. Tolerances, in units of the confining pressure P = 1 MPa:
- more than 0.1 m (7.7 h) from both tips: 0.06 P. SPH's error in a uniform confined block is
  0.5 %; here the stress-boundary layers drift a little (sigma_2 2.4 % beyond -P at the plate's
  far corners) and the crack's field still varies on the scale of h. Measured: 4.5 % at most.
- 0.02 to 0.1 m from a tip (1.5 to 7.7 h), and within 0.15 m on the normal: 0.25 P. The tip
  field is singular: across two smoothing lengths SPH's truncated supports at the crack faces
  and a smoothed continuum field differ. Measured: 18 % at most.
- The concentration itself: just beyond each tip (0.05 to 0.08 m from the centre) the SPH
  minimum principal stress reaches below -1.5 P (FE smoothed -1.89 P, raw FE -5 P at 1 mm), and
  on the normal next to the crack (|n| < 0.03 m) the relief of sigma_1 shows: above -0.25 P
  (FE smoothed -0.05 to -0.17 P).
"""
import csv
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "apps",
                                "iksph"))
from iksph_results import last_frame  # noqa: E402

PRESSURE = 1.0e6
CENTRE = np.array([0.505, 0.5])
LINES = {"tips": ("s", np.array([1.0, 1.0]) / np.sqrt(2)),
         "normal": ("n", np.array([-1.0, 1.0]) / np.sqrt(2))}


def principal(sxx, syy, sxy):
    mean = 0.5 * (sxx + syy)
    radius = np.sqrt((0.5 * (sxx - syy)) ** 2 + sxy ** 2)
    return mean + radius, mean - radius


def sph_profile(points, arrays, direction):
    """(distance along the line, sigma_1, sigma_2, sigma_zz) per lattice step along it."""
    normal = np.array([-direction[1], direction[0]])
    offset = points - CENTRE
    along, across = offset @ direction, offset @ normal
    plate = (arrays["role"] == 0) & (np.abs(across) < 0.006)
    stress = arrays["stress"][plate]  # Voigt xx yy zz xy yz zx
    s1, s2 = principal(stress[:, 0], stress[:, 1], stress[:, 3])
    bins = np.round(along[plate] / (0.01 / np.sqrt(2))).astype(int)
    rows = []
    for b in np.unique(bins):
        m = bins == b
        rows.append((along[plate][m].mean(), s1[m].mean(), s2[m].mean(), stress[m, 2].mean()))
    return np.array(rows)


def fe_profile(reference_dir, name, key):
    with open(f"{reference_dir}/profile_{name}_h0.013.csv") as f:
        rows = list(csv.DictReader(f))
    return np.array([[float(r[k]) for k in (key, "sigma_1", "sigma_2", "sigma_zz")] for r in rows])


def main(run_dir, reference_dir):
    points, arrays = last_frame(run_dir)
    points = points[:, :2]
    failures = []
    for name, (key, direction) in LINES.items():
        sph = sph_profile(points, arrays, direction)
        fe = fe_profile(reference_dir, name, key)
        at = np.abs(sph[:, 0])
        error = np.column_stack([np.abs(sph[:, c] - np.interp(sph[:, 0], fe[:, 0], fe[:, c]))
                                 for c in (1, 2, 3)]) / PRESSURE
        if name == "tips":
            far, near = at >= 0.15, (at >= 0.07) & (at < 0.15)
        else:
            far, near = at >= 0.15, (at >= 0.03) & (at < 0.15)
        for label, zone, tolerance in (("far", far, 0.06), ("near", near, 0.25)):
            worst = error[zone].max(axis=0)
            print(f"{name} {label}: max |SPH - FE| / P: sigma_1 {worst[0]:.3f}, "
                  f"sigma_2 {worst[1]:.3f}, sigma_zz {worst[2]:.3f} (tolerance {tolerance})")
            if worst.max() > tolerance:
                failures.append(f"{name} {label}: {worst.max():.3f} P > {tolerance} P")
        if name == "tips":
            for side in (-1, 1):
                ahead = (side * sph[:, 0] >= 0.05) & (side * sph[:, 0] <= 0.08)
                peak = sph[ahead, 2].min() / PRESSURE
                print(f"tip {'+' if side > 0 else '-'}: SPH min sigma_2 {peak:.3f} P")
                if peak > -1.5:
                    failures.append(f"no compressive concentration at tip {side}: {peak:.3f} P")
        else:
            beside = at < 0.03
            relief = sph[beside, 1].min() / PRESSURE
            print(f"normal |n| < 0.03: SPH min sigma_1 {relief:.3f} P")
            if relief < -0.25:
                failures.append(f"no relief of sigma_1 beside the crack: {relief:.3f} P")
    for f in failures:
        print("FAIL:", f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))
