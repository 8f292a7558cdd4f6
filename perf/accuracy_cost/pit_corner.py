#!/usr/bin/python3
"""The pit's re-entrant corner against the elastic finite element at two resolutions (issue 17:
free faces and corners, where failure starts): the stress that excavation part 1 adds in the
soil near the corner where the left wall's inner face meets the pit bottom, (75, 67).

The wall above the bottom and the soil below it make a re-entrant corner of the ground (270
degrees of material around the point), where elasticity's stress is singular; at a fixed
distance s from it, the stress converges as the spacing falls. Compared, along the bisector
into the soil below the pit, (75 + s / sqrt 2, 67 - s / sqrt 2) for s = 0.5 ... 8 m:
- the increments of part 1 (after part 1 minus after the in-situ balance) of sigma_xx,
  sigma_yy and the in-plane shear tau = sqrt(((sxx - syy) / 2)^2 + sxy^2);
- SPH: the Shepard kernel average (h = 1.3 dx, the scene's) over the soil particles around the
  point of each particle's increment (particles matched by id), from an elastic variant of
  cases/pit_walls.toml (the soil's strength out of reach, `hourglass` on, E_R/E_F = 10), with
  both stages ended on time so that the soil has come to rest (the kinetic energy and the
  largest speed at each end are printed);
- FE: CalculiX (cases/reference/pit/run_reference.py's model) at 0.5 m and 0.25 m squares,
  the element-centre stresses interpolated bilinearly.

usage: pit_corner.py OUT [--spacings 0.5,0.25] [--binary build/release/apps/iksph] [--threads N]
Writes OUT/pit_corner.csv and OUT/pit_corner.png, runs what is not in OUT yet (the SPH run at
0.25 m is most of it: 22,234 steps of 208,000 particles; perf/RESULTS.md has the times).
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys

import numpy as np

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "apps", "iksph"))
sys.path.insert(0, os.path.join(ROOT, "cases", "reference", "pit"))
from iksph_results import read_frame  # noqa: E402

CORNER = np.array([75.0, 67.0])
DISTANCES = [0.5, 1.0, 2.0, 4.0, 8.0]
RATIO = 10.0
SMOOTHING = 1.3
BALANCE_TIME, PART_TIME = 3.27, 4.0  # s: the balance's 5000 steps at 0.5 m; part 1 to rest


def points():
    d = np.array([1.0, -1.0]) / math.sqrt(2)
    return np.array([CORNER + s * d for s in DISTANCES])


def increments(stress_before, stress_after):
    """(dsxx, dsyy, dtau) rows from (sxx, syy, sxy) arrays."""
    def tau(s):
        return np.hypot((s[:, 0] - s[:, 1]) / 2, s[:, 2])
    return np.stack([stress_after[:, 0] - stress_before[:, 0],
                     stress_after[:, 1] - stress_before[:, 1],
                     tau(stress_after) - tau(stress_before)], 1)


def fe_case(spacing):
    """The FE's increments at the points, at one mesh spacing."""
    import run_reference as fe
    fe.DX = spacing
    scene, centres, is_soil, parts, modes, stresses, strength, moves = fe.run_case(
        "pit_walls.toml", RATIO)
    nx, ny = round(fe.WIDTH / spacing), round(fe.HEIGHT / spacing)
    grid = lambda s: s[:, [0, 1, 3]].reshape(ny, nx, 3)  # noqa: E731  sxx, syy, sxy
    before, after = grid(stresses[0]), grid(stresses[1])
    rows = []
    for p in points():
        # Bilinear between the four element centres around the point (all soil elements here).
        fx, fy = p[0] / spacing - 0.5, p[1] / spacing - 0.5
        i, j = int(math.floor(fx)), int(math.floor(fy))
        tx, ty = fx - i, fy - j
        w = [((1 - tx) * (1 - ty), j, i), (tx * (1 - ty), j, i + 1), ((1 - tx) * ty, j + 1, i),
             (tx * ty, j + 1, i + 1)]
        b = sum(wk * before[jj, ii] for wk, jj, ii in w)
        a = sum(wk * after[jj, ii] for wk, jj, ii in w)
        rows.append(increments(b[None, :], a[None, :])[0])
    return np.array(rows)


def run_sph(binary, spacing, out, threads):
    if os.path.exists(os.path.join(out, "summary.json")):
        return
    stages = (f'stages=[{{name="in-situ balance", time={BALANCE_TIME}, damping=true}}, '
              f'{{name="excavate part 1", time={PART_TIME}, damping=true, excavate=["part1"]}}]')
    subprocess.run([binary, "run", os.path.join(ROOT, "cases", "pit_walls.toml"), "--quiet",
                    "--threads", str(threads),
                    "--no-figures", "--out", out, "--set", f"scene.spacing={spacing}",
                    "--set", f"walls.stiffness_ratio={RATIO}",
                    "--set", "materials.0.cohesion=1e12",
                    "--set", "materials.0.tensile_strength=1e12",
                    "--set", 'scene.effects=["gravity","viscosity","damping","failure",'
                             '"excavation","hourglass"]',
                    "--set", stages], check=True)


def stage_frames(run_dir):
    with open(os.path.join(run_dir, "frames.csv")) as f:
        rows = list(csv.DictReader(f))
    by_stage = {r["stage_end"]: r["file"] for r in rows}
    return by_stage["in-situ balance"], by_stage["excavate part 1"]


def sph_case(run_dir, spacing):
    """The SPH's increments at the points, and the rest at part 1's end."""
    balance, part1 = stage_frames(run_dir)
    p0, a0 = read_frame(run_dir, balance)
    p1, a1 = read_frame(run_dir, part1)
    start = {int(i): k for k, i in enumerate(a0["id"])}
    index = np.array([start[int(i)] for i in a1["id"]])
    soil = (a1["material"] == 0) & (a1["role"] == 0)
    plane = lambda s: s[:, [0, 1, 3]]  # noqa: E731  sxx, syy, sxy (Voigt xx yy zz xy yz zx)
    change = increments(plane(a0["stress"][index]), plane(a1["stress"]))
    h = SMOOTHING * spacing
    rows = []
    for p in points():
        r = np.linalg.norm(p1[:, :2] - p, axis=1) / h
        w = np.where(r < 1, 2 / 3 - r * r + r ** 3 / 2, np.where(r < 2, (2 - r) ** 3 / 6, 0))
        w = np.where(soil, w, 0)
        rows.append((w[:, None] * change).sum(0) / w.sum())
    speed = np.linalg.norm(a1["velocity"], axis=1).max()
    return np.array(rows), speed


def figure(results, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.3))
    labels = ["increment of sigma_xx (kPa)", "increment of sigma_yy (kPa)",
              "increment of in-plane shear tau (kPa)"]
    for k, ax in enumerate(axes):
        for name, values in results.items():
            style = "-o" if name.startswith("FE") else "--s"
            ax.plot(DISTANCES, values[:, k] / 1e3, style, label=name, ms=5)
        ax.set_xscale("log")
        ax.set_xticks(DISTANCES, [f"{s:g}" for s in DISTANCES])
        ax.set_xlabel("distance from the corner along the bisector (m)")
        ax.set_title(labels[k], fontsize=10)
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=8)
    fig.suptitle("pit_walls (elastic, E_R/E_F = 10): what part 1 adds below the left wall's "
                 "corner, (75, 67)", fontsize=11)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv):
    parser = argparse.ArgumentParser()
    parser.add_argument("out")
    parser.add_argument("--spacings", default="0.5,0.25")
    parser.add_argument("--binary", default=os.path.join(ROOT, "build", "release", "apps", "iksph"))
    parser.add_argument("--threads", default="auto")
    args = parser.parse_args(argv)
    spacings = [float(s) for s in args.spacings.split(",")]
    os.makedirs(args.out, exist_ok=True)
    results, speeds = {}, {}
    for spacing in spacings:
        cache = os.path.join(args.out, f"fe_{spacing:g}.npy")
        if not os.path.exists(cache):
            np.save(cache, fe_case(spacing))
        results[f"FE {spacing:g} m"] = np.load(cache)
    for spacing in spacings:
        run_dir = os.path.join(args.out, f"sph_{spacing:g}")
        run_sph(args.binary, spacing, run_dir, args.threads)
        results[f"SPH {spacing:g} m"], speeds[spacing] = sph_case(run_dir, spacing)
        with open(os.path.join(run_dir, "summary.json")) as f:
            summary = json.load(f)
        print(f"SPH dx = {spacing:g} m: {summary.get('steps')} steps, "
              f"{summary.get('wall_seconds', 0):.0f} s; largest speed at part 1's end "
              f"{speeds[spacing]:.2e} m/s")
    # Each point's error: the norm of the three increments' differences from the finer FE
    # over the norm of the FE's (a single component crosses zero along the line).
    fine = results[f"FE {min(spacings):g} m"]
    rows = []
    for name, values in results.items():
        for s, v, ref in zip(DISTANCES, values, fine):
            row = {"case": name, "distance_m": s}
            for k, key in enumerate(("dsxx", "dsyy", "dtau")):
                row[f"{key}_kPa"] = f"{v[k] / 1e3:.3f}"
            row["off_fine_fe"] = f"{np.linalg.norm(v - ref) / np.linalg.norm(ref):.3f}"
            rows.append(row)
            print(", ".join(f"{key} {value}" for key, value in row.items()))
    with open(os.path.join(args.out, "pit_corner.csv"), "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    figure(results, os.path.join(args.out, "pit_corner.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
