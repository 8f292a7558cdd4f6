#!/usr/bin/python3
"""The pit's displacements against the elastic finite-element reference (issue 21's first
part): an SPH run of an elastic variant of the pit (the scene's soil, walls and schedule,
failure off) at the control points of cases/reference/pit/displacements.csv, stage by stage.

usage: pit_displacements.py RUN_DIR [--scene pit_walls.toml] [--ratio 10] [--csv OUT]

Both are taken as increments since the in-situ balance's end: the FE's geostatic start is its
equilibrium (the balance step moves it by 1e-8 m), the SPH's settles in its balance stage, and
the excavation's response is what is compared. Each control point is the SPH particle whose
start position is nearest it (the surface's top row lies 0.25 m below the FE's surface nodes,
a wall's inner row 0.25 m inside its face). Printed per stage: the pit bottom's heave at that
stage's level, the settlement 1, 5, 10 and 20 m behind each wall, the walls' tops' and toes'
deflections, and the wall's largest inner-face deflection; each with FE, SPH and their
difference over the FE value. The runs end their stages on the step count, so the SPH values
hold the dynamic part of the response that is still ringing (the kinetic energy and largest
speed at each stage's end are printed too).
"""
import argparse
import csv
import os
import sys

import numpy as np

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "apps", "iksph"))
from iksph_results import read_frame  # noqa: E402


def frames(run_dir):
    with open(os.path.join(run_dir, "frames.csv")) as f:
        return list(csv.DictReader(f))


def reference(scene, ratio):
    with open(os.path.join(ROOT, "cases", "reference", "pit", "displacements.csv")) as f:
        rows = [r for r in csv.DictReader(f) if r["scene"] == scene and
                (r["stiffness_ratio"] == "" or float(r["stiffness_ratio"]) == ratio)]
    if not rows:
        raise SystemExit(f"no reference rows for {scene} at stiffness ratio {ratio}")
    return rows


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("run_dir")
    parser.add_argument("--scene", default="pit_walls.toml")
    parser.add_argument("--ratio", type=float, default=10.0)
    parser.add_argument("--csv", default=None)
    args = parser.parse_args()
    fe = reference(args.scene, args.ratio)
    stages = [r["stage_end"] for r in frames(args.run_dir)][1:]
    files = {r["stage_end"]: r["file"] for r in frames(args.run_dir)}
    balance = stages[0]
    x_b, a_b = read_frame(args.run_dir, files[balance])
    x_b = x_b[:, :2]
    ids_b = a_b["id"]
    start = x_b - a_b["displacement"][:, :2]
    history = {}
    with open(os.path.join(args.run_dir, "history.csv")) as f:
        for r in csv.DictReader(f):
            history[r["stage"]] = r  # the last row of each stage
    out = []
    levels = sorted({float(r["point"].split()[-2]) for r in fe if r["point"].startswith("bottom")},
                    reverse=True)
    wall = a_b["material"] == 1  # the scenes' second material is the walls'
    for index, stage in enumerate(stages[1:]):
        _, a = read_frame(args.run_dir, files[stage])
        by_id = {i: k for k, i in enumerate(a["id"])}
        present = np.isin(ids_b, a["id"])
        profile = {}
        speed = np.linalg.norm(a["velocity"][:, :2], axis=1).max()
        print(f"\n{stage}: kinetic energy {float(history[stage]['kinetic_energy']):.3g} J/m, "
              f"largest speed {speed:.3g} m/s")
        print(f"{'point':34s} {'FE ux':>9s} {'FE uy':>9s} {'SPH ux':>9s} {'SPH uy':>9s}  (mm)")
        fe_balance = {r["point"]: r for r in fe if r["stage"] == balance}
        for r in (r for r in fe if r["stage"] == stage):
            if r["point"].startswith("bottom") and float(r["y"]) > levels[index]:
                continue  # excavated: ccx still prints the removed node's last value
            p = np.array([float(r["x"]), float(r["y"])])
            # The nearest particle still there at this stage; a wall's face, its own row.
            allowed = present & (wall if "wall face" in r["point"] else True)
            distance = np.where(allowed, np.linalg.norm(start - p, axis=1), np.inf)
            k = int(np.argmin(distance))
            here = by_id[ids_b[k]]
            sph = (a["displacement"][here, :2] - a_b["displacement"][k, :2]) * 1e3
            b = fe_balance[r["point"]]
            fev = np.array([float(r["ux"]) - float(b["ux"]), float(r["uy"]) - float(b["uy"])]) * 1e3
            if "wall face" in r["point"]:
                profile.setdefault(r["point"].split()[0], []).append((fev[0], sph[0]))
                if not r["point"].endswith((" 45.5 m", " 70 m")):
                    continue  # the faces' profiles are summarised below
            print(f"{r['point']:34s} {fev[0]:9.2f} {fev[1]:9.2f} {sph[0]:9.2f} {sph[1]:9.2f}")
            out.append({"stage": stage, "point": r["point"], "fe_ux_mm": round(fev[0], 3),
                        "fe_uy_mm": round(fev[1], 3), "sph_ux_mm": round(float(sph[0]), 3),
                        "sph_uy_mm": round(float(sph[1]), 3)})
        for side, pairs in profile.items():
            fe_ux, sph_ux = np.array(pairs).T
            worst = np.abs(fe_ux).max()
            print(f"{side} wall's face, toe to top: largest |ux| FE {worst:.2f} mm, SPH "
                  f"{np.abs(sph_ux).max():.2f} mm; RMS difference "
                  f"{np.sqrt(np.mean((sph_ux - fe_ux) ** 2)) / worst:.1%} of the FE's largest")
    if args.csv:
        with open(args.csv, "w", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=list(out[0]))
            writer.writeheader()
            writer.writerows(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
