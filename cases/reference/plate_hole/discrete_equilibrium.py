#!/usr/bin/python3
"""The SPH formulations' own static equilibrium around a hole, solved directly (issue #17).

Why the first row at the hole's edge reads 15 % low in `cases/plate_hole.toml` whatever the
resolution: is it the time stepping, the formulation at a free face, or the square lattice's
staircase of a curved face? This script takes the engine's equations, not its code: the
kernel (cubic spline, h = 1.3 dx), the moment matrix M_i = -sum_j V_j x_ij (x) g_ij, the
strain from the corrected gradient (L M^-1, small strain), plane-strain Hooke, and the pair
force sum_j V_i V_j (sigma_i M_i^-1 + sigma_j M_j^-1) g_ij (`paper`: M = I). It solves
force = 0 for the particles of an infinite plate with a hole (radius a, uniaxial sigma_xx),
with Kirsch's exact displacement held on a band at 4 a, by a sparse direct solve. No time
stepping, no damping, no stress particles.

Two particle layouts:
- `lattice`: the scene's square lattice, (k + 1/2) dx, the hole's centre on a lattice corner;
- `rings`: particles on rings r = a + (k + 1/2) dx, about dx apart along each ring, a multiple
  of four on each (symmetric about both axes), each of volume dx times its arc.

It prints, for the first four rows at the pole (sigma_xx, the compressive peak 3 sigma) and on
the load's axis (sigma_yy, -sigma), the solved stress over Kirsch's at the particle, and in
brackets the same from Kirsch's exact displacement put through the gradient (what the
discretisation of the strain alone costs).

usage: discrete_equilibrium.py [N ...]   (a = N dx; 10 and 20 by default; a minute or two each)
"""
import sys

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spl
from scipy.spatial import cKDTree

E, NU = 1e10, 0.25
SHEAR = E / (2 * (1 + NU))
LAME = E * NU / ((1 + NU) * (1 - 2 * NU))
KAPPA = 3 - 4 * NU  # plane strain
LOAD = -1e6  # sigma_xx at infinity, Pa
A = 0.1  # hole radius, m


def kirsch_displacement(x, y):
    """Kirsch's plane-strain displacement for sigma_xx = LOAD at infinity (Barber, Elasticity)."""
    r, t = np.hypot(x, y), np.arctan2(y, x)
    c2, s2 = np.cos(2 * t), np.sin(2 * t)
    ur = LOAD / (4 * SHEAR) * (r * ((KAPPA - 1) / 2 + c2) + A * A / r * (1 + (1 + KAPPA) * c2)
                               - A ** 4 / r ** 3 * c2)
    ut = -LOAD / (4 * SHEAR) * (r + A * A / r * (KAPPA - 1) + A ** 4 / r ** 3) * s2
    return ur * np.cos(t) - ut * np.sin(t), ur * np.sin(t) + ut * np.cos(t)


def hooke(exx, eyy, exy):
    tr = exx + eyy
    return LAME * tr + 2 * SHEAR * exx, LAME * tr + 2 * SHEAR * eyy, 2 * SHEAR * exy


def kirsch_stress(x, y, e=1e-7):
    """sigma_xx, sigma_yy, sigma_xy from the displacement by central differences."""
    ux1, uy1 = kirsch_displacement(x + e, y)
    ux0, uy0 = kirsch_displacement(x - e, y)
    ux3, uy3 = kirsch_displacement(x, y + e)
    ux2, uy2 = kirsch_displacement(x, y - e)
    return hooke((ux1 - ux0) / (2 * e), (uy3 - uy2) / (2 * e),
                 0.25 * ((ux3 - ux2) + (uy1 - uy0)) / e)


def particles(layout, dx, outer):
    if layout == "rings":
        x, y, v = [], [], []
        for k in range(int(round((outer - A) / dx))):
            r = A + (k + 0.5) * dx
            m = 4 * int(round(2 * np.pi * r / dx / 4))
            t = (np.arange(m) + 0.5) * 2 * np.pi / m
            x.append(r * np.cos(t)), y.append(r * np.sin(t)), v.append(np.full(m, dx * 2 * np.pi * r / m))
        x, y, v = map(np.concatenate, (x, y, v))
        return x, y, v, np.hypot(x, y) > outer - 3 * dx
    g = (np.arange(-int(round(outer / dx)), int(round(outer / dx))) + 0.5) * dx
    x, y = (c.ravel() for c in np.meshgrid(g, g, indexing="ij"))
    keep = np.hypot(x, y) > A
    x, y = x[keep], y[keep]
    return x, y, np.full(len(x), dx * dx), np.maximum(np.abs(x), np.abs(y)) > outer - 3 * dx


def kernel_gradient_factor(r, h):
    """(dW/dr) / r of the 2D cubic spline, support 2h."""
    q = r / h
    dwdq = np.where(q < 1, -3 * q + 2.25 * q * q, np.where(q < 2, -0.75 * (2 - q) ** 2, 0.0))
    return dwdq * 10 / (7 * np.pi * h * h) / (h * r)


def operators(x, y, v, h, corrected):
    """The sparse gradient B (u -> grad u, 4 per particle), stiffness D and force C (sigma ->
    force) of the formulation."""
    n = len(x)
    pairs = cKDTree(np.c_[x, y]).query_pairs(2 * h, output_type="ndarray")
    i, j = np.r_[pairs[:, 0], pairs[:, 1]], np.r_[pairs[:, 1], pairs[:, 0]]
    xij = np.c_[x[i] - x[j], y[i] - y[j]]
    g = kernel_gradient_factor(np.hypot(*xij.T), h)[:, None] * xij
    moment = np.zeros((n, 2, 2))
    np.add.at(moment, i, -v[j, None, None] * xij[:, :, None] * g[:, None, :])
    if not corrected:
        moment[:] = np.eye(2)
    inverse = np.linalg.inv(moment)
    g_grad = np.einsum("pcb,pc->pb", inverse[i], g)  # (M_i^-1)^T g_ij: L M^-1
    g_i = np.einsum("pcd,pd->pc", inverse[i], g)  # M_i^-1 g_ij
    g_j = np.einsum("pcd,pd->pc", inverse[j], g)  # M_j^-1 g_ij
    rows, cols, vals = [], [], []
    for a in range(2):
        for b in range(2):
            rows += [i * 4 + a * 2 + b] * 2
            cols += [j * 2 + a, i * 2 + a]
            vals += [v[j] * g_grad[:, b], -v[j] * g_grad[:, b]]
    grad = sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                         shape=(4 * n, 2 * n))
    d = np.zeros((4, 4))
    for a in range(2):
        for b in range(2):
            for c in range(2):
                for e in range(2):
                    d[a * 2 + b, c * 2 + e] = (LAME * (a == b) * (c == e)
                                               + SHEAR * ((a == c) * (b == e) + (a == e) * (b == c)))
    stiffness = sp.kron(sp.eye(n), sp.csr_matrix(d))
    rows, cols, vals = [], [], []
    for a in range(2):
        for c in range(2):
            rows += [i * 2 + a] * 2
            cols += [i * 4 + a * 2 + c, j * 4 + a * 2 + c]
            vals += [v[i] * v[j] * g_i[:, c], v[i] * v[j] * g_j[:, c]]
    force = sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                          shape=(2 * n, 4 * n))
    return grad, stiffness, force


def solve(layout, cells, corrected=True):
    dx = A / cells
    x, y, v, held = particles(layout, dx, 4 * A)
    grad, stiffness, force = operators(x, y, v, 1.3 * dx, corrected)
    k = (force @ stiffness @ grad).tocsr()
    exact = np.column_stack(kirsch_displacement(x, y)).ravel()  # ux0, uy0, ux1, ...
    free = np.repeat(~held, 2)
    u = exact.copy()
    u[free] = spl.spsolve(k[free][:, free].tocsc(), -k[free][:, ~free] @ exact[~free])
    solved = (stiffness @ grad @ u).reshape(-1, 4)
    sampled = (stiffness @ grad @ exact).reshape(-1, 4)
    cells_out = []
    for where, start, step, component in (("pole", (dx / 2, A + dx / 2), (0, dx), 0),
                                          ("axis", (A + dx / 2, dx / 2), (dx, 0), 3)):
        ratios = []
        for row in range(4):
            px, py = start[0] + row * step[0], start[1] + row * step[1]
            p = int(np.argmin(np.hypot(x - px, y - py)))
            reference = kirsch_stress(x[p], y[p])[0 if component == 0 else 1]
            ratios.append(f"{solved[p, component] / reference:.3f} "
                          f"({sampled[p, component] / reference:.3f})")
        cells_out.append(", ".join(ratios))
    return cells_out


def main():
    sizes = [int(s) for s in sys.argv[1:]] or [10, 20]
    print("| layout | formulation | a / dx | pole, rows 1-4: solved / Kirsch (exact u) "
          "| axis, rows 1-4 |")
    print("| --- | --- | --- | --- | --- |")
    for layout, corrected in (("lattice", False), ("lattice", True), ("rings", True)):
        for cells in sizes:
            pole, axis = solve(layout, cells, corrected)
            name = "corrected" if corrected else "paper"
            print(f"| {layout} | {name} | {cells} | {pole} | {axis} |", flush=True)


if __name__ == "__main__":
    main()
