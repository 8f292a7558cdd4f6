#!/usr/bin/python3
"""Finite-element reference for cases/plate_hole.toml (CalculiX + gmsh).

Plane strain, linear elastic 0.5 m x 0.5 m plate (E 10 GPa, nu 0.25) with a traction-free
circular hole of radius a = 0.1 m at its centre, under a uniaxial compression: a pressure
P = 1 MPa on the left and right edges (sigma_xx = -P far from the hole), top and bottom free.
For each mesh level it meshes plate_hole.geo with gmsh (6-node triangles, graded to the
hole), writes the CalculiX deck (CPE6, *DLOAD, two point supports that only remove the rigid
motions), runs ccx on one thread and reads the nodal stresses. Then it writes

  convergence.csv       per level: elements, sigma_tt at the hole's pole (0.25, 0.35) and on
                        the load's axis (0.35, 0.25), and the support reactions
  fe_at_particles_dx*.csv  the finest level's stress at the lattice points of the SPH plate
                        at dx = 0.01 and 0.005 m within 2a of the centre (the particles the
                        comparison reads), x y sxx syy szz sxy in Pa
  fe_at_rings_dx*.csv   the same at the particles of cases/plate_hole_rings.toml's rings

and checks the finest level far from the hole (sigma_xx = -P at the loaded edges' middles).
The infinite plate (Kirsch) has sigma_tt = -3P at the pole and +P on the axis; this finite
plate (width 5a) concentrates more; a 5 m plate (50 a) through the same pipeline gives Kirsch's
values within 3 % (checked here; the plate's finite width still adds some 1 %).

Run:  /usr/bin/python3 cases/reference/plate_hole/run_reference.py
Needs: gmsh, calculix-ccx (Debian), numpy, matplotlib.
"""

import csv
import subprocess
import importlib.util
import os
import sys
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
WORK = os.environ.get("PLATE_HOLE_WORK", os.path.join(tempfile.gettempdir(), "iksph_plate_hole"))
GEO = os.path.join(HERE, "plate_hole.geo")

# The crack plate's reader, deck writer and field (the same material and pressure).
_spec = importlib.util.spec_from_file_location(
    "crack_plate_reference", os.path.join(HERE, "..", "crack_plate", "run_reference.py"))
fe = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(fe)
assert fe.E == 1.0e10 and fe.NU == 0.25 and fe.P == 1.0e6

P = fe.P
CENTRE = np.array([0.25, 0.25])
RADIUS = 0.1
PLATE = 0.5
LEVELS = [("L1", 0.02, 0.002), ("L2", 0.01, 0.001), ("L3", 0.005, 0.0005),
          ("L4", 0.0025, 0.00025)]
SPACINGS = [0.01, 0.005]
POLE, AXIS = np.array([0.25, 0.35]), np.array([0.35, 0.25])


def solve(name, lc_far, lc_hole, half=PLATE / 2):
    msh = os.path.join(WORK, name + ".msh")
    subprocess_run(["gmsh", GEO, "-2", "-nt", "1", "-v", "2", "-o", msh,
                    "-setnumber", "lc_far", repr(lc_far), "-setnumber", "lc_hole", repr(lc_hole),
                    "-setnumber", "half", repr(half)])
    coords, tris, groups = fe.read_msh(msh)
    tris = fe.orient_ccw(coords, tris)
    loaded = groups[2] + groups[4]
    # (0, 0.25) fixed in x and y, (0.5, 0.25) in y: the two translations and the rotation.
    supports = [(groups[8][0][0], (1, 2)), (groups[9][0][0], (2,))]
    inp = os.path.join(WORK, name + ".inp")
    fe.write_inp(inp, coords, tris, loaded, supports, None)
    stem = fe.run_ccx(inp)
    stress = fe.read_frd_block(stem + ".frd", "STRESS", 6, coords.shape[0])[:, [0, 1, 2, 3]]
    reactions = fe.read_dat_sets(stem + ".dat").get("SUPPORTS", {})
    largest = max((abs(v) for row in reactions.values() for v in row), default=0.0)
    return fe.StressField(coords, tris, tris, stress), len(tris), largest


def subprocess_run(cmd):
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)


def edge_values(field):
    """sigma_tt on the hole's edge at the pole (sigma_xx there) and on the axis (sigma_yy)."""
    pole = field(POLE + np.array([0.0, 1e-9]))[0]
    axis = field(AXIS + np.array([1e-9, 0.0]))[0]
    return pole[0], axis[1]


def lattice_points(dx):
    n = int(round(PLATE / dx))
    c = (np.arange(n) + 0.5) * dx
    x, y = np.meshgrid(c, c, indexing="ij")
    xy = np.column_stack([x.ravel(), y.ravel()])
    r = np.hypot(*(xy - CENTRE).T)
    return xy[(r > RADIUS) & (r < 2 * RADIUS)]


def ring_points(dx):
    """The particles of cases/plate_hole_rings.toml's rings body within 2a (engine/sim/
    ring_fill.hpp's layout): rings r = a + (k + 1/2) dx, m = 4 round(2 pi r / 4 dx) on each
    at angles (i + 1/2) 2 pi / m. A rings body ending anywhere up to 2a lays a subset."""
    points = []
    for k in range(int(np.floor(RADIUS / dx + 0.5))):
        r = RADIUS + (k + 0.5) * dx
        m = 4 * max(1, int(np.floor(2 * np.pi * r / (4 * dx) + 0.5)))
        t = (np.arange(m) + 0.5) * 2 * np.pi / m
        points.append(CENTRE + r * np.column_stack([np.cos(t), np.sin(t)]))
    return np.concatenate(points)


def write_field(path, xy, s):
    assert np.isfinite(s).all()
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["x", "y", "sxx", "syy", "szz", "sxy"])
        for p, v in zip(xy, s):
            w.writerow([f"{p[0]:.6f}", f"{p[1]:.6f}"] + [f"{c:.6e}" for c in v])


def main():
    os.makedirs(WORK, exist_ok=True)
    rows, field = [], None
    for name, lc_far, lc_hole in LEVELS:
        field, elements, reaction = solve(name, lc_far, lc_hole)
        pole, axis = edge_values(field)
        rows.append(dict(level=name, lc_hole=lc_hole, elements=elements,
                         pole_sigma_tt_over_P=pole / P, axis_sigma_tt_over_P=axis / P,
                         largest_reaction_N=reaction))
        print(f"{name}: {elements} elements, sigma_tt pole {pole / P:+.4f} P, axis "
              f"{axis / P:+.4f} P, reactions {reaction:.2e} N")
    with open(os.path.join(HERE, "convergence.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    # The pipeline against Kirsch: a 5 m plate (50 a) at L3's hole mesh.
    big, elements, _ = solve("kirsch", 0.25, 0.0005, half=2.5)
    pole, axis = edge_values(big)
    print(f"5 m plate ({elements} elements): sigma_tt pole {pole / P:+.4f} P (Kirsch -3), "
          f"axis {axis / P:+.4f} P (Kirsch +1)")
    assert abs(pole / P + 3) < 0.03 and abs(axis / P - 1) < 0.03
    # The finest level far from the hole: the loaded edges' middles carry sigma_xx = -P.
    edge = field(np.array([[1e-6, 0.25], [PLATE - 1e-6, 0.25]]))
    assert np.allclose(edge[:, 0], -P, rtol=0.02), edge
    for dx in SPACINGS:
        for layout, points in (("particles", lattice_points), ("rings", ring_points)):
            xy = points(dx)
            write_field(os.path.join(HERE, f"fe_at_{layout}_dx{dx}.csv"), xy, field(xy))
    return 0


if __name__ == "__main__":
    sys.exit(main())
