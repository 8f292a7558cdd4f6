#!/usr/bin/python3
"""Elastic finite-element reference for the foundation pits (cases/pit_walls.toml,
cases/pit_no_walls.toml): where the soil's strength is first exceeded, stage by stage, and how
that depends on the walls' stiffness. An independent check of the SPH runs' failure zones
(cases/README.md, issue 6), by CalculiX.

The model is the scene's own: plane strain, the 180 m x 70 m box meshed with 0.5 m squares
(CPE4, one element per SPH particle), rollers on the sides, a fixed base, the walls' and the
soil's materials and densities, the geostatic initial stress of the scene's [geostatic] table
(sigma_v = -rho g depth, sigma_h = sigma_zz = K0 sigma_v, K0 = nu / (1 - nu) of each material),
then

  step 1  gravity: the in-situ balance (the walls' weight and K0 differ from the soil's),
  step k  *MODEL CHANGE, REMOVE: the elements of excavation part k - 1 taken out, in turn.

Linear elastic throughout: an element whose stress exceeds the strength is counted, not
switched off, so the counts are where and how much the elastic state overstresses the soil,
the state in which the SPH run's first failures appear, not its final zone (failed particles
there shed their load onto their neighbours). The criterion is the engine's
(engine/failure/failure_criterion.hpp): tension cut-off first, then Mohr-Coulomb, on the
plane-strain principal stresses.

It also prints the displacement of control nodes after every step (CONTROL_POINTS): the pit
bottom's centre at each stage's level and the final one, the ground surface 1, 5, 10 and 20 m
behind each wall (or each crest), the walls' tops and toes and their inner faces every 0.5 m:
the elastic reference of the pit's displacements (issue 21), in displacements.csv, the
displacement since the in-situ state (ux, uy, m; the balance step's own settlement first).

Run:  /usr/bin/python3 cases/reference/pit/run_reference.py [--ratios 2,5,10,20]
Writes elastic_failure.csv, elastic_failure.png and displacements.csv here. Needs
calculix-ccx, numpy, matplotlib.
"""

import csv
import math
import os
import subprocess
import sys
import tempfile
import tomllib

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
CASES = os.path.abspath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, os.path.join(CASES, "..", "apps", "iksph"))
sys.path.insert(0, os.path.join(CASES, "..", "tests", "verification"))
from iksph_failures import inside_polygon  # noqa: E402  (the excavation parts as the app reads them)
from compare_crack_plate import principal as in_plane_principal  # noqa: E402
WORK = os.environ.get("PIT_REFERENCE_WORK", os.path.join(tempfile.gettempdir(), "iksph_pit_fe"))
G = 9.81
DX = 0.5
WIDTH, HEIGHT = 180.0, 70.0
PIT_X = (75.0, 105.0)


def load_scene(name):
    with open(os.path.join(CASES, name), "rb") as f:
        return tomllib.load(f)


def materials_of(scene, ratio):
    by_name = {m["name"]: dict(m) for m in scene["materials"]}
    if "walls" in scene and ratio is not None:
        walls = scene["walls"]
        by_name[walls["material"]]["youngs_modulus"] = (
            ratio * by_name[walls["soil"]]["youngs_modulus"])
    return by_name


def inside_box(x, y, box):
    (x0, y0), (x1, y1) = box["lower"], box["upper"]
    return (x >= x0) & (x <= x1) & (y >= y0) & (y <= y1)


def mesh():
    nx, ny = round(WIDTH / DX), round(HEIGHT / DX)
    i, j = np.meshgrid(np.arange(nx), np.arange(ny), indexing="xy")
    i, j = i.ravel(), j.ravel()
    node = lambda a, b: 1 + a + b * (nx + 1)  # noqa: E731
    connectivity = np.stack([node(i, j), node(i + 1, j), node(i + 1, j + 1), node(i, j + 1)], 1)
    centres = np.stack([(i + 0.5) * DX, (j + 0.5) * DX], 1)
    return nx, ny, connectivity, centres


def material_of_elements(scene, centres):
    """The material name of each element: the first soil or wall body holding its centre."""
    names = np.full(len(centres), "", dtype=object)
    for body in scene["bodies"]:
        if body.get("role", "solid") not in ("solid", "wall") or body.get("fixed_axes"):
            continue
        take = (names == "") & inside_box(centres[:, 0], centres[:, 1], body["box"])
        names[take] = body["material"]
    if (names == "").any():
        raise RuntimeError("some elements lie in no soil or wall body")
    return names


def control_points(scene):
    """(name, x, y) of the nodes whose displacement is reported, on the 0.5 m grid."""
    levels = levels_of(scene)
    centre = 0.5 * (PIT_X[0] + PIT_X[1])
    points = [(f"bottom centre at {level:g} m", centre, level) for level in levels[1:]]
    walls = "walls" in scene
    # Behind each wall's outer face (74 and 106 m) or, without walls, each crest.
    crest = (74.0, 106.0) if walls else (min(x for x, _ in scene["excavation"][0]["polygon"]),
                                         max(x for x, _ in scene["excavation"][0]["polygon"]))
    for d in (1, 5, 10, 20):
        points += [(f"surface {d} m behind left", crest[0] - d, HEIGHT),
                   (f"surface {d} m behind right", crest[1] + d, HEIGHT)]
    if walls:
        for side, x in (("left", PIT_X[0]), ("right", PIT_X[1])):
            for y in np.arange(45.5, HEIGHT + 0.25, DX):
                points.append((f"{side} wall face at {y:g} m", x, float(y)))
    return points


def node_at(x, y, nx):
    return 1 + round(x / DX) + round(y / DX) * (nx + 1)


def read_displacements(dat_path, nodes, steps):
    """Per step, {node: (ux, uy)} of the CONTROL set."""
    out, step = [], -1
    with open(dat_path) as f:
        for line in f:
            if "displacements (vx,vy,vz) for set CONTROL" in line:
                out.append({})
                step += 1
                continue
            parts = line.split()
            if step >= 0 and len(parts) == 4 and parts[0].isdigit() and int(parts[0]) in nodes:
                out[step][int(parts[0])] = (float(parts[1]), float(parts[2]))
    if len(out) != steps:
        raise RuntimeError(f"{dat_path}: {len(out)} steps of displacements, expected {steps}")
    return out


def write_deck(path, scene, materials, names, connectivity, centres, nx, ny, parts):
    geostatic = scene["geostatic"]
    lines = ["*NODE"]
    for b in range(ny + 1):
        for a in range(nx + 1):
            lines.append(f"{1 + a + b * (nx + 1)},{a * DX},{b * DX}")
    for name in materials:
        ids = np.nonzero(names == name)[0] + 1
        if len(ids) == 0:
            continue
        lines.append(f"*ELEMENT,TYPE=CPE4,ELSET=M_{name.upper()}")
        lines += [f"{e}," + ",".join(map(str, connectivity[e - 1])) for e in ids]
        m = materials[name]
        lines += [f"*SOLID SECTION,ELSET=M_{name.upper()},MATERIAL={name.upper()}", "1.",
                  f"*MATERIAL,NAME={name.upper()}", "*ELASTIC",
                  f"{m['youngs_modulus']},{m['poisson_ratio']}", "*DENSITY", f"{m['density']}"]
    lines.append("*ELSET,ELSET=EVERYTHING")
    lines += [f"M_{n.upper()}" for n in materials if (names == n).any()]
    for k, part in enumerate(parts):
        lines.append(f"*ELSET,ELSET=PART{k + 1}")
        ids = np.nonzero(part)[0] + 1
        lines += [",".join(map(str, ids[s:s + 16])) for s in range(0, len(ids), 16)]
    lines.append("*NSET,NSET=CONTROL")
    controls = sorted({node_at(x, y, nx) for _, x, y in control_points(scene)})
    lines += [",".join(map(str, controls[s:s + 16])) for s in range(0, len(controls), 16)]
    lines.append("*BOUNDARY")
    for b in range(ny + 1):
        lines += [f"{1 + b * (nx + 1)},1,1", f"{1 + nx + b * (nx + 1)},1,1"]
    lines += [f"{1 + a},1,2" for a in range(nx + 1)]
    lines.append("*INITIAL CONDITIONS,TYPE=STRESS")
    for e in range(len(centres)):
        nu = materials[names[e]]["poisson_ratio"]
        k0 = geostatic.get("k0", nu / (1 - nu))
        sv = -geostatic["density"] * G * (geostatic["surface"] - centres[e, 1])
        sh = k0 * sv
        szz = nu * (sh + sv)
        # CPE4 is expanded to C3D8: 8 integration points, the element's centre stress in all.
        lines += [f"{e + 1},{ip},{sh:.6e},{sv:.6e},{szz:.6e},0,0,0" for ip in range(1, 9)]
    lines += ["*STEP", "*STATIC", "*DLOAD", f"EVERYTHING,GRAV,{G},0.,-1.,0.",
              "*EL PRINT,ELSET=EVERYTHING", "S", "*NODE PRINT,NSET=CONTROL", "U", "*END STEP"]
    for k in range(len(parts)):
        lines += ["*STEP", "*STATIC", "*MODEL CHANGE,TYPE=ELEMENT,REMOVE", f"PART{k + 1}",
                  "*EL PRINT,ELSET=EVERYTHING", "S", "*NODE PRINT,NSET=CONTROL", "U",
                  "*END STEP"]
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def read_stresses(dat_path, count, steps):
    """Per step, the element-mean stress (sxx, syy, szz, sxy); NaN for removed elements."""
    out = [np.full((count, 4), np.nan) for _ in range(steps)]
    sums = None
    step = -1
    with open(dat_path) as f:
        for line in f:
            if "stresses (elem" in line:
                if sums is not None:
                    out[step] = sums[0] / np.maximum(sums[1], 1)[:, None]
                    out[step][sums[1] == 0] = np.nan
                step += 1
                sums = (np.zeros((count, 4)), np.zeros(count))
                continue
            parts = line.split()
            if sums is None or len(parts) != 8 or not parts[0].isdigit():
                continue  # headers, and the CONTROL set's displacements
            e = int(parts[0]) - 1
            sums[0][e] += [float(parts[2]), float(parts[3]), float(parts[4]), float(parts[5])]
            sums[1][e] += 1
    if sums is not None:
        out[step] = sums[0] / np.maximum(sums[1], 1)[:, None]
        out[step][sums[1] == 0] = np.nan
    if step != steps - 1:
        raise RuntimeError(f"{dat_path}: {step + 1} steps of stresses, expected {steps}")
    return out


def principal(stress):
    """Plane strain: the in-plane pair and sigma_zz, ascending."""
    sxx, syy, szz, sxy = stress.T
    first, second = in_plane_principal(sxx, syy, sxy)
    return np.sort(np.stack([first, second, szz], 1), axis=1)


def cohesion_needed(stress, sin_phi):
    """Per element, the cohesion at which Mohr-Coulomb (the given phi) would just hold."""
    s = principal(stress)
    major, minor = -s[:, 0], -s[:, 2]
    return ((major - minor) / 2 - (major + minor) / 2 * sin_phi) / math.sqrt(1 - sin_phi ** 2)


def failure_modes(stress, strength):
    """0 intact, 1 tension, 2 shear (the engine's criterion); -1 for removed elements."""
    s = principal(stress)
    s1, s3 = s[:, 2], s[:, 0]
    c_cos, sin_phi, tensile = strength
    major, minor = -s3, -s1
    shear = (major - minor) / 2 >= c_cos + (major + minor) / 2 * sin_phi
    mode = np.where(s1 >= tensile, 1, np.where(shear, 2, 0))
    mode[np.isnan(stress[:, 0])] = -1
    return mode


def strength_of(m):
    phi = math.radians(m.get("friction_angle", 0.0))
    return (m.get("cohesion", 0.0) * math.cos(phi), math.sin(phi), m.get("tensile_strength", 0.0))


def run_case(scene_name, ratio):
    scene = load_scene(scene_name)
    materials = materials_of(scene, ratio)
    nx, ny, connectivity, centres = mesh()
    names = material_of_elements(scene, centres)
    parts, taken = [], np.zeros(len(centres), dtype=bool)
    for part in scene["excavation"]:
        p = inside_polygon(centres, part["polygon"]) & ~taken
        parts.append(p)
        taken |= p
    tag = f"{os.path.splitext(scene_name)[0]}_{ratio if ratio is not None else 'none'}"
    tag += "" if DX == 0.5 else f"_dx{DX:g}"  # the mesh spacing, set by a study that imports this
    os.makedirs(WORK, exist_ok=True)
    write_deck(os.path.join(WORK, tag + ".inp"), scene, materials, names, connectivity, centres,
               nx, ny, parts)
    subprocess.run(["ccx", tag], cwd=WORK, check=True, stdout=subprocess.DEVNULL,
                   env=dict(os.environ, OMP_NUM_THREADS="2"))
    stresses = read_stresses(os.path.join(WORK, tag + ".dat"), len(centres), len(parts) + 1)
    controls = control_points(scene)
    displacements = read_displacements(os.path.join(WORK, tag + ".dat"),
                                       {node_at(x, y, nx) for _, x, y in controls}, len(parts) + 1)
    moves = [[(name, x, y) + d[node_at(x, y, nx)] for name, x, y in controls]
             for d in displacements]
    soil = scene["walls"]["soil"] if "walls" in scene else scene["materials"][0]["name"]
    is_soil = names == soil
    strength = strength_of(materials[soil])
    return (scene, centres, is_soil, parts, [failure_modes(s, strength) for s in stresses],
            stresses, strength, moves)


def demand(centres, stress, is_soil, level, sin_phi):
    """The strength the elastic state asks for in the middle half of the pit's bottom (within
    3 m below the level, 7.5 m or more from the walls' lines; the corners are left out: at a
    re-entrant corner the elastic stress is singular, its peak only the mesh's): the largest
    tension and the cohesion Mohr-Coulomb needs there at the scene's friction angle."""
    x, y = centres[:, 0], centres[:, 1]
    centre = 0.5 * (PIT_X[0] + PIT_X[1])
    quarter = 0.25 * (PIT_X[1] - PIT_X[0])
    bottom = (is_soil & ~np.isnan(stress[:, 0]) & (np.abs(x - centre) < quarter) &
              (y > level - 3))
    if level >= HEIGHT or not bottom.any():
        return {"bottom_max_tension_kPa": "", "bottom_cohesion_needed_kPa": ""}
    s1 = principal(stress)[:, 2]
    c = cohesion_needed(stress, sin_phi)
    return {"bottom_max_tension_kPa": round(float(s1[bottom].max()) / 1e3, 1),
            "bottom_cohesion_needed_kPa": round(float(c[bottom].max()) / 1e3, 1)}


def levels_of(scene):
    return [HEIGHT] + [min(y for _, y in p["polygon"]) for p in scene["excavation"]]


def classify(centres, mode, level, walls):
    x, y = centres[:, 0], centres[:, 1]
    failed = mode > 0
    in_pit = (x > PIT_X[0]) & (x < PIT_X[1])
    row = {"failed": int(failed.sum()), "tension": int((mode == 1).sum()),
           "shear": int((mode == 2).sum()),
           "pit_bottom": int((failed & in_pit & (y > level - 3)).sum()),
           "deeper_in_pit": int((failed & in_pit & (y <= level - 3)).sum())}
    outside = failed & ~in_pit
    if walls:
        near = (np.abs(x - 74.5) < 10.5) | (np.abs(x - 105.5) < 10.5)
        row["within_10m_of_a_wall"] = int((outside & near).sum())
        row["elsewhere"] = int((outside & ~near).sum())
    else:
        row["within_10m_of_a_wall"] = ""
        row["elsewhere"] = int(outside.sum())
    return row


def figure(results, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch
    # removed, within the strength, tension, shear, wall
    colours = ListedColormap(["white", "#dddddd", "tab:red", "tab:blue", "#555555"])
    nx, ny = round(WIDTH / DX), round(HEIGHT / DX)
    fig, axes = plt.subplots(len(results), 1, figsize=(8, 2.4 * len(results)), squeeze=False)
    for ax, (title, mode) in zip(axes[:, 0], results):
        ax.imshow(mode.reshape(ny, nx) + 1, origin="lower", cmap=colours, vmin=0, vmax=4,
                  extent=(0, WIDTH, 0, HEIGHT), interpolation="nearest")
        ax.set_xlim(40, 140)
        ax.set_ylim(20, 70)
        ax.set_title(title, fontsize=9)
        ax.set_ylabel("y (m)")
    axes[-1, 0].set_xlabel("x (m)")
    axes[0, 0].legend(handles=[Patch(color=c, label=n) for c, n in
                               (("#dddddd", "within the strength"), ("tab:red", "tension"),
                                ("tab:blue", "shear (Mohr-Coulomb)"), ("#555555", "wall"))],
                      loc="lower left", fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main(argv):
    ratios = [2.0, 5.0, 10.0, 20.0]
    if "--ratios" in argv:
        ratios = [float(r) for r in argv[argv.index("--ratios") + 1].split(",")]
    rows, maps, moved = [], [], []
    for scene_name, scene_ratios in (("pit_no_walls.toml", [None]), ("pit_walls.toml", ratios)):
        for ratio in scene_ratios:
            (scene, centres, is_soil, parts, modes, stresses, strength,
             moves) = run_case(scene_name, ratio)
            levels = levels_of(scene)
            stage_names = [s["name"] for s in scene["stages"]]
            for k, step in enumerate(moves):
                moved += [{"scene": scene_name, "stiffness_ratio": ratio or "",
                           "stage": stage_names[k], "point": name, "x": x, "y": y,
                           "ux": f"{ux:.6e}", "uy": f"{uy:.6e}"} for name, x, y, ux, uy in step]
            for k, mode in enumerate(modes):
                soil_mode = np.where(is_soil, mode, np.where(mode < 0, -1, 0))
                row = {"scene": scene_name, "stiffness_ratio": ratio or "", "stage": stage_names[k],
                       "level_m": levels[k]}
                row.update(classify(centres, soil_mode, levels[k], "walls" in scene))
                row.update(demand(centres, stresses[k], is_soil, levels[k], strength[1]))
                rows.append(row)
                print(", ".join(f"{key} {value}" for key, value in row.items()), flush=True)
            if ratio in (None, 2.0, 20.0):
                label = "no walls" if ratio is None else f"walls, E_R/E_F = {ratio:g}"
                last = np.where(is_soil, modes[-1], np.where(modes[-1] < 0, -1, 3))
                maps.append((f"{label}: elastic stress beyond the strength after part 4", last))
    with open(os.path.join(HERE, "elastic_failure.csv"), "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    figure(maps, os.path.join(HERE, "elastic_failure.png"))
    with open(os.path.join(HERE, "displacements.csv"), "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(moved[0]))
        writer.writeheader()
        writer.writerows(moved)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
