#!/usr/bin/python3
"""The SPH plate with a hole (cases/plate_hole.toml) against its CalculiX reference
(cases/reference/plate_hole): the hoop stress sigma_tt of the particles of the first row at the
hole's edge, where the stress concentrates (issue #17: free faces).

usage: compare_plate_hole.py RUN_DIR REFERENCE_DIR DX [--within FRACTION]

Each particle is compared with the finite-element stress at the point where it was laid (the
reference's fe_at_particles_dx*.csv for the lattice of cases/plate_hole.toml,
fe_at_rings_dx*.csv for the rings of cases/plate_hole_rings.toml; the displacements, some 1e-4
of the plate, are far below a spacing). Reported,
as fractions of the FE value there:
- pole: the mean of the four particles nearest the hole's poles (0.25, 0.25 +- a), where
  sigma_tt = sigma_xx is the compressive peak (FE -4.5 P there at dx 0.01, -4.8 P on the edge);
- axis: the same on the load's axis (0.25 +- a, 0.25), sigma_tt = sigma_yy, in tension;
- ring: the root mean square over the whole first row (r - a < dx) of the error in
  sigma_tt, over the largest |sigma_tt| of the FE there;
- rows 2-4 (`rows_2_to_4`, under `point`): the same at the pole and on the axis, one figure a
  row, as fractions of the FE magnitude, and their mean size: what lies behind the first row;
- the same three against the FE field as the particles would sample it (`smoothed`): the
  Shepard kernel average sum_j W_ij sigma_FE(x_j) / sum_j W_ij over the particles' points j
  in i's support (h = 1.3 dx). A particle next to a free face averages over a support that lies
  on one side: this is the value an exact field gives there, and the part of the error that
  the discretisation adds beyond it.
With --within F the script exits 1 unless the pole's and the axis' errors are below F.
"""
import argparse
import csv
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "apps",
                                "iksph"))
from iksph_results import last_frame  # noqa: E402

CENTRE = np.array([0.25, 0.25])
RADIUS = 0.1


def reference(reference_dir, dx):
    """The FE stress at every point the reference sampled for this dx: the lattice's
    (fe_at_particles_dx*.csv) and the rings' (fe_at_rings_dx*.csv)."""
    xy, s = [], []
    for layout in ("particles", "rings"):
        path = os.path.join(reference_dir, f"fe_at_{layout}_dx{dx}.csv")
        if not os.path.exists(path):
            continue
        with open(path) as f:
            rows = list(csv.DictReader(f))
        xy += [[float(r["x"]), float(r["y"])] for r in rows]
        s += [[float(r[k]) for k in ("sxx", "syy", "sxy")] for r in rows]
    return np.array(xy), np.array(s)


def nearest_points(points, at):
    """For each point of `at`, the distance to the nearest of `points` and its index (numpy
    alone: the CI machine has no scipy)."""
    distance, index = np.empty(len(at)), np.empty(len(at), dtype=int)
    for start in range(0, len(at), 1000):
        d2 = ((at[start:start + 1000, None, :] - points[None, :, :]) ** 2).sum(axis=2)
        index[start:start + 1000] = d2.argmin(axis=1)
        distance[start:start + 1000] = np.sqrt(d2.min(axis=1))
    return distance, index


def hoop(xy, s):
    theta = np.arctan2(xy[:, 1] - CENTRE[1], xy[:, 0] - CENTRE[0])
    c, n = np.cos(theta), np.sin(theta)
    return s[:, 0] * n * n + s[:, 1] * c * c - 2 * s[:, 2] * n * c


def kernel(r, h):
    q = r / h
    return np.where(q < 1, 2 / 3 - q * q + q ** 3 / 2, np.where(q < 2, (2 - q) ** 3 / 6, 0.0))


def shepard(xy, s, at, h):
    """sum_j W(x - x_j) s_j / sum_j W(x - x_j) at each point of `at`, over the points xy."""
    out = np.empty((len(at), s.shape[1]))
    for k, p in enumerate(at):
        w = kernel(np.hypot(*(xy - p).T), h)
        out[k] = w @ s / w.sum()
    return out


def edge_errors(at, first, sph_tt, fe_tt, dx):
    """The pole's and the axis' four particles and the ring's RMS (module docstring)."""
    out = {}
    for name, axis in (("pole", 1), ("axis", 0)):
        across = np.abs(at[:, 1 - axis] - CENTRE[1 - axis])
        nearest = first & (across < dx)
        if nearest.sum() != 4:
            print(f"expected 4 first-row particles at the {name}, found {nearest.sum()}",
                  file=sys.stderr)
            return None
        sph, fe = sph_tt[nearest].mean(), fe_tt[nearest].mean()
        out[name] = dict(sph_over_P=sph / 1e6, fe_over_P=fe / 1e6, error=(sph - fe) / abs(fe))
    peak = np.abs(fe_tt[first]).max()
    out["ring"] = dict(particles=int(first.sum()),
                       rms_error=float(np.sqrt(np.mean((sph_tt[first] - fe_tt[first]) ** 2)) / peak))
    return out


def rows_behind(at, r, sph_tt, fe_tt, dx):
    """Rows 2-4 at the pole and on the axis: each row's four particles' mean |sigma_tt| over
    the FE's, less 1 (positive: the particles read above the FE's magnitude), and the mean
    of their sizes. None where a row has not its four."""
    out = {}
    for name, axis in (("pole", 1), ("axis", 0)):
        across = np.abs(at[:, 1 - axis] - CENTRE[1 - axis])
        errors = []
        for row in (1, 2, 3):
            m = (np.abs(r - RADIUS - (row + 0.5) * dx) < 0.3 * dx) & (across < dx)
            if m.sum() != 4:
                return None
            errors.append(float(abs(sph_tt[m].mean()) / abs(fe_tt[m].mean()) - 1))
        out[name] = errors
    out["mean_size"] = float(np.mean(np.abs(out["pole"] + out["axis"])))
    return out


def compare(run_dir, reference_dir, dx):
    """{"point": ..., "smoothed": ...} as the module docstring says; None if the run's particles
    at the pole or the axis are not the four expected."""
    fe_xy, fe_s = reference(reference_dir, dx)
    points, arrays = last_frame(run_dir)
    plate = arrays["role"] == 0
    xy = points[plate, :2]
    stress = arrays["stress"][plate]  # Voigt xx yy zz xy yz zx
    sph_s = stress[:, [0, 1, 3]]
    # Each particle's sample point: the nearest to where it was laid (its position less its
    # displacement), within a twentieth of a spacing; the points are dx apart, or 0.007 dx
    # where a ring's and the lattice's meet near the axes, which the laid positions tell apart.
    # The seam's relaxed particles, which the reference does not sample, are not compared.
    laid = xy - arrays["displacement"][plate, :2]
    distance, nearest = nearest_points(fe_xy, laid)
    sph_k = np.flatnonzero(distance < 0.05 * dx)
    fe_k = nearest[sph_k]
    at = fe_xy[fe_k]
    sph_tt, fe_tt = hoop(at, sph_s[sph_k]), hoop(at, fe_s[fe_k])
    r = np.hypot(*(at - CENTRE).T)
    first = r - RADIUS < dx
    smoothed_tt = hoop(at, shepard(at, fe_s[fe_k], at, 1.3 * dx))
    out = {}
    for label, reference_tt in (("point", fe_tt), ("smoothed", smoothed_tt)):
        out[label] = edge_errors(at, first, sph_tt, reference_tt, dx)
        if out[label] is None:
            return None
    out["point"]["rows_2_to_4"] = rows_behind(at, r, sph_tt, fe_tt, dx)
    return out


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("run_dir")
    parser.add_argument("reference_dir")
    parser.add_argument("dx", type=float)
    parser.add_argument("--within", type=float, default=None)
    args = parser.parse_args()
    out = compare(args.run_dir, args.reference_dir, args.dx)
    if out is None:
        return 2
    print(json.dumps(out))
    if args.within is not None:
        worst = max(abs(out["point"]["pole"]["error"]), abs(out["point"]["axis"]["error"]))
        if worst >= args.within:
            print(f"edge error {worst:.3f} is not within {args.within}")
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
