#!/usr/bin/python3
"""Finite-element reference for cases/crack_plate.toml (CalculiX + gmsh).

Plane strain, linear elastic 1 m x 1 m plate, 1 MPa pressure on all four edges,
a central traction-free straight slit of length 0.1 m at 45 degrees (no contact:
its faces may overlap).  For each mesh level this script

  1. meshes crack_plate.geo with gmsh (6-node triangles, graded to the tips),
  2. duplicates the interior crack nodes to open the slit,
  3. writes a CalculiX deck (CPE6, *DLOAD pressure, three point supports),
  4. runs ccx on one thread and reads its .frd (nodal stresses) and .dat
     (crack-face displacements, support reactions),
  5. samples the stress field along the crack's line and its normal, raw and
     smoothed with the SPH cubic-spline kernel (h = 0.013 m),

then writes the CSVs of the finest level, convergence.csv, an analytical check
against Westergaard's infinite-plate solution and a figure.

Run:  /usr/bin/python3 cases/reference/crack_plate/run_reference.py
Needs: gmsh, calculix-ccx (Debian), numpy, matplotlib.
"""

import csv
import math
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
# Meshes, decks and ccx output (some 150 MB) go outside the repository; set
# CRACK_PLATE_WORK to keep them elsewhere (the deck of level Ln is Ln.inp there).
WORK = os.environ.get("CRACK_PLATE_WORK",
                      os.path.join(tempfile.gettempdir(), "iksph_crack_plate"))
GEO = os.path.join(HERE, "crack_plate.geo")

# --- The problem (must match cases/crack_plate.toml) -------------------------
E = 1.0e10            # Pa
NU = 0.25
P = 1.0e6             # Pa, pressure on the four edges (compression)
CENTRE = np.array([0.505, 0.5])
T_DIR = np.array([1.0, 1.0]) / math.sqrt(2.0)    # along the crack (s)
N_DIR = np.array([-1.0, 1.0]) / math.sqrt(2.0)   # crack normal (n); +n = "upper" face
HALF = 0.05           # crack half-length a
H_SPH = 0.013         # SPH smoothing length (1.3 x spacing 0.01)

# --- Mesh levels: (name, lc_far, lc_tip, grade) -------------------------------
# Each level halves the far-field size, quarters the tip size and grades more
# gently, so the whole mesh, not only the tips, is refined.
LEVELS = [
    ("L1", 0.04, 2.0e-3, 0.30),
    ("L2", 0.02, 5.0e-4, 0.20),
    ("L3", 0.01, 1.25e-4, 0.14),
    ("L4", 0.005, 3.125e-5, 0.10),
]

# Validation mesh: the finest level's tip refinement in a 10 m plate.
VALIDATION = ("V10m", 0.5, 3.125e-5, 0.10)

# Fixed points for the convergence table: (profile, coordinate).
CHECK_POINTS = [("tips", 0.06), ("tips", 0.08), ("tips", 0.10), ("tips", 0.20),
                ("normal", 0.02), ("normal", 0.05), ("normal", 0.10)]

PROFILE_STEP = 0.0025
PROFILE_MAX = 0.7


# ============================================================================
# Mesh
# ============================================================================

def run_gmsh(name, lc_far, lc_tip, grade, plate=(0.0, 0.0, 1.0)):
    """Mesh the .geo at one level; return the path of the .msh (format 2.2).

    plate = (x0, y0, side); the default is the SPH model's plate."""
    msh = os.path.join(WORK, name + ".msh")
    values = dict(lc_far=lc_far, lc_tip=lc_tip, grade=grade,
                  plate_x0=plate[0], plate_y0=plate[1], plate_L=plate[2])
    cmd = ["gmsh", GEO, "-2", "-nt", "1", "-v", "2", "-o", msh]
    for key, value in values.items():
        cmd += ["-setnumber", key, repr(value)]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    return msh


def read_msh(path):
    """Parse an ASCII gmsh 2.2 file.

    Returns node coordinates (indexed by gmsh node id, row 0 unused), the
    6-node triangles (gmsh ids), and for each physical tag the list of
    lower-dimensional elements (node-id tuples) carrying it.
    """
    with open(path) as f:
        lines = f.read().split("\n")
    i = lines.index("$Nodes")
    n_nodes = int(lines[i + 1])
    ids = np.empty(n_nodes, dtype=int)
    xyz = np.empty((n_nodes, 2))
    for k in range(n_nodes):
        parts = lines[i + 2 + k].split()
        ids[k] = int(parts[0])
        xyz[k] = float(parts[1]), float(parts[2])
    coords = np.full((ids.max() + 1, 2), np.nan)
    coords[ids] = xyz

    i = lines.index("$Elements")
    tris, groups = [], {}
    for k in range(int(lines[i + 1])):
        parts = [int(v) for v in lines[i + 2 + k].split()]
        etype, ntags = parts[1], parts[2]
        phys, conn = parts[3], tuple(parts[3 + ntags:])
        if etype == 9:                      # 6-node triangle
            tris.append(conn)
        else:                               # 15 point, 8 three-node line
            groups.setdefault(phys, []).append(conn)
    return coords, np.array(tris, dtype=int), groups


def orient_ccw(coords, tris):
    """Make every triangle counter-clockwise (CalculiX needs positive Jacobians)."""
    p = coords[tris[:, :3]]
    area2 = ((p[:, 1, 0] - p[:, 0, 0]) * (p[:, 2, 1] - p[:, 0, 1])
             - (p[:, 2, 0] - p[:, 0, 0]) * (p[:, 1, 1] - p[:, 0, 1]))
    flip = area2 < 0
    # swap corners 2 and 3, and accordingly the mid-side nodes 4 (1-2) and 6 (3-1)
    tris[flip] = tris[flip][:, [0, 2, 1, 5, 4, 3]]
    return tris


def open_crack(coords, tris, crack_lines, tip_ids):
    """Duplicate the interior crack nodes so the slit has two free faces.

    Elements on the -n side of the crack get the copies; elements on the +n side
    keep the original nodes.  The tips are not duplicated (the slit closes there).
    Returns new coords, new triangles, and the (upper, lower) node-id pairs.
    """
    on_crack = sorted({n for line in crack_lines for n in line} - set(tip_ids))
    first_new = coords.shape[0]
    copy_of = {old: first_new + k for k, old in enumerate(on_crack)}
    coords = np.vstack([coords, coords[on_crack]])

    centroid = coords[tris[:, :3]].mean(axis=1)
    lower = (centroid - CENTRE) @ N_DIR < 0
    tris = tris.copy()
    for e in np.nonzero(lower)[0]:
        tris[e] = [copy_of.get(n, n) for n in tris[e]]
    pairs = np.array([(old, copy_of[old]) for old in on_crack], dtype=int)
    return coords, tris, pairs


# ============================================================================
# CalculiX deck
# ============================================================================

# Edge -> face label of a CPE6 element (Abaqus/CalculiX convention).
CPE6_FACES = {(0, 1): 1, (1, 2): 2, (2, 0): 3}


def pressure_faces(tris, edge_lines):
    """(element index, face label) of each boundary edge carrying the pressure."""
    where = {}
    for e, t in enumerate(tris):
        for (a, b), label in CPE6_FACES.items():
            where[frozenset((t[a], t[b]))] = (e, label)
    return [where[frozenset((line[0], line[1]))] for line in edge_lines]


def write_inp(path, coords, tris, edge_lines, supports, crack_pairs):
    """Write the CalculiX deck.  Node ids are the gmsh ids (+ copies after them)."""
    used = np.unique(tris)
    with open(path, "w") as f:
        f.write("** crack plate, plane strain, written by run_reference.py\n")
        f.write("*NODE, NSET=NALL\n")
        for n in used:
            f.write(f"{n}, {coords[n, 0]:.12g}, {coords[n, 1]:.12g}, 0\n")
        f.write("*ELEMENT, TYPE=CPE6, ELSET=PLATE\n")
        for e, t in enumerate(tris):
            f.write(f"{e + 1}, " + ", ".join(str(n) for n in t) + "\n")
        # Crack faces: +n side (original ids) and -n side (copies).
        for name, col in (("CRACKUP", 0), ("CRACKLO", 1)):
            if crack_pairs is not None:
                f.write(f"*NSET, NSET={name}\n")
                for k in range(0, len(crack_pairs), 8):
                    f.write(", ".join(str(n) for n in crack_pairs[k:k + 8, col]) + "\n")
        f.write("*NSET, NSET=SUPPORTS\n" + ", ".join(str(n) for n, _ in supports) + "\n")
        f.write("*MATERIAL, NAME=ROCK\n*ELASTIC\n" + f"{E:.6e}, {NU}\n")
        f.write("*SOLID SECTION, ELSET=PLATE, MATERIAL=ROCK\n1.0\n")
        # Minimal, statically determinate supports: the pressure is self-equilibrated,
        # so their reactions vanish and they impose no stress.
        f.write("*BOUNDARY\n")
        for n, dofs in supports:
            for d in dofs:
                f.write(f"{n}, {d}, {d}, 0.0\n")
        f.write("*STEP\n*STATIC\n*DLOAD\n")
        for e, label in pressure_faces(tris, edge_lines):
            f.write(f"{e + 1}, P{label}, {P:.6e}\n")
        f.write("*NODE FILE\nU\n*EL FILE\nS\n")
        f.write("*NODE PRINT, NSET=SUPPORTS, TOTALS=YES\nRF\n")
        if crack_pairs is not None:
            f.write("*NODE PRINT, NSET=CRACKUP\nU\n*NODE PRINT, NSET=CRACKLO\nU\n")
        f.write("*END STEP\n")


def run_ccx(inp):
    """Run ccx on one thread (the other core stays free); return the job stem."""
    stem = inp[:-4]
    env = dict(os.environ)
    for var in ("OMP_NUM_THREADS", "CCX_NPROC_STIFFNESS", "CCX_NPROC_EQUATION_SOLVER",
                "CCX_NPROC_RESULTS", "NUMBER_OF_CPUS"):
        env[var] = "1"
    with open(stem + ".log", "w") as log:
        subprocess.run(["ccx", "-i", os.path.basename(stem)], cwd=os.path.dirname(inp),
                       env=env, check=True, stdout=log, stderr=subprocess.STDOUT)
    return stem


# ============================================================================
# CalculiX results
# ============================================================================

def read_frd_block(path, name, ncomp, nmax):
    """Nodal values of one result block (e.g. 'STRESS') from an ASCII .frd.

    Data lines are ' -1', a 10-wide node id and 12-wide fields (fixed width:
    negative numbers touch each other, so no split()).
    """
    out = np.full((nmax, ncomp), np.nan)
    inside = False
    with open(path) as f:
        for line in f:
            if line.startswith(" -4"):
                inside = line.split()[1] == name
            elif inside and line.startswith(" -1"):
                node = int(line[3:13])
                out[node] = [float(line[13 + 12 * k:25 + 12 * k]) for k in range(ncomp)]
            elif inside and line.startswith(" -3"):
                inside = False
    return out


def read_dat_sets(path):
    """Tables of the .dat file by set name: {set: {node: [values...]}}."""
    tables, current = {}, None
    with open(path) as f:
        for line in f:
            words = line.split()
            if "for set" in line:
                current = tables.setdefault(words[words.index("set") + 1], {})
            elif current is not None and len(words) >= 2 and words[0].isdigit():
                current[int(words[0])] = [float(w) for w in words[1:]]
            elif "total force" in line:
                current = None
    return tables


# ============================================================================
# Sampling the FE stress field
# ============================================================================

class StressField:
    """The ccx nodal stresses, interpolated with the 6-node shape functions.

    Points are located on the *closed* mesh (copies mapped back to originals,
    a valid triangulation); the field is then evaluated with the *open* mesh's
    nodes, so each side of the slit sees its own face values.
    """

    def __init__(self, coords, tris_open, tris_closed, nodal):
        import matplotlib.tri as mtri
        self.coords = coords
        self.tris = tris_open
        self.nodal = nodal                      # (node, [sxx, syy, szz, sxy])
        corner = tris_closed[:, :3]
        used = np.unique(corner)
        compact = np.full(coords.shape[0], -1)
        compact[used] = np.arange(used.size)
        tri = mtri.Triangulation(coords[used, 0], coords[used, 1], compact[corner])
        self.finder = tri.get_trifinder()
        # Affine map (x, y, 1) -> area coordinates, per triangle.
        p = coords[corner]                       # (ne, 3, 2)
        m = np.concatenate([p.transpose(0, 2, 1), np.ones((len(p), 1, 3))], axis=1)
        self.inv = np.linalg.inv(m)              # (ne, 3, 3)

    def __call__(self, xy):
        """Stress [sxx, syy, szz, sxy] at points xy (n, 2); NaN outside the plate."""
        xy = np.atleast_2d(xy)
        e = self.finder(xy[:, 0], xy[:, 1])
        out = np.full((len(xy), 4), np.nan)
        ok = e >= 0
        e = e[ok]
        rhs = np.column_stack([xy[ok], np.ones(ok.sum())])
        L = np.einsum("nij,nj->ni", self.inv[e], rhs)
        l1, l2, l3 = L[:, 0], L[:, 1], L[:, 2]
        N = np.column_stack([l1 * (2 * l1 - 1), l2 * (2 * l2 - 1), l3 * (2 * l3 - 1),
                             4 * l1 * l2, 4 * l2 * l3, 4 * l3 * l1])
        out[ok] = np.einsum("nk,nkc->nc", N, self.nodal[self.tris[e]])
        return out


def principal(s):
    """Columns sigma_1, sigma_2 (in-plane principal) of [sxx, syy, szz, sxy] rows."""
    mean = 0.5 * (s[:, 0] + s[:, 1])
    rad = np.hypot(0.5 * (s[:, 0] - s[:, 1]), s[:, 3])
    return mean + rad, mean - rad


def kernel(r, h):
    """2D cubic spline W(r, h), support 2h."""
    q = r / h
    w = np.where(q < 1, 1 - 1.5 * q**2 + 0.75 * q**3,
                 np.where(q < 2, 0.25 * (2 - q)**3, 0.0))
    return 10.0 / (7.0 * math.pi * h * h) * w


def sub_rule(m):
    """Quadrature on the reference triangle cut into m x m sub-triangles, each
    with the 3-point degree-2 rule.  Returns area coordinates (k, 3) and weights
    (k,) summing to 1."""
    pts, wts = [], []
    base = np.array([[2 / 3, 1 / 6, 1 / 6], [1 / 6, 2 / 3, 1 / 6], [1 / 6, 1 / 6, 2 / 3]])
    for i in range(m):
        for j in range(m - i):
            # corners of the two sub-triangles of cell (i, j), in (xi, eta)
            tri_up = [(i, j), (i + 1, j), (i, j + 1)]
            tri_dn = [(i + 1, j), (i + 1, j + 1), (i, j + 1)] if i + j < m - 1 else None
            for corners in (tri_up, tri_dn):
                if corners is None:
                    continue
                c = np.array(corners, dtype=float) / m        # (3, 2) in (xi, eta)
                xe = base @ c
                pts.append(np.column_stack([1 - xe[:, 0] - xe[:, 1], xe[:, 0], xe[:, 1]]))
                wts.append(np.full(3, 1.0 / (3 * m * m)))
    return np.vstack(pts), np.concatenate(wts)


class KernelSmoother:
    """Shepard-normalised SPH-kernel average of the FE stress field.

    Quadrature over the elements themselves: each element is cut into sub-
    triangles no larger than h / refine, each with a 3-point rule, so the tiny
    tip elements (where the field is singular) are integrated by their own
    points rather than hit or missed by a grid.  Only elements within reach of
    the two profile lines are used.  The quadrature covers the plate only, so
    dividing by the kernel mass it sees renormalises near the edges (no mirror).
    """

    def __init__(self, field, h=H_SPH, refine=8):
        self.h = h
        coords, tris, nodal = field.coords, field.tris, field.nodal
        p = coords[tris[:, :3]]
        edge = np.max([np.hypot(*(p[:, a] - p[:, b]).T) for a, b in ((0, 1), (1, 2), (2, 0))],
                      axis=0)
        rel = p.mean(axis=1) - CENTRE
        near = np.minimum(np.abs(rel @ N_DIR), np.abs(rel @ T_DIR)) < 2 * h + edge
        area = 0.5 * np.abs((p[:, 1, 0] - p[:, 0, 0]) * (p[:, 2, 1] - p[:, 0, 1])
                            - (p[:, 2, 0] - p[:, 0, 0]) * (p[:, 1, 1] - p[:, 0, 1]))
        m = np.maximum(1, np.ceil(edge * refine / h)).astype(int)
        xy, w, val = [], [], []
        for mm in np.unique(m[near]):
            idx = np.nonzero(near & (m == mm))[0]
            L, wt = sub_rule(mm)
            l1, l2, l3 = L.T
            N = np.column_stack([l1 * (2 * l1 - 1), l2 * (2 * l2 - 1), l3 * (2 * l3 - 1),
                                 4 * l1 * l2, 4 * l2 * l3, 4 * l3 * l1])
            xy.append(np.einsum("kc,ecd->ekd", L, p[idx]).reshape(-1, 2))
            w.append((area[idx, None] * wt[None, :]).ravel())
            val.append(np.einsum("kn,enc->ekc", N, nodal[tris[idx]]).reshape(-1, 4))
        self.xy, self.w, self.val = np.vstack(xy), np.concatenate(w), np.vstack(val)
        # Buckets of side 2h: a point's support lies in its bucket and the 8 around it.
        self.key = np.floor(self.xy / (2 * h)).astype(int)
        order = np.lexsort((self.key[:, 1], self.key[:, 0]))
        self.xy, self.w, self.val, self.key = (a[order] for a in (self.xy, self.w, self.val,
                                                                   self.key))
        uniq, first, count = np.unique(self.key, axis=0, return_index=True, return_counts=True)
        self.bucket = {tuple(k): (f, f + c) for k, f, c in zip(uniq, first, count)}

    def __call__(self, points):
        out = np.empty((len(points), 4))
        for i, pt in enumerate(np.atleast_2d(points)):
            kx, ky = np.floor(pt / (2 * self.h)).astype(int)
            idx = np.concatenate([np.arange(*self.bucket[(kx + dx, ky + dy)])
                                  for dx in (-1, 0, 1) for dy in (-1, 0, 1)
                                  if (kx + dx, ky + dy) in self.bucket])
            wk = self.w[idx] * kernel(np.hypot(*(self.xy[idx] - pt).T), self.h)
            out[i] = wk @ self.val[idx] / wk.sum()
        return out


def profile_points(direction, skip_inside=None):
    """Points CENTRE + t*direction, t on the 0.0025 grid in [-0.7, 0.7], inside the plate."""
    t = np.round(np.arange(-PROFILE_MAX, PROFILE_MAX + 1e-12, PROFILE_STEP), 10) + 0.0
    xy = CENTRE + np.outer(t, direction)
    inside = np.all((xy >= 0) & (xy <= 1), axis=1)
    if skip_inside is not None:
        inside &= np.abs(t) > skip_inside + 1e-12
    return t[inside], xy[inside]


def raw_on_normal(field, xy, t):
    """Raw field on the normal line; at the crack itself (n = 0) the mean of both faces."""
    s = field(xy)
    for k in np.nonzero(np.abs(t) < 1e-12)[0]:
        s[k] = 0.5 * (field(xy[k] + 1e-7 * N_DIR)[0] + field(xy[k] - 1e-7 * N_DIR)[0])
    return s


def write_profile(path, label, t, xy, s):
    s1, s2 = principal(s)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow([label, "x", "y", "sigma_1", "sigma_2", "sigma_zz", "sxx", "syy", "sxy"])
        for k in range(len(t)):
            w.writerow([f"{t[k]:.4f}", f"{xy[k, 0]:.6f}", f"{xy[k, 1]:.6f}"]
                       + [f"{v:.6e}" for v in (s1[k], s2[k], s[k, 2], s[k, 0], s[k, 1], s[k, 3])])


# ============================================================================
# Analytical reference: Westergaard, infinite plate, equal biaxial -P
# ============================================================================

def westergaard(xy):
    """Stress [sxx, syy, szz, sxy] of a traction-free crack of half-length HALF in
    an infinite plate under sigma = -P I (plane strain).  With equal biaxial load
    Westergaard's function Z = sigma z / sqrt(z^2 - a^2) gives the full field:
    s_tt = Re Z - n Im Z', s_nn = Re Z + n Im Z', s_tn = -n Re Z'  (crack frame).
    """
    rel = np.atleast_2d(xy) - CENTRE
    z = rel @ T_DIR + 1j * (rel @ N_DIR)
    root = np.sqrt(z - HALF) * np.sqrt(z + HALF)     # branch cut on the crack
    sig = -P
    Z = sig * z / root
    dZ = -sig * HALF**2 / root**3
    n = z.imag
    stt, snn, stn = Z.real - n * dZ.imag, Z.real + n * dZ.imag, -n * dZ.real
    R = np.column_stack([T_DIR, N_DIR])               # local -> global
    out = np.empty((len(z), 4))
    for k in range(len(z)):
        g = R @ np.array([[stt[k], stn[k]], [stn[k], snn[k]]]) @ R.T
        out[k] = g[0, 0], g[1, 1], NU * (g[0, 0] + g[1, 1]), g[0, 1]
    return out


def k_from_cod(coords, pairs, disp_up, disp_lo):
    """K_I at each tip from the crack-opening displacement, extrapolated to r = 0.

    Plane strain near-tip opening: du_n = 8 (1 - nu^2) / E * K * sqrt(r / 2 pi).
    K(r) from each face node pair is fitted by a parabola on 1 mm < r < 10 mm
    (the slit's own curvature makes K(r) vary by 2.5 % over that range).
    """
    s = (coords[pairs[:, 0]] - CENTRE) @ T_DIR
    cod = np.array([(np.array(disp_up[u][:2]) - np.array(disp_lo[l][:2])) @ N_DIR
                    for u, l in pairs])
    result = {}
    for tip, sign in (("A", -1), ("B", 1)):
        r = HALF - sign * s
        sel = (r > 1e-3) & (r < 1e-2)
        k = E / (8 * (1 - NU**2)) * np.sqrt(2 * math.pi / r[sel]) * cod[sel]
        result[tip] = np.polyfit(r[sel], k, 2)[-1]
    return s, cod, result


def k_from_stress(field, tip_sign):
    """K_I from the stress normal to the crack ahead of a tip: sqrt(2 pi r) s_nn -> K
    (parabola fitted on 2 mm < r < 10 mm, extrapolated to r = 0)."""
    r = np.linspace(2e-3, 1e-2, 17)
    xy = CENTRE + np.outer(tip_sign * (HALF + r), T_DIR)
    s = field(xy)
    snn = s[:, 0] * N_DIR[0]**2 + s[:, 1] * N_DIR[1]**2 + 2 * s[:, 3] * N_DIR[0] * N_DIR[1]
    return np.polyfit(r, np.sqrt(2 * math.pi * r) * snn, 2)[-1]


# ============================================================================
# One level
# ============================================================================

def solve_level(name, lc_far, lc_tip, grade, crack=True, plate=(0.0, 0.0, 1.0)):
    """Mesh, solve and load one level; returns a dict with the field and mesh data."""
    t0 = time.time()
    coords, tris, groups = read_msh(run_gmsh(name, lc_far, lc_tip, grade, plate))
    tris = orient_ccw(coords, tris)
    tip_ids = [groups[6][0][0], groups[7][0][0]]
    edges = groups[1] + groups[2] + groups[3] + groups[4]
    # Supports: (0,0) fixed in x and y, (1,0) in y: removes the two translations
    # and the rotation, nothing more.
    supports = [(groups[8][0][0], (1, 2)), (groups[9][0][0], (2,))]
    tris_closed = tris
    pairs = None
    if crack:
        coords, tris, pairs = open_crack(coords, tris, groups[5], tip_ids)
    job = name if crack else name + "_nocrack"
    inp = os.path.join(WORK, job + ".inp")
    write_inp(inp, coords, tris, edges, supports, pairs)
    t1 = time.time()
    stem = run_ccx(inp)
    t2 = time.time()
    nmax = coords.shape[0]
    stress6 = read_frd_block(stem + ".frd", "STRESS", 6, nmax)   # SXX SYY SZZ SXY SYZ SZX
    nodal = stress6[:, [0, 1, 2, 3]]
    dat = read_dat_sets(stem + ".dat")
    # Smallest element edge at the tips (corner-to-corner).
    at_tip = np.any(np.isin(tris[:, :3], tip_ids), axis=1)
    p = coords[tris[at_tip][:, :3]]
    h_tip = min(np.hypot(*(p[:, a] - p[:, b]).T).min() for a, b in ((0, 1), (1, 2), (2, 0)))
    field = StressField(coords, tris, tris_closed, nodal)
    return dict(name=name, coords=coords, tris=tris, field=field, pairs=pairs, dat=dat,
                n_elem=len(tris), n_node=int(np.unique(tris).size), h_tip=h_tip,
                t_mesh=t1 - t0, t_ccx=t2 - t1, tip_ids=tip_ids, edges=edges,
                supports=supports)


def support_reactions(res):
    """Largest true reaction at the supports [N].

    ccx's RF is the nodal internal force; at a support node it also balances
    the pressure load applied there (p L / 6 per adjacent quadratic edge), so
    the reaction is RF minus that load.
    """
    coords = res["coords"]
    load = {}
    for a, b, _ in res["edges"]:
        d = coords[b] - coords[a]
        inward = np.array([-d[1], d[0]])          # length L, normal to the edge
        inward *= np.sign(inward @ (np.array([0.5, 0.5]) - coords[a]))
        for n in (a, b):
            load[n] = load.get(n, 0) + P * inward / 6.0
    worst = 0.0
    for n, dofs in res["supports"]:
        rf = np.array(res["dat"]["SUPPORTS"][n][:2])
        for d in dofs:
            worst = max(worst, abs(rf[d - 1] - load[n][d - 1]))
    return worst


def check_uniform(lvl):
    """Without the slit the plate must carry exactly sigma = -P I (checks loads and supports)."""
    res = solve_level(*lvl, crack=False)
    s = res["field"].nodal[np.unique(res["tris"])]
    dev = np.abs(s - np.array([-P, -P, -2 * NU * P, 0.0])).max() / P
    print(f"uncracked plate ({lvl[0]}): max |sigma - (-P I)| / P over all nodes = {dev:.2e} "
          f"(the .frd's 5 digits); largest support reaction {support_reactions(res):.2e} N")
    return dev


def far_field_check(field):
    """FE vs Westergaard and vs -P along the four edges and at points far from the crack."""
    u = np.linspace(0.0, 1.0, 201)
    edges = np.vstack([np.column_stack([u, 0 * u + 1e-9]), np.column_stack([u, 0 * u + 1 - 1e-9]),
                       np.column_stack([0 * u + 1e-9, u]), np.column_stack([0 * u + 1 - 1e-9, u])])
    s = field(edges)
    n_bottom_top = s[:402, 1]
    n_left_right = s[402:, 0]
    shear = np.concatenate([s[:402, 3], s[402:, 3]])
    edge_normal_dev = max(np.abs(n_bottom_top + P).max(), np.abs(n_left_right + P).max()) / P
    edge_shear_dev = np.abs(shear).max() / P
    # Interior points at 0.25 m or more from the centre.
    g = np.linspace(0.02, 0.98, 49)
    X, Y = np.meshgrid(g, g)
    pts = np.column_stack([X.ravel(), Y.ravel()])
    pts = pts[np.hypot(*(pts - CENTRE).T) >= 0.25]
    fe = field(pts)
    wg = westergaard(pts)
    dev_minusP = np.abs(fe[:, [0, 1, 3]] - np.array([-P, -P, 0])).max() / P
    dev_wg = np.abs(fe[:, [0, 1, 3]] - wg[:, [0, 1, 3]]).max() / P
    dev_wg_only = np.abs(wg[:, [0, 1, 3]] - np.array([-P, -P, 0])).max() / P
    return dict(edge_normal=edge_normal_dev, edge_shear=edge_shear_dev,
                interior_vs_minusP=dev_minusP, interior_vs_westergaard=dev_wg,
                westergaard_vs_minusP=dev_wg_only)


# ============================================================================
# Main
# ============================================================================

def check_point_xy(profile, t):
    return CENTRE + t * (T_DIR if profile == "tips" else N_DIR)


def main():
    os.makedirs(WORK, exist_ok=True)
    print(f"scratch (meshes, decks, ccx output): {WORK}")
    t_start = time.time()
    check_uniform(LEVELS[0])

    rows, results = [], []
    for lvl in LEVELS:
        res = solve_level(*lvl)
        f = res["field"]
        pts = np.array([check_point_xy(p, t) for p, t in CHECK_POINTS])
        raw = f(pts)
        res["smoother"] = KernelSmoother(f)
        sm = res["smoother"](pts)
        r1, r2 = principal(raw)
        m1, m2 = principal(sm)
        res.update(raw_check=(r1, r2), smooth_check=(m1, m2))
        res["max_reaction"] = support_reactions(res)
        print(f"{res['name']}: {res['n_elem']} CPE6, {res['n_node']} nodes, "
              f"tip element {res['h_tip']:.2e} m, mesh+deck {res['t_mesh']:.1f} s, "
              f"ccx {res['t_ccx']:.1f} s, max reaction {res['max_reaction']:.2e} N")
        if results:
            results[-1].pop("smoother")   # only the finest level's is needed later
        results.append(res)

    # Convergence table.
    print("\nsigma_1 / sigma_2 [MPa] at the check points; rel. change vs the previous level")
    header = ["level", "elements", "tip_size_m", "profile", "coord", "raw_sigma_1",
              "raw_sigma_2", "smooth_sigma_1", "smooth_sigma_2", "rel_change_raw_1",
              "rel_change_raw_2", "rel_change_smooth_1", "rel_change_smooth_2",
              "change_over_P_raw_1", "change_over_P_raw_2", "change_over_P_smooth_1",
              "change_over_P_smooth_2"]
    for i, res in enumerate(results):
        for k, (prof, t) in enumerate(CHECK_POINTS):
            vals = [res["raw_check"][0][k], res["raw_check"][1][k],
                    res["smooth_check"][0][k], res["smooth_check"][1][k]]
            if i > 0:
                prev = results[i - 1]
                old = [prev["raw_check"][0][k], prev["raw_check"][1][k],
                       prev["smooth_check"][0][k], prev["smooth_check"][1][k]]
                rel = [abs(v - o) / abs(v) for v, o in zip(vals, old)]
                dif = [abs(v - o) / P for v, o in zip(vals, old)]
            else:
                rel = dif = [float("nan")] * 4
            rows.append([res["name"], res["n_elem"], f"{res['h_tip']:.3e}", prof, t]
                        + [f"{v:.6e}" for v in vals] + [f"{r:.2e}" for r in rel + dif])
            print(f"  {res['name']} {prof:6s} {t:5.2f}  raw {vals[0]/1e6:9.5f} {vals[1]/1e6:9.5f}"
                  f"  smooth {vals[2]/1e6:9.5f} {vals[3]/1e6:9.5f}   rel "
                  + " ".join(f"{r:.1e}" for r in rel))
    with open(os.path.join(HERE, "convergence.csv"), "w", newline="") as fcsv:
        w = csv.writer(fcsv)
        w.writerow(header)
        w.writerows(rows)

    fine = results[-1]
    field = fine["field"]

    # Profiles of the finest level.
    t_s, xy_s = profile_points(T_DIR, skip_inside=HALF)        # raw: beyond the tips
    write_profile(os.path.join(HERE, "profile_tips.csv"), "s", t_s, xy_s, field(xy_s))
    t_n, xy_n = profile_points(N_DIR)
    write_profile(os.path.join(HERE, "profile_normal.csv"), "n", t_n, xy_n,
                  raw_on_normal(field, xy_n, t_n))
    t_sa, xy_sa = profile_points(T_DIR)                         # smoothed: the whole line
    sm_tips = fine["smoother"](xy_sa)
    sm_norm = fine["smoother"](xy_n)
    write_profile(os.path.join(HERE, "profile_tips_h0.013.csv"), "s", t_sa, xy_sa, sm_tips)
    write_profile(os.path.join(HERE, "profile_normal_h0.013.csv"), "n", t_n, xy_n, sm_norm)

    # Smoothing quadrature: the same check points with sub-triangles half as large.
    pts = np.array([check_point_xy(p, t) for p, t in CHECK_POINTS])
    a = np.array(principal(fine["smoother"](pts)))
    b = np.array(principal(KernelSmoother(field, refine=16)(pts)))
    print(f"\nsmoothing quadrature, sub-triangles h/8 vs h/16: max |change| / P "
          f"{np.abs(a - b).max() / P:.1e}")

    analytic_check(fine, xy_s, t_s, xy_n, t_n)
    # The same crack and tip mesh in a 10 m plate: finite-size effects scale as
    # (a / L)^2, so what is left there is the FE model's own error.
    big = solve_level(*VALIDATION, plate=(CENTRE[0] - 5.0, CENTRE[1] - 5.0, 10.0))
    analytic_check(big, xy_s, t_s, xy_n, t_n, plate_1m=False)
    peaks(fine, t_sa, sm_tips, t_n, sm_norm)
    figure(fine, t_s, xy_s, t_sa, sm_tips, t_n, xy_n, sm_norm)
    print(f"\ntotal {time.time() - t_start:.0f} s")


def analytic_check(res, xy_s, t_s, xy_n, t_n, plate_1m=True):
    """Compare with Westergaard (infinite plate): K_I, crack-face overlap, profiles."""
    field = res["field"]
    k0 = -P * math.sqrt(math.pi * HALF)
    dat = res["dat"]
    s, cod, k_cod = k_from_cod(res["coords"], res["pairs"], dat["CRACKUP"], dat["CRACKLO"])
    k_sa, k_sb = k_from_stress(field, -1), k_from_stress(field, 1)
    cod_exact = 4 * (-P) * (1 - NU**2) / E * np.sqrt(np.maximum(HALF**2 - s**2, 0))
    mid = np.argmin(np.abs(s))
    out = dict(k_cod=k_cod, k_stress=(k_sa, k_sb), cod_mid=cod[mid])
    print(f"\nWestergaard check, {res['name']} ({res['n_elem']} CPE6): "
          f"K_I = -P sqrt(pi a) = {k0:.1f} Pa m^0.5")
    print(f"  K_I from opening: tip A {k_cod['A']:.1f} ({k_cod['A'] / k0 - 1:+.2%}), "
          f"tip B {k_cod['B']:.1f} ({k_cod['B'] / k0 - 1:+.2%})")
    print(f"  K_I from s_nn ahead: tip A {k_sa:.1f} ({k_sa / k0 - 1:+.2%}), "
          f"tip B {k_sb:.1f} ({k_sb / k0 - 1:+.2%})")
    print(f"  opening at the centre: FE {cod[mid] * 1e6:.4f} um, exact {cod_exact[mid] * 1e6:.4f} um "
          f"({cod[mid] / cod_exact[mid] - 1:+.2%}); max |FE - exact| over the crack "
          f"{np.abs(cod - cod_exact).max() * 1e6:.4f} um")
    for label, xy, t, lim in (("tip line", xy_s, t_s, 0.055), ("normal", xy_n, t_n, 0.0)):
        sel = (np.abs(t) >= lim) & (np.abs(t) > 1e-9)
        fe, wg = field(xy[sel]), westergaard(xy[sel])
        f1, f2 = principal(fe)
        w1, w2 = principal(wg)
        print(f"  {label} (|{'s' if label == 'tip line' else 'n'}| >= {max(lim, 0.0025)}): "
              f"max |FE - Westergaard| / P: sigma_1 {np.abs(f1 - w1).max() / P:.2e}, "
              f"sigma_2 {np.abs(f2 - w2).max() / P:.2e}")
        for tt in (0.06, 0.1, 0.2, 0.4) if label == "tip line" else (0.02, 0.05, 0.1, 0.3):
            k = np.argmin(np.abs(t[sel] - tt))
            print(f"     at {tt:4.2f}: FE {f1[k] / 1e6:.5f} / {f2[k] / 1e6:.5f} MPa, "
                  f"Westergaard {w1[k] / 1e6:.5f} / {w2[k] / 1e6:.5f} MPa")
    if plate_1m:
        ff = far_field_check(field)
        print("  far field: edges |s_nn + P| / P max {edge_normal:.1e}, |s_nt| / P max {edge_shear:.1e}; "
              "interior (r >= 0.25 m) |s - (-P I)| / P max {interior_vs_minusP:.1e} "
              "(Westergaard's own: {westergaard_vs_minusP:.1e}), |FE - Westergaard| / P max "
              "{interior_vs_westergaard:.1e}".format(**ff))
    return out


def peaks(fine, t_sa, sm_tips, t_n, sm_norm):
    """Extremes of the raw field near the tips and of the smoothed profiles."""
    field = fine["field"]
    print(f"\nPeaks ({fine['name']}):")
    for tip, sgn in (("A", -1), ("B", 1)):
        for r in (1e-3, 2e-3, 5e-3, 1e-2):
            xy = CENTRE + sgn * (HALF + r) * T_DIR
            s = field(xy)
            s1, s2 = principal(s)
            w = westergaard(xy)
            print(f"  raw, {r * 1e3:4.1f} mm ahead of tip {tip}: sigma_1 {s1[0] / 1e6:.4f}, "
                  f"sigma_2 {s2[0] / 1e6:.4f}, sigma_zz {s[0, 2] / 1e6:.4f} MPa "
                  f"(Westergaard {principal(w)[0][0] / 1e6:.4f}, {w[0, 2] / 1e6:.4f})")
    used = np.unique(fine["tris"])
    rel = fine["coords"][used] - CENTRE
    s1 = principal(field.nodal[used])[0]
    off = np.abs(rel @ N_DIR) > 1e-3
    k = np.argmax(np.where(off, s1, -np.inf))
    print(f"  raw nodal sigma_1 max more than 1 mm off the crack line: {s1[k] / 1e6:.4f} MPa "
          f"at s = {rel[k] @ T_DIR:+.4f}, n = {rel[k] @ N_DIR:+.4f}")
    s1, s2 = principal(sm_tips)
    for tip, sgn in (("A", -1), ("B", 1)):
        side = np.sign(t_sa) == sgn
        i1 = np.nonzero(side)[0][np.argmin(s1[side])]
        i2 = np.nonzero(side)[0][np.argmin(s2[side])]
        iz = np.nonzero(side)[0][np.argmin(sm_tips[side, 2])]
        print(f"  smoothed, tip {tip}: min sigma_1 {s1[i1] / 1e6:.4f} MPa at s = {t_sa[i1]:+.4f}, "
              f"min sigma_2 {s2[i2] / 1e6:.4f} MPa at s = {t_sa[i2]:+.4f}, "
              f"min sigma_zz {sm_tips[iz, 2] / 1e6:.4f} MPa at s = {t_sa[iz]:+.4f}")
    c = np.argmin(np.abs(t_sa))
    print(f"  smoothed, crack centre: sigma_1 {s1[c] / 1e6:.4f}, sigma_2 {s2[c] / 1e6:.4f}, "
          f"sigma_zz {sm_tips[c, 2] / 1e6:.4f} MPa")
    n1, n2 = principal(sm_norm)
    for sgn in (-1, 1):
        side = np.sign(t_n) == sgn
        i2 = np.nonzero(side)[0][np.argmin(n2[side])]
        print(f"  smoothed normal, n {'<' if sgn < 0 else '>'} 0: min sigma_2 {n2[i2] / 1e6:.4f} MPa "
              f"at n = {t_n[i2]:+.4f}")


def figure(fine, t_s, xy_s, t_sa, sm_tips, t_n, xy_n, sm_norm):
    """fe_sigma1.png: sigma_1 near the crack (raw) and the two profiles."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.tri as mtri
    coords, tris = fine["coords"], fine["tris"]
    nodal = fine["field"].nodal
    s1 = principal(nodal)[0]
    used = np.unique(tris[:, :3])
    compact = np.full(coords.shape[0], -1)
    compact[used] = np.arange(used.size)
    tri = mtri.Triangulation(coords[used, 0], coords[used, 1], compact[tris[:, :3]])
    fig, ax = plt.subplots(1, 3, figsize=(18, 5.5))
    levels = np.linspace(-3.0, 0.0, 31)
    cs = ax[0].tricontourf(tri, s1[used] / 1e6, levels=levels, cmap="viridis", extend="both")
    ax[0].plot(*np.array([CENTRE - HALF * T_DIR, CENTRE + HALF * T_DIR]).T, "w-", lw=1)
    ax[0].set_xlim(0.40, 0.61)
    ax[0].set_ylim(0.395, 0.605)
    ax[0].set_aspect("equal")
    ax[0].set_title(f"FE in-plane max principal stress sigma_1 [MPa], {fine['name']}")
    fig.colorbar(cs, ax=ax[0])
    panels = ((ax[1], t_s, xy_s, t_sa, sm_tips, "s, along the crack line", -4.0),
              (ax[2], t_n, xy_n, t_n, sm_norm, "n, along its normal", -1.2))
    for a, t_raw, xy_raw, t_sm, sm, name, bottom in panels:
        fe, wg = fine["field"](xy_raw), westergaard(xy_raw)
        for sgn in (-1, 1):
            sel = np.sign(t_raw) == sgn
            first = sgn > 0
            a.plot(t_raw[sel], principal(fe[sel])[0] / 1e6, "C0-", label="FE sigma_1" if first else None)
            a.plot(t_raw[sel], principal(fe[sel])[1] / 1e6, "C1-", label="FE sigma_2" if first else None)
            a.plot(t_raw[sel], principal(wg[sel])[0] / 1e6, "k:", lw=1,
                   label="Westergaard (infinite plate)" if first else None)
            a.plot(t_raw[sel], principal(wg[sel])[1] / 1e6, "k:", lw=1)
        m1, m2 = principal(sm)
        a.plot(t_sm, m1 / 1e6, "C0--", label="FE sigma_1, kernel h = 0.013 m")
        a.plot(t_sm, m2 / 1e6, "C1--", label="FE sigma_2, kernel h = 0.013 m")
        a.set_ylim(bottom, 0.05)
        a.set_xlabel(f"{name}, from its centre [m]")
        a.set_ylabel("stress [MPa], tension positive")
        a.legend(loc="lower right")
        a.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(HERE, "fe_sigma1.png"), dpi=100)


if __name__ == "__main__":
    sys.exit(main())
