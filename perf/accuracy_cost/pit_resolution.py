#!/usr/bin/python3
"""The pit against resolution (issue 21): the elastic variant's displacements against the
CalculiX reference stage by stage, the source's failure mark's failed area and outline, and
the plastic pit's plastic zone, at several particle spacings.

Four runs at each spacing, E_R/E_F = 10:
- `elastic`: the soil's strength out of reach, `hourglass` on, every stage ended on time so
  that the soil comes to rest (the balance 3.27 s, each part 4 s, damped; the kinetic energy
  and largest speed at each end are printed). Compared with pit_displacements.py's points
  (cases/reference/pit/displacements.csv).
- `mark`: the scene as it is (the source's formulation, failure mark, viscosity), its stages
  ended at the times its step counts give at 0.5 m (3.27 s, then 1.31 s a part), so that
  every spacing sees the same excavation in time. Failed area = count x dx^2 per stage and
  mode; the failed zone's outline: its deepest failed soil particle below the pit's bottom
  between the walls, and its reach behind each wall at and above the bottom's level.
- `mark_ramp`: the same with each part released by a ramp over 0.8 s of its 1.31 s
  (`release = "ramp"`, cases/README.md "Gradual excavation"): whether the failed zone's
  dependence on dx is the sudden removal's rebound.
- `plastic`: cases/pit_walls_plastic.toml (mohr_coulomb soil of the same strengths) on the
  same times: the yielded area (any plastic shear strain) and the plastic zone's (strain
  above 0.5 %, the shear bands) with its outline, the largest settlement and wall
  deflection since the balance (profiles.csv).
- A kind may end in variants: `_corrected` (`physics.formulation = "corrected"`; the plastic
  kind then adds `hourglass`, which the corrected force needs), `_h1.2` (h/dx = 1.2) and
  `_float` (the `release-float` build, --float-binary), e.g. `elastic_corrected`,
  `plastic_corrected`, `elastic_float`.

Every run lays its particles on one lattice (`scene.lattice = "shared"`): the scene's boxes are
whole multiples of 0.5 m, not of 1.0 or 0.35 m (the wall's 1 m is 2.86 dx at 0.35), and on
per-body lattices such spacings leave seams between the bodies (at 0.35 m the source's mark
stops at step 610 with two particles overlapping at the right rollers). At 0.5 and 0.25 m the
shared lattice lays the same sites as the per-body one. What the shared lattice does to the
geometry: a box takes the sites within it, so at 0.35 m each wall is three columns (1.05 m),
at 1.0 m one. At dx = 1.0 m the side rollers and the base are made 3 m thick (the scene's
1.5 m is 1.5 dx, thinner than the support), with the domain grown to hold them.

usage: pit_resolution.py OUT [--spacings 1.0,0.5,0.35] [--runs elastic,mark,mark_ramp,plastic]
       (a run KIND:DX+DX takes that kind at those spacings only, e.g. elastic_corrected:0.5)
                         [--binary build/release/apps/iksph] [--threads 1]
                         [--float-binary build/release-float/apps/iksph]
Writes OUT/pit_resolution_displacements.csv, OUT/pit_resolution_KIND.csv for the others,
OUT/pit_resolution.png and the runs in OUT/KIND_DX; a run already in OUT (its summary.json)
is not run again.
"""
import argparse
import csv
import json
import os
import subprocess
import sys

import numpy as np

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "apps", "iksph"))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from iksph_results import read_frame  # noqa: E402

RATIO = 10.0
BALANCE_TIME, REST_PART_TIME = 3.27, 4.0  # s: the balance's 5000 steps at 0.5 m; a part to rest
SOURCE_PART_TIME = 1.31                   # s: a part's 2000 steps at 0.5 m
PARTS = ["part1", "part2", "part3", "part4"]
BOTTOMS = [67.0, 62.5, 58.5, 55.5]  # m: the pit's bottom after each part
WALL_INNER = (75.0, 105.0)          # m: the walls' inner faces


def stages(part_time):
    parts = ", ".join(f'{{name="excavate part {k + 1}", time={part_time}, damping=true, '
                      f'excavate=["{p}"]}}' for k, p in enumerate(PARTS))
    return f'stages=[{{name="in-situ balance", time={BALANCE_TIME}, damping=true}}, {parts}]'


def coarse_boundaries(spacing):
    """--set lines that thicken the rollers and base to 3 dx where 1.5 m is thinner."""
    if 1.5 >= 3 * spacing - 1e-9:
        return []
    t = 3 * spacing
    return ["--set", f"scene.domain={{lower=[{-t - 1},{-t - 1}],upper=[{181 + t},80.0]}}",
            "--set", f"bodies.7.box={{lower=[{-t},0.0],upper=[0.0,70.0]}}",
            "--set", f"bodies.8.box={{lower=[180.0,0.0],upper=[{180 + t},70.0]}}",
            "--set", f"bodies.9.box={{lower=[{-t},{-t}],upper=[{180 + t},0.0]}}"]


# Variants a kind's name may end in (the formulation, h/dx and the precision as dimensions):
# their --set lines; `_float` runs the release-float build instead (--float-binary).
VARIANTS = {"_corrected": ["--set", 'physics.formulation="corrected"'],
            "_h1.2": ["--set", "scene.smoothing_ratio=1.2"],
            "_float": []}
BASES = ("elastic", "mark_ramp", "mark", "plastic")


def split_kind(kind):
    """(base, [variant suffixes]) of a kind such as plastic_corrected; unknown ones refused."""
    base = next((b for b in BASES if kind.startswith(b)), None)
    rest, variants = kind[len(base or ""):], []
    while base and rest:
        suffix = next((v for v in VARIANTS if rest.startswith(v)), None)
        if suffix is None:
            break
        variants.append(suffix)
        rest = rest[len(suffix):]
    if base is None or rest:
        raise SystemExit(f"--runs: unknown kind '{kind}' (a base of {', '.join(BASES)} "
                         f"followed by any of {', '.join(VARIANTS)})")
    return base, variants


def run(binaries, kind, spacing, out, threads, ratio=RATIO):
    if not os.path.exists(os.path.join(out, "summary.json")):
        run_iksph(command(binaries, kind, spacing, out, threads, ratio), out)


def command(binaries, kind, spacing, out, threads, ratio=RATIO):
    """The `iksph run` line of one run (tests/cases/test_shipped_scenes.sh holds
    cases/pit_walls_converged.toml to plastic_corrected's at 0.5 m)."""
    base, variants = split_kind(kind)
    binary = binaries["_float" if "_float" in variants else "double"]
    scene = "pit_walls_plastic.toml" if base == "plastic" else "pit_walls.toml"
    common = [binary, "run", os.path.join(ROOT, "cases", scene), "--quiet",
              "--threads", str(threads), "--no-figures", "--out", out,
              "--set", f"scene.spacing={spacing}", "--set", f"walls.stiffness_ratio={ratio}",
              "--set", 'scene.lattice="shared"']
    common += coarse_boundaries(spacing)
    if base == "elastic":
        extra = ["--set", "materials.0.cohesion=1e12",
                 "--set", "materials.0.tensile_strength=1e12",
                 "--set", 'scene.effects=["gravity","viscosity","damping","failure",'
                          '"excavation","hourglass"]',
                 "--set", stages(REST_PART_TIME)]
    else:
        extra = ["--set", stages(SOURCE_PART_TIME)]
    if base == "plastic" and "_corrected" in variants:
        # the corrected force needs the zero-energy-mode control (cases/README.md)
        extra += ["--set", 'scene.effects=["gravity","damping","viscosity","excavation",'
                           '"hourglass"]']
    for v in variants:
        extra += VARIANTS[v]
    if base == "mark_ramp":
        for k in range(len(PARTS)):
            extra += ["--set", f'excavation.{k}.release="ramp"',
                      "--set", f"excavation.{k}.release_time=0.8"]
    return common + extra


def run_iksph(command, out):
    """Runs iksph; a numerical fault (exit 3) is a result, since it still leaves its summary,
    history and last good frame in `out`."""
    code = subprocess.run(command).returncode
    if code not in (0, 3):
        raise SystemExit(f"{out}: iksph exited with {code}")


def summary(run_dir):
    with open(os.path.join(run_dir, "summary.json")) as f:
        return json.load(f)


def stage_ends(run_dir):
    """{stage: last history row} and {stage: frame file}."""
    with open(os.path.join(run_dir, "history.csv")) as f:
        history = {r["stage"]: r for r in csv.DictReader(f)}
    with open(os.path.join(run_dir, "frames.csv")) as f:
        files = {r["stage_end"]: r["file"] for r in csv.DictReader(f)}
    return history, files


def displacement_rows(run_dir, spacing):
    """pit_displacements.py's comparison, its rows tagged with the spacing."""
    import pit_displacements as pd
    out = os.path.join(run_dir, "displacements.csv")
    sys.argv = ["pit_displacements.py", run_dir, "--csv", out]
    pd.main()
    with open(out) as f:
        return [dict(r, spacing_m=spacing) for r in csv.DictReader(f)]


PLASTIC_ZONE_STRAIN = 0.005
PLASTIC_KINDS = ("plastic", "plastic_corrected", "plastic_float")


def outline(points, attributes, bottom, failed):
    """The zone's (`failed`, a mask of particles) depth below the bottom between the walls and
    its reach behind each wall at or above the bottom's level (m; 0 where it is empty)."""
    failed = failed & (attributes["material"] == 0)
    x, y = points[:, 0], points[:, 1]
    below = failed & (x > WALL_INNER[0]) & (x < WALL_INNER[1]) & (y < bottom)
    depth = float(bottom - y[below].min()) if below.any() else 0.0
    high = failed & (y >= bottom)
    left = high & (x < WALL_INNER[0] - 1)
    right = high & (x > WALL_INNER[1] + 1)
    reach_left = float(WALL_INNER[0] - 1 - x[left].min()) if left.any() else 0.0
    reach_right = float(x[right].max() - WALL_INNER[1] - 1) if right.any() else 0.0
    return depth, reach_left, reach_right


def failed_rows(run_dir, spacing):
    """A row per part that ended; a run that faulted adds one for the part it faulted in,
    from its last good frame (`status` says which)."""
    history, files = stage_ends(run_dir)
    rows = []
    for k, part in enumerate(PARTS):
        stage = f"excavate part {k + 1}"
        if stage not in history:
            break
        h = history[stage]
        ended = stage in files
        if not ended and "last good" not in files:
            break
        points, attributes = read_frame(run_dir, files[stage if ended else "last good"])
        area = lambda n: int(n) * spacing ** 2  # noqa: E731
        if "plastic_shear_strain" in attributes:
            strain = attributes["plastic_shear_strain"]
            zone = strain > PLASTIC_ZONE_STRAIN
            counts = {"yielded_area_m2": area((strain > 0).sum()),
                      "plastic_zone_area_m2": area(zone.sum())}
            counts.update(profile_extremes(run_dir, stage))
        else:
            zone = attributes["failure_mode"] > 0
            counts = {"failed_area_m2": area(h["failed"]),
                      "tension_area_m2": area(h["failed_tension"]),
                      "shear_area_m2": area(h["failed_shear"])}
        depth, reach_left, reach_right = outline(points, attributes, BOTTOMS[k], zone)
        speed = np.linalg.norm(attributes["velocity"][:, :2], axis=1).max()
        rows.append({"spacing_m": spacing, "stage": stage, **counts,
                     "depth_below_bottom_m": round(depth, 3),
                     "reach_behind_left_wall_m": round(reach_left, 3),
                     "reach_behind_right_wall_m": round(reach_right, 3),
                     "kinetic_energy_J_per_m": float(h["kinetic_energy"]),
                     "largest_speed_m_s": round(float(speed), 5),
                     "status": "ended" if ended else f"fault at {float(h['time']):.2f} s"})
        if not ended:
            break
    return rows


def profile_extremes(run_dir, stage):
    """The surface's largest settlement and the walls' largest deflection since the balance
    at the stage's end (mm), from profiles.csv."""
    with open(os.path.join(run_dir, "profiles.csv")) as f:
        mine = [r for r in csv.DictReader(f) if r["stage"] == stage]
    settle = max([-float(r["uy_since_reference"]) for r in mine if r["profile"] == "surface"]
                 or [0.0])
    walls = [abs(float(r["ux_since_reference"])) for r in mine if r["profile"] != "surface"]
    return {"settlement_mm": round(1e3 * settle, 2),
            "wall_deflection_mm": round(1e3 * max(walls), 2) if walls else float("nan")}


# The displacements the figure follows: (point, component, label).
TRACKED = [("bottom", 1, "pit bottom's heave"), ("left wall face at 70 m", 0, "left wall's top, ux"),
           ("surface 5 m behind left", 1, "surface 5 m behind the left wall, uy")]


def read_rows(path):
    if not os.path.exists(path):
        return []
    with open(path) as f:
        return list(csv.DictReader(f))


def displacement_errors(rows):
    """{label: {stage: [(dx, error against the FE)]}} of the tracked points: how much more (or
    less) the SPH moves than the FE, (|SPH| - |FE|) / |FE|."""
    out = {}
    for point, component, label in TRACKED:
        for r in rows:
            stage = r["stage"]
            bottom = f"bottom centre at {BOTTOMS[int(stage.split()[-1]) - 1]:g} m"
            if r["point"] != (bottom if point == "bottom" else point):
                continue
            fe = float(r[("fe_ux_mm", "fe_uy_mm")[component]])
            sph = float(r[("sph_ux_mm", "sph_uy_mm")[component]])
            out.setdefault(label, {}).setdefault(stage, []).append(
                (float(r["spacing_m"]), (abs(sph) - abs(fe)) / abs(fe)))
    return out


def save_figure(fig, title, path, dpi, fontsize=10):
    """The suptitle, the layout and the file; the figure closed."""
    import matplotlib.pyplot as plt
    fig.suptitle(title, fontsize=fontsize)
    fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    plt.close(fig)


def mark_faults(ax, points, colour):
    """An x on each (x, value, status) point whose run stopped with a numerical fault."""
    for x, v, status in points:
        if status != "ended":
            ax.plot(x, v, "x", ms=10, color=colour)


def figure(out_dir):
    """pit_resolution.png: one panel per answer against dx, a line per stage."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    errors = displacement_errors([r for r in read_rows(
        os.path.join(out_dir, "pit_resolution_displacements.csv")) if r.get("run", "elastic") == "elastic"])
    zones = [("mark", "failed_area_m2", "failure mark: failed area (m$^2$)"),
             ("mark_ramp", "failed_area_m2", "failure mark, ramp release: failed area (m$^2$)"),
             ("plastic", "plastic_zone_area_m2", "mohr_coulomb: plastic zone, strain > 0.5 % (m$^2$)"),
             ("plastic_corrected", "plastic_zone_area_m2",
              "mohr_coulomb, corrected formulation: plastic zone (m$^2$)"),
             ("plastic", "wall_deflection_mm", "mohr_coulomb: largest wall deflection (mm)")]
    panels = [(label, errors[label]) for _, _, label in TRACKED if label in errors]
    panels += [(title, (kind, key)) for kind, key, title in zones
               if read_rows(os.path.join(out_dir, f"pit_resolution_{kind}.csv"))]
    if not panels:
        return
    columns = 3
    rows = (len(panels) + columns - 1) // columns
    fig, axes = plt.subplots(rows, columns, figsize=(5 * columns, 3.8 * rows), squeeze=False)
    for ax, (title, data) in zip(axes.flat, panels):
        if isinstance(data, dict):
            for stage, points in sorted(data.items()):
                dx, e = zip(*sorted(points))
                ax.plot(dx, [100 * v for v in e], "-o", ms=4, label=stage.replace("excavate ", ""))
            ax.axhline(0, color="0.5", lw=0.8)
            ax.set_ylabel("|SPH| against |FE| (%)")
            title = "elastic: " + title
        else:
            kind, key = data
            table = read_rows(os.path.join(out_dir, f"pit_resolution_{kind}.csv"))
            for stage in sorted({r["stage"] for r in table}):
                points = sorted((float(r["spacing_m"]), float(r[key]), r["status"])
                                for r in table if r["stage"] == stage)
                dx, value, status = zip(*points)
                line, = ax.plot(dx, value, "-o", ms=4, label=stage.replace("excavate ", ""))
                mark_faults(ax, points, line.get_color())
        ax.set_xscale("log")
        ax.minorticks_off()
        spacings = sorted({float(t) for line in ax.get_lines() for t in line.get_xdata()
                           if line.get_marker() == "o"})
        ax.set_xticks(spacings, [f"{t:g}" for t in spacings])
        ax.invert_xaxis()
        ax.set_xlabel("particle spacing dx (m)")
        ax.set_title(title, fontsize=10)
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=7)
    for ax in list(axes.flat)[len(panels):]:
        ax.axis("off")
    save_figure(fig, "pit_walls, E_R/E_F = 10, against the particle spacing (x: the run stopped "
                "with a numerical fault; its last good state)",
                os.path.join(out_dir, "pit_resolution.png"), 100, fontsize=11)


def worst_errors(rows):
    """{(run, dx): the largest |error| over the tracked points and the four parts}."""
    out = {}
    for run in {r.get("run", "elastic") for r in rows}:
        mine = [r for r in rows if r.get("run", "elastic") == run]
        for label, stages in displacement_errors(mine).items():
            for points in stages.values():
                for dx, e in points:
                    out[(run, dx)] = max(out.get((run, dx), 0.0), abs(e))
    return out


def front(points):
    """The points (cost, error, ...) no other point beats in both."""
    return [p for p in points
            if not any(q[0] <= p[0] and q[1] <= p[1] and q[:2] != p[:2] for q in points)]


NAMES = {"elastic": "paper", "elastic_corrected": "corrected", "elastic_h1.2": "paper, h/dx 1.2",
         "elastic_float": "paper, float", "plastic": "paper", "plastic_corrected": "corrected",
         "plastic_float": "paper, float"}
# The recommendation (cases/pit_walls_converged.toml): the corrected formulation at 0.5 m.
RECOMMENDED = {("elastic_corrected", 0.5), ("plastic_corrected", 0.5)}
ELASTIC_STUDY = "elastic pit at rest: largest displacement error against the FE (%)"


def cost_points(out_dir):
    """[(study, [(wall s, error %, label, kind, dx)])]: the elastic displacements' largest
    error against the FE, and the plastic zone's largest change against the same
    formulation's finest run after parts 2-4 (part 1's zone is a few particles)."""
    studies = []
    errors = worst_errors(read_rows(os.path.join(out_dir, "pit_resolution_displacements.csv")))
    elastic = [(summary(os.path.join(out_dir, f"{run}_{dx:g}"))["wall_seconds"], 100 * e,
                f"{NAMES.get(run, run)}, dx {dx:g}", run, dx)
               for (run, dx), e in sorted(errors.items())]
    if elastic:
        studies.append((ELASTIC_STUDY, elastic))
    points = []
    for kind in PLASTIC_KINDS:
        # Each formulation against its own finest run; float against double's.
        reference = "plastic_corrected" if kind == "plastic_corrected" else "plastic"
        ref_rows = read_rows(os.path.join(out_dir, f"pit_resolution_{reference}.csv"))
        rows = read_rows(os.path.join(out_dir, f"pit_resolution_{kind}.csv"))
        if not ref_rows or not rows:
            continue
        finest = min(float(r["spacing_m"]) for r in ref_rows)
        ref = {r["stage"]: float(r["plastic_zone_area_m2"]) for r in ref_rows
               if float(r["spacing_m"]) == finest}
        for dx in sorted({float(r["spacing_m"]) for r in rows}):
            if kind == reference and dx == finest:
                continue
            change = max(abs(float(r["plastic_zone_area_m2"]) / ref[r["stage"]] - 1)
                         for r in rows if float(r["spacing_m"]) == dx and
                         r["stage"] != "excavate part 1" and r["stage"] in ref)
            cost = summary(os.path.join(out_dir, f"{kind}_{dx:g}"))["wall_seconds"]
            points.append((cost, 100 * change, f"{NAMES.get(kind, kind)}, dx {dx:g}", kind, dx))
    if points:
        studies.append(("plastic pit: plastic zone's largest change against the same "
                        "formulation's finest run (%, parts 2-4)", points))
    return studies


def write_costs(out_dir, studies):
    """pit_resolution_cost.csv: a row per setting and study (run_study.py's pit panel)."""
    rows = [{"study": "elastic displacements" if title == ELASTIC_STUDY else "plastic zone",
             "setting": label, "kind": kind, "spacing_m": dx, "wall_seconds": round(cost, 1),
             "error_percent": round(error, 2),
             "recommended": (kind, dx) in RECOMMENDED}
            for title, points in studies for cost, error, label, kind, dx in points]
    if rows:
        write(os.path.join(out_dir, "pit_resolution_cost.csv"), rows)


def pareto(out_dir):
    """pit_resolution_pareto.png: each setting's error against its wall time, the front
    marked, the recommendation ringed."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    panels = [(title, [p[:3] for p in points], {p[2] for p in points if p[3:] in RECOMMENDED})
              for title, points in cost_points(out_dir)]
    if not panels:
        return
    fig, axes = plt.subplots(1, len(panels), figsize=(6.5 * len(panels), 4.5), squeeze=False)
    for ax, (title, points, recommended) in zip(axes[0], panels):
        on_front = front(points)
        for cost, error, label in points:
            marker = "o" if (cost, error, label) in on_front else "s"
            ax.plot(cost, error, marker, ms=7, color="C0" if marker == "o" else "0.6")
            if label in recommended:
                ax.plot(cost, error, "o", ms=15, mfc="none", mec="C3", mew=1.5,
                        label="recommended (pit_walls_converged.toml)")
            ax.annotate(label, (cost, error), textcoords="offset points", xytext=(6, 4),
                        fontsize=8)
        line = sorted(on_front)
        ax.plot([p[0] for p in line], [p[1] for p in line], "-", color="C0", lw=1,
                label="the front (no setting is both cheaper and closer)")
        ax.set_xscale("log")
        ax.set_xlabel("wall time, one thread (s)")
        ax.set_title(title, fontsize=9)
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=8)
    save_figure(fig, "pit_walls, E_R/E_F = 10: what each setting costs and how close it comes",
                os.path.join(out_dir, "pit_resolution_pareto.png"), 100)


def zone_maps(out_dir, kind, spacings):
    """pit_resolution_KIND_zones.png: the failed (or plastic) particles after the last part
    that every spacing's run ended, one panel per spacing, the pit's surroundings only."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    runs = [(dx, os.path.join(out_dir, f"{kind}_{dx:g}")) for dx in spacings]
    runs = [(dx, d) for dx, d in runs if os.path.exists(os.path.join(d, "summary.json"))]
    if not runs:
        return
    ended = [stage_ends(d)[1] for _, d in runs]
    common = [f"excavate part {k + 1}" for k in range(len(PARTS))
              if all(f"excavate part {k + 1}" in files for files in ended)]
    if not common:
        return
    stage = common[-1]
    fig, axes = plt.subplots(len(runs), 1, figsize=(11, 2.6 * len(runs)), squeeze=False)
    for ax, (dx, d), files in zip(axes[:, 0], runs, ended):
        points, a = read_frame(d, files[stage])
        x, y = points[:, 0], points[:, 1]
        size = 40 * dx ** 2
        ax.scatter(x, y, s=size, c="0.88", lw=0)
        ax.scatter(x[a["material"] == 1], y[a["material"] == 1], s=size, c="g", lw=0)
        if "plastic_shear_strain" in a:
            zone = a["plastic_shear_strain"] > PLASTIC_ZONE_STRAIN
            ax.scatter(x[zone], y[zone], s=size, c="r", lw=0, label="plastic strain > 0.5 %")
        else:
            for mode, colour, name in ((1, "b", "tension"), (2, "r", "shear")):
                pick = a["failure_mode"] == mode
                ax.scatter(x[pick], y[pick], s=size, c=colour, lw=0, label=name)
        ax.set_xlim(20, 160)
        ax.set_ylim(30, 71)
        ax.set_aspect("equal")
        ax.set_title(f"dx = {dx:g} m", fontsize=9)
        ax.legend(fontsize=7, loc="lower left", markerscale=5 / size ** 0.5)
    save_figure(fig, f"pit_walls, {kind}, E_R/E_F = 10: after {stage} (walls green)",
                os.path.join(out_dir, f"pit_resolution_{kind}_zones.png"), 90)


def write(path, rows):
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)


def main(argv):
    parser = argparse.ArgumentParser()
    parser.add_argument("out")
    parser.add_argument("--spacings", default="1.0,0.5,0.35")
    parser.add_argument("--runs", default="elastic,mark,mark_ramp,plastic")
    parser.add_argument("--binary", default=os.path.join(ROOT, "build", "release", "apps", "iksph"))
    parser.add_argument("--float-binary",
                        default=os.path.join(ROOT, "build", "release-float", "apps", "iksph"))
    parser.add_argument("--threads", default="1")
    args = parser.parse_args(argv)
    spacings = [float(s) for s in args.spacings.split(",")]
    # KIND or KIND:DX+DX..., the latter at those spacings only
    kinds = [(item.split(":")[0], [float(v) for v in item.split(":")[1].split("+")]
              if ":" in item else spacings) for item in args.runs.split(",")]
    os.makedirs(args.out, exist_ok=True)
    displacements, zones = [], {}
    for kind, kind_spacings in kinds:
        for spacing in kind_spacings:
            run_dir = os.path.join(args.out, f"{kind}_{spacing:g}")
            run({"double": args.binary, "_float": args.float_binary}, kind, spacing, run_dir,
                args.threads)
            s = summary(run_dir)
            print(f"{kind} dx = {spacing:g} m: {s['particles']} particles, {s['steps']} steps, "
                  f"{s['wall_seconds']:.0f} s on {s['threads']} thread(s), {s['status']}",
                  flush=True)
            if split_kind(kind)[0] == "elastic":
                displacements += [dict(r, run=kind) for r in displacement_rows(run_dir, spacing)]
            else:
                zones.setdefault(kind, []).extend(failed_rows(run_dir, spacing))
    if displacements:
        write(os.path.join(args.out, "pit_resolution_displacements.csv"), displacements)
    for kind, rows in zones.items():
        write(os.path.join(args.out, f"pit_resolution_{kind}.csv"), rows)
        for r in rows:
            print(", ".join(f"{k} {v}" for k, v in r.items()))
    figure(args.out)
    write_costs(args.out, cost_points(args.out))
    pareto(args.out)
    for kind in zones:
        zone_maps(args.out, kind, spacings)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
