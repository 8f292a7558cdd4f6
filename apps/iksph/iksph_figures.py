#!/usr/bin/python3
"""Figures of an iksph results folder: the fields of the last frame (maximum principal stress,
velocity, the failure mark or the plastic strain where the run has them), the failure mechanism
at each stage's end, the walls' deflection and the ground surface's settlement per stage (from
profiles.csv), and the energy history. Usage: iksph_figures.py RESULTS_DIR; with --sweep DIR
the damage count of a sweep, with --safety DIR the factor of safety's search and mechanism."""
import csv
import json
import os
import sys
import xml.etree.ElementTree as ET

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import vtk  # noqa: E402
from vtk.util.numpy_support import vtk_to_numpy  # noqa: E402


def read_frame(path):
    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(path)
    reader.Update()
    grid = reader.GetOutput()
    data = grid.GetPointData()
    arrays = {data.GetArrayName(k): vtk_to_numpy(data.GetArray(k)) for k in range(data.GetNumberOfArrays())}
    return vtk_to_numpy(grid.GetPoints().GetData()), arrays


def frames(results):
    tree = ET.parse(os.path.join(results, "particles.pvd"))
    return [(float(d.get("timestep")), os.path.join(results, d.get("file"))) for d in tree.iter("DataSet")]


def field_panel(ax, points, values, title, label, cmap):
    marker = max(0.5, 2.0e4 / max(len(points), 1))
    # The colour range of the 1st to 99th percentile: one extreme particle (a wall tip, a
    # corner) must not wash the field out.
    low, high = np.percentile(values, [1, 99]) if len(values) else (0, 1)
    if high <= low:
        low, high = low - 1, high + 1
    sc = ax.scatter(points[:, 0], points[:, 1], c=values, s=marker, cmap=cmap, linewidths=0,
                    vmin=low, vmax=high)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(title)
    plt.colorbar(sc, ax=ax, label=label, shrink=0.8)


def failure_panel(ax, points, arrays, title):
    """Intact particles grey, failed ones by mode (tension red, shear blue), walls green."""
    marker = max(0.3, 1.5e4 / len(points))
    ax.scatter(points[:, 0], points[:, 1], c="0.82", s=marker, linewidths=0)
    for value, colour, label in ((1, "tab:red", "tension"), (2, "tab:blue", "shear")):
        hit = arrays["failure_mode"] == value
        ax.scatter(points[hit, 0], points[hit, 1], c=colour, s=3 * marker, linewidths=0,
                   label=f"{label} ({int(hit.sum())})")
    wall = arrays["role"] == 1
    if wall.any():
        ax.scatter(points[wall, 0], points[wall, 1], c="tab:green", s=marker, linewidths=0, label="wall")
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(title)
    ax.legend(loc="lower left", fontsize=8, markerscale=3)


PLASTIC = "plastic_shear_strain"


def plastic_panel(ax, points, arrays, title):
    """Accumulated plastic shear strain; particles that never yielded grey, walls green."""
    marker = max(0.3, 1.5e4 / len(points))
    strain = arrays[PLASTIC]
    ax.scatter(points[:, 0], points[:, 1], c="0.82", s=marker, linewidths=0)
    yielded = strain > 0
    high = max(np.percentile(strain[yielded], 99), 1e-12) if yielded.any() else 1.0
    sc = ax.scatter(points[yielded, 0], points[yielded, 1], c=strain[yielded], s=2 * marker,
                    cmap="inferno_r", vmin=0, vmax=high, linewidths=0)
    # A colour bar even where nothing yielded, so that every stage's panel has the same width.
    plt.colorbar(sc, ax=ax, label=f"plastic shear strain ({int(yielded.sum())} yielded)", shrink=0.8)
    wall = arrays["role"] == 1
    if wall.any():
        ax.scatter(points[wall, 0], points[wall, 1], c="tab:green", s=marker, linewidths=0)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(title)


def mechanism_panel(ax, points, arrays, title):
    """The failure mark's failed particles, or where the soil has yielded."""
    if "eta" in arrays:
        failure_panel(ax, points, arrays, "failed particles" + title)
    else:
        plastic_panel(ax, points, arrays, "plastic strain" + title)


def plot_fields(results, name, time, path):
    points, arrays = read_frame(path)
    panels = [("max_principal_stress", "maximum principal stress", "Pa (tension +)", "coolwarm")]
    speed = np.linalg.norm(arrays["velocity"], axis=1)
    has_mechanism = "eta" in arrays or PLASTIC in arrays
    count = 3 if has_mechanism else 2
    fig, axes = plt.subplots(count, 1, figsize=(9, 3.6 * count))
    field_panel(axes[0], points, arrays[panels[0][0]], f"{name}: {panels[0][1]}, t = {time:.4g} s", panels[0][2], panels[0][3])
    field_panel(axes[1], points, speed, f"{name}: speed, t = {time:.4g} s", "m/s", "viridis")
    if has_mechanism:
        mechanism_panel(axes[2], points, arrays, f", {name}, t = {time:.4g} s")
    fig.tight_layout()
    fig.savefig(os.path.join(results, "fields.png"), dpi=110)
    plt.close(fig)


def plot_history(results, name):
    path = os.path.join(results, "history.csv")
    with open(path) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        return
    t = np.array([float(r["time"]) for r in rows])
    fig, ax = plt.subplots(figsize=(8, 4))
    ax.plot(t, [float(r["kinetic_energy"]) for r in rows], label="kinetic")
    if any(float(r["internal_energy"]) != 0 for r in rows):
        ax.plot(t, [float(r["internal_energy"]) for r in rows], label="internal")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("energy (J per m of depth in 2D)")
    ax.set_title(f"{name}: energy history")
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(results, "history.png"), dpi=110)
    plt.close(fig)


def plot_reactions(results, name):
    """reactions.png: the force on each body that reports it against its displacement along
    the force's larger component (a footing's load-settlement curve)."""
    with open(os.path.join(results, "history.csv")) as f:
        reader = csv.DictReader(f)
        rows = list(reader)
    bodies = [c[: -len(".force_x")] for c in reader.fieldnames or [] if c.endswith(".force_x")]
    if not rows or not bodies:
        return
    fig, axes = plt.subplots(1, len(bodies), figsize=(6 * len(bodies), 4), squeeze=False)
    for ax, body in zip(axes[0], bodies):
        last = rows[-1]
        axis = max("xyz"[: sum(c.startswith(body + ".force_") for c in last)],
                   key=lambda a: abs(float(last[f"{body}.force_{a}"])))
        u = [-float(r[f"{body}.displacement_{axis}"]) * 1000 for r in rows]
        force = [float(r[f"{body}.force_{axis}"]) / 1000 for r in rows]
        ax.plot(u, force)
        ax.set_xlabel(f"-u_{axis} of {body} (mm)")
        ax.set_ylabel(f"force_{axis} on {body} (kN per m in 2D)")
        ax.set_title(f"{name}: {body}")
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(results, "reactions.png"), dpi=110)
    plt.close(fig)


def plot_failure_by_stage(results, name):
    """The failure zone at the end of each stage (the source's Fig. 8 and 9)."""
    index = os.path.join(results, "frames.csv")
    if not os.path.exists(index):
        return
    with open(index) as f:
        ends = [r for r in csv.DictReader(f) if r["stage_end"] and r["stage_end"] != "start"]
    if not ends:
        return
    frames_read = [(r, *read_frame(os.path.join(results, r["file"]))) for r in ends]
    if "eta" not in frames_read[0][2] and PLASTIC not in frames_read[0][2]:
        return
    fig, axes = plt.subplots(len(frames_read), 1, figsize=(10, 2.6 * len(frames_read)), squeeze=False)
    for ax, (row, points, arrays) in zip(axes[:, 0], frames_read):
        mechanism_panel(ax, points, arrays, f" after '{row['stage_end']}' (step {row['step']})")
    fig.tight_layout()
    fig.savefig(os.path.join(results, "failure_by_stage.png"), dpi=110)
    plt.close(fig)


def read_profiles(results):
    path = os.path.join(results, "profiles.csv")
    if not os.path.exists(path):
        return []
    with open(path) as f:
        return list(csv.DictReader(f))


def profile_axes(rows, stages, title, faded=()):
    """Wall deflection (ux against height) and the surface's settlement (uy against x), since
    the reference stage's end, one line per stage; `faded` stages drawn light for context."""
    walls = sorted({r["profile"] for r in rows if r["profile"] != "surface"})
    fig, (left, right) = plt.subplots(1, 2, figsize=(12, 4.8), gridspec_kw={"width_ratios": [1, 2]})
    colours = plt.cm.viridis(np.linspace(0, 0.9, max(len(stages), 1)))
    styles = ["-", "--", ":", "-."]
    for k, stage in enumerate(stages):
        light = stage in faded
        kw = {"color": "0.75" if light else colours[k], "lw": 1 if light else 1.8}
        for w, wall in enumerate(walls):
            pts = sorted((float(r["along"]), 1e3 * float(r["ux_since_reference"])) for r in rows
                         if r["stage"] == stage and r["profile"] == wall)
            if pts:
                left.plot([p[1] for p in pts], [p[0] for p in pts], styles[w % 4],
                          label=None if light else f"{stage}, {wall}", **kw)
        pts = sorted((float(r["along"]), 1e3 * float(r["uy_since_reference"])) for r in rows
                     if r["stage"] == stage and r["profile"] == "surface")
        if pts:
            right.plot([p[0] for p in pts], [p[1] for p in pts], label=None if light else stage, **kw)
    reference = rows[0]["reference"]
    left.set_xlabel(f"ux since '{reference}' (mm, + to the right)")
    left.set_ylabel("height as laid (m)")
    left.set_title("wall deflection")
    left.axvline(0, color="0.5", lw=0.6)
    right.set_xlabel("x (m)")
    right.set_ylabel(f"uy since '{reference}' (mm, + up)")
    right.set_title("ground surface: settlement behind the walls, heave of the floor")
    right.axhline(0, color="0.5", lw=0.6)
    for ax in (left, right):
        ax.grid(alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=7)
    fig.suptitle(title)
    fig.tight_layout()
    return fig


def plot_profiles(results, name):
    """profiles.png (every stage) and profiles_NN.png (each stage, the earlier ones light)."""
    rows = read_profiles(results)
    if not rows:
        return
    stages = list(dict.fromkeys(r["stage"] for r in rows))
    fig = profile_axes(rows, stages, f"{name}: displacement profiles at each stage's end")
    fig.savefig(os.path.join(results, "profiles.png"), dpi=110)
    plt.close(fig)
    for k, stage in enumerate(stages):
        fig = profile_axes(rows, stages[:k + 1], f"{name}: displacement profiles after '{stage}'",
                           faded=stages[:k])
        fig.savefig(os.path.join(results, f"profiles_{k:02d}.png"), dpi=90)
        plt.close(fig)


def plot_sweep(folder):
    """Damage count against the varied value (the source's Fig. 10)."""
    with open(os.path.join(folder, "sweep.csv")) as f:
        rows = [r for r in csv.DictReader(f) if r["failed"]]
    if not rows:
        return
    try:
        rows.sort(key=lambda r: float(r["value"]))
        x = [float(r["value"]) for r in rows]
    except ValueError:
        x = list(range(len(rows)))
    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.plot(x, [int(r["failed"]) for r in rows], "o-", label="all")
    for mode in ("tension", "shear"):
        ax.plot(x, [int(r["failed_" + mode] or 0) for r in rows], "s--", label=mode)
    ax.set_xlabel(rows[0]["key"])
    ax.set_ylabel("damage count (failed particles)")
    ax.set_title(f"damage count against {rows[0]['key']}")
    if len(x) == len(rows) and not isinstance(x[0], int):
        ax.set_xticks(x)
    ax.legend()
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(folder, "damage_count.png"), dpi=110)
    plt.close(fig)


def trial_mechanism(axes, folder, trial, title):
    """What the trial moved and where it yielded: the displacement and the plastic shear
    strain gained since the trial began, per particle (matched by id between the trial's first
    and last frame), on the soil as the trial left it."""
    listed = frames(os.path.join(folder, trial["folder"]))
    (_, first), (_, last) = listed[0], listed[-1]
    p0, a0 = read_frame(first)
    p1, a1 = read_frame(last)
    start = {int(i): k for k, i in enumerate(a0["id"])}
    index = np.array([start.get(int(i), -1) for i in a1["id"]])
    kept = index >= 0
    moved = np.zeros(len(p1))
    moved[kept] = np.linalg.norm(p1[kept, :2] - p0[index[kept], :2], axis=1)
    panels = [(moved, "displacement in the trial (m)", "magma_r")]
    if PLASTIC in a1:
        gained = np.zeros(len(p1))
        gained[kept] = a1[PLASTIC][kept] - a0[PLASTIC][index[kept]]
        panels.append((gained, "plastic shear strain gained in the trial", "inferno_r"))
    marker = max(0.3, 1.5e4 / max(len(p1), 1))
    for ax, (values, label, cmap) in zip(axes, panels):
        sc = ax.scatter(p1[:, 0], p1[:, 1], c=values, s=marker * 2, cmap=cmap, linewidths=0,
                        vmin=0, vmax=max(np.percentile(values, 99.5), 1e-12))
        plt.colorbar(sc, ax=ax, label=label, shrink=0.8)
        ax.set_aspect("equal")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        ax.set_title(title)
    for ax in axes[len(panels):]:
        ax.axis("off")


def plot_safety(folder):
    """Per stage: the largest trial displacement against the factor, the bracket shaded, and
    the mechanism of the first trial that failed (its displacement and plastic strain)."""
    with open(os.path.join(folder, "safety.json")) as f:
        result = json.load(f)
    stages = result["stages"]
    fig, axes = plt.subplots(len(stages), 3, figsize=(19, 4.2 * len(stages)), squeeze=False,
                             gridspec_kw={"width_ratios": [1, 1.6, 1.6]})
    for row, stage in zip(axes, stages):
        limit = stage.get("displacement_limit", result["criteria"]["displacement_limit"])
        trials = stage["trials"]
        stood = [t for t in trials if t["verdict"] == "stood"]
        failed = [t for t in trials if t["verdict"] == "failed"]
        ax = row[0]
        if stage["factor"] is None:  # it did not come to rest at full strength: no trials
            state = stage["start_state"].replace(" (", "\n(").replace(", the", ",\nthe")
            ax.text(0.5, 0.5, f"after '{stage['stage']}':\nfails at full strength, F < 1\n\n"
                    f"{state}", ha="center", va="center", fontsize=9, transform=ax.transAxes)
            ax.axis("off")
            trial_mechanism(row[1:], folder, {"folder": "base"},
                            "the base run at full strength, from its start to its end "
                            "(the last stage searched)")
            continue
        low, high = stage["bracket"]
        ax.axvspan(low, high, color="tab:orange", alpha=0.25, label=f"bracket {low:.4g}-{high:.4g}")
        for group, style, label in ((stood, "o", "stood"), (failed, "x", "failed")):
            ax.semilogy([t["factor"] for t in group],
                        [max(t["largest_control_displacement"], 1e-9) for t in group], style,
                        color="tab:green" if label == "stood" else "tab:red", label=label, ms=7)
        if limit is not None:  # None: a base folder of a version that did not write it
            ax.axhline(limit, color="0.4", ls="--", lw=1, label=f"limit {limit:.3g} m")
        ax.set_xlabel("strength reduction factor F")
        ax.set_ylabel("control displacement in the trial (m)")
        ax.set_title(f"{result['scene']}, after '{stage['stage']}': F = {stage['factor']:.4g}")
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3, which="both")
        first_failed = min(failed, key=lambda t: t["factor"]) if failed else None
        if first_failed:
            trial_mechanism(row[1:], folder, first_failed,
                            f"the first trial that failed, F = {first_failed['factor']:.4g}")
        else:
            for ax in row[1:]:
                ax.axis("off")
    fig.tight_layout()
    fig.savefig(os.path.join(folder, "safety.png"), dpi=110)
    plt.close(fig)


def main():
    if sys.argv[1] == "--sweep":
        plot_sweep(sys.argv[2])
        return
    if sys.argv[1] == "--safety":
        plot_safety(sys.argv[2])
        return
    results = sys.argv[1]
    with open(os.path.join(results, "summary.json")) as f:
        name = json.load(f)["scene"]
    listed = frames(results)
    if listed:
        time, path = listed[-1]
        plot_fields(results, name, time, path)
    plot_history(results, name)
    plot_reactions(results, name)
    plot_failure_by_stage(results, name)
    plot_profiles(results, name)


if __name__ == "__main__":
    main()
