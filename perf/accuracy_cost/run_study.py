#!/usr/bin/python3
"""What accuracy costs in time: the verification cases with exact answers, and the crack plate
against its finite-element reference, run with one accuracy setting changed at a time.

usage: run_study.py IKSPH_BINARY OUT_DIR [--quick] [--float FLOAT_BINARY] [--only VARIED,...]
                    [--cases CASE,...] [--merge CSV]
       run_study.py --replot OUT_DIR      (the figure again from OUT_DIR/accuracy_cost.csv)

For each run: the error against the reference and the wall time of `iksph run` on one thread.
Writes OUT_DIR/accuracy_cost.csv and OUT_DIR/accuracy_cost.png (error against time, log-log,
each case's Pareto front joined; its first panel is the pit's, from pit_resolution.py's
perf/accuracy_cost/pit_resolution_cost.csv, the recommended setting ringed), and prints the observed convergence orders. --quick runs
the coarsest levels only (a smoke test of the script itself). --float names a build that
computes in float (`cmake --preset release-float && cmake --build --preset release-float`):
each case's spacing levels are run with it too. --only runs the named dimensions alone
(e.g. `--only formulation`), --cases the named cases alone; --merge keeps the rows of an earlier CSV that this run does not
redo, so that one dimension can be added to a study without running it all again.

Cases and their errors (each is relative, so the cases share one axis):
- geostatic: cases/geostatic_column.toml. RMS of sigma_yy - (-rho g depth) over the particles
  more than 3h from every boundary, over rho g H. Reference: the exact geostatic state.
- wave: cases/elastic_bar.toml, a laterally confined bar hitting a fixed wall at 0.1 m/s. The
  compression front's position at t = 0.025 s (where the bar's velocity has fallen half way)
  against c_P t, c_P = sqrt((K + 4G/3) / rho). Reference: the exact front.
- cantilever: cases/cantilever_plate.toml, 0.3 s (about one period). The period, twice the
  time between the first two minima of the kinetic energy (at the extreme deflections), against
  the plane-strain thin-plate period 0.254 s. Reference: the beam theory of the scene's
  comment; at these resolutions the error is mostly the method's (cases/README.md).
- crack_plate: cases/crack_plate.toml. The largest |SPH - FE| of sigma_1 and sigma_2 over P
  more than 0.15 m from both tips, on the lines through the tips and along the normal.
  Reference: CalculiX (cases/reference/crack_plate). Spacing is not varied: the profile reader
  and the smoothed reference are for dx = 0.01.
- plate_hole: cases/plate_hole.toml, a = 10 and 20 dx. The hoop stress of the first row's
  particles at the hole's poles against the FE value at their points
  (tests/verification/compare_plate_hole.py). Reference: CalculiX (cases/reference/plate_hole).
Settings varied, one at a time from each scene's own: spacing (three levels), h/dx (1.2,
1.5, 2.0), the CFL number (0.1, 0.2, 0.3), the formulation (`corrected` at each spacing; the
cantilever with `hourglass` in place of the artificial stress, the crack plate with three held
fixed layers: what each needs with it, cases/README.md); and, with --float, the precision.
"""
import csv
import json
import math
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "apps", "iksph"))
sys.path.insert(0, os.path.join(ROOT, "tests", "verification"))
from iksph_results import last_frame  # noqa: E402

G = 9.81


def run(binary, scene, overrides, out):
    command = [binary, "run", os.path.join(ROOT, "cases", scene), "--out", out, "--quiet",
               "--no-figures", "--threads", "1"]
    for o in overrides:
        command += ["--set", o]
    start = time.perf_counter()
    subprocess.run(command, check=True, stdout=subprocess.DEVNULL)
    wall = time.perf_counter() - start
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    return wall, summary


def geostatic_error(out, spacing, ratio):
    points, arrays = last_frame(out)
    h = ratio * spacing
    x, y = points[:, 0], points[:, 1]
    inside = ((arrays["role"] == 0) & (x > 3 * h) & (x < 0.6 - 3 * h) & (y > 3 * h) &
              (y < 1.0 - 3 * h))
    reference = -1000.0 * G * (1.0 - y[inside])
    error = arrays["stress"][inside, 1] - reference
    return math.sqrt(np.mean(error ** 2)) / (1000.0 * G * 1.0)


def wave_error(out, spacing, ratio):
    points, arrays = last_frame(out)
    e, nu, rho, t = 1.0e6, 0.3, 1000.0, 0.025
    k, g = e / (3 * (1 - 2 * nu)), e / (2 * (1 + nu))
    front = math.sqrt((k + 4 * g / 3) / rho) * t
    bar = (arrays["role"] == 0) & (points[:, 0] > 0)
    x, vx = points[bar, 0], arrays["velocity"][bar, 0]
    bins = np.round(x / spacing).astype(int)
    centres = np.array([x[bins == b].mean() for b in np.unique(bins)])
    speeds = np.array([vx[bins == b].mean() for b in np.unique(bins)])
    # The first lattice column, from the wall, still moving faster than half the impact speed.
    k_front = np.argmax(speeds < -0.05)
    a, b = k_front - 1, k_front
    x_half = centres[a] + (centres[b] - centres[a]) * (-0.05 - speeds[a]) / (speeds[b] - speeds[a])
    return abs(x_half - front) / front


CANTILEVER_PERIOD = 0.254  # s, plane-strain thin plate (cases/cantilever_plate.toml)


def cantilever_error(out, spacing, ratio):
    with open(os.path.join(out, "history.csv")) as f:
        rows = list(csv.DictReader(f))
    t = np.array([float(r["time"]) for r in rows])
    k = np.array([float(r["kinetic_energy"]) for r in rows])
    # Minima at rest, not the ripples of the first steps: below 1 % of the largest energy.
    low = k < 0.01 * k.max()
    minima = [i for i in range(1, len(k) - 1) if low[i] and k[i] < k[i - 1] and k[i] <= k[i + 1]]
    if len(minima) < 2:
        raise RuntimeError(f"{out}: fewer than two rests of the plate in its history")

    def refined(i):  # the parabola's vertex through three samples
        (t0, t1, t2), (k0, k1, k2) = t[i - 1:i + 2], k[i - 1:i + 2]
        d = (t1 - t0) * (k1 - k2) - (t1 - t2) * (k1 - k0)
        num = (t1 - t0) ** 2 * (k1 - k2) - (t1 - t2) ** 2 * (k1 - k0)
        return t1 - 0.5 * num / d if d != 0 else t1

    period = 2 * (refined(minima[1]) - refined(minima[0]))
    return abs(period - CANTILEVER_PERIOD) / CANTILEVER_PERIOD


def crack_plate_error(out, spacing, ratio):
    import compare_crack_plate as cp
    points, arrays = last_frame(out)
    worst = 0.0
    for name, (key, direction) in cp.LINES.items():
        sph = cp.sph_profile(points[:, :2], arrays, direction)
        fe = cp.fe_profile(os.path.join(ROOT, "cases", "reference", "crack_plate"), name, key)
        far = np.abs(sph[:, 0]) >= 0.15
        for c in (1, 2):
            error = np.abs(sph[far, c] - np.interp(sph[far, 0], fe[:, 0], fe[:, c]))
            worst = max(worst, error.max() / cp.PRESSURE)
    return worst


def plate_hole_error(out, spacing, ratio):
    import compare_plate_hole as ph
    result = ph.compare(out, os.path.join(ROOT, "cases", "reference", "plate_hole"), spacing)
    if result is None:
        raise RuntimeError(f"{out}: not the plate's first-row particles")
    return abs(result["point"]["pole"]["error"])


CASES = {
    # case: scene, its spacing, levels of spacing, error function, extra overrides per spacing
    "geostatic": ("geostatic_column.toml", 0.02, [0.04, 0.02, 0.01], geostatic_error),
    "wave": ("elastic_bar.toml", 0.01, [0.01, 0.005, 0.0025], wave_error),
    "cantilever": ("cantilever_plate.toml", 0.002, [0.004, 0.002, 0.001], cantilever_error),
    "crack_plate": ("crack_plate.toml", 0.01, [], crack_plate_error),
    "plate_hole": ("plate_hole.toml", 0.01, [0.01, 0.005], plate_hole_error),
}
RATIOS = [1.2, 1.5, 2.0]
CFLS = [0.1, 0.2, 0.3]
DEFAULT_RATIO, DEFAULT_CFL = 1.3, 0.3


def variants(case, quick, with_float, only):
    scene, spacing, spacings, _ = CASES[case]
    out = [("default", spacing, DEFAULT_RATIO, DEFAULT_CFL)]
    out += [("spacing", s, DEFAULT_RATIO, DEFAULT_CFL) for s in spacings if s != spacing]
    out += [("h/dx", spacing, r, DEFAULT_CFL) for r in RATIOS]
    out += [("cfl", spacing, DEFAULT_RATIO, c) for c in CFLS if c != DEFAULT_CFL]
    out += [("formulation", s, DEFAULT_RATIO, DEFAULT_CFL) for s in (spacings or [spacing])]
    if with_float:
        out += [("float", s, DEFAULT_RATIO, DEFAULT_CFL) for s in (spacings or [spacing])]
    if only:
        out = [v for v in out if v[0] in only]
    if quick:
        out = [v for v in out if v[1] >= spacing][:2] + [v for v in out if v[0] == "float"][:1]
    return out


def overrides_for(case, spacing, ratio, cfl, varied):
    o = [f"scene.spacing={spacing}", f"scene.smoothing_ratio={ratio}", f"time_step.cfl={cfl}"]
    if varied == "formulation":
        o.append("physics.formulation=corrected")
        if case == "cantilever":
            o.append('scene.effects=["viscosity","hourglass"]')
        if case == "crack_plate":
            # The corrected force needs held fixed layers covering the support (its far field
            # is 16.5 % of P off with the scene's one free layer; cases/README.md).
            o += ["bodies.0.surround.fixed_layers=3", "bodies.0.surround.hold_fixed=true",
                  "scene.domain.lower=[-0.1,-0.1]", "scene.domain.upper=[1.1,1.1]"]
    if case == "wave":
        # A wall at least one support thick at h/dx = 2 (4 dx) for every spacing studied.
        o.append("bodies.wall.box.lower=[-0.045, 0.0]")
    if case == "cantilever":
        o += ["stages.0.time=0.3", "output.history_every=5"]
    return o


def pareto(rows):
    """Indices of the rows no other row beats in both time and error."""
    front, best = [], math.inf
    for k in sorted(range(len(rows)), key=lambda k: (rows[k]["seconds"], rows[k]["error"])):
        if rows[k]["error"] < best:
            front.append(k)
            best = rows[k]["error"]
    return set(front)


def order(rows, key):
    """Least-squares slope of log(error) against log(key) over the rows."""
    if len(rows) < 2:
        return float("nan")
    x = np.log([r[key] for r in rows])
    y = np.log([r["error"] for r in rows])
    return float(np.polyfit(x, y, 1)[0])


PIT_COSTS = os.path.join(ROOT, "perf", "accuracy_cost", "pit_resolution_cost.csv")


def pit_rows(path):
    """The pit's elastic displacements against the FE (pit_resolution.py's
    pit_resolution_cost.csv) as rows of this study: the pit's own panel."""
    if not os.path.exists(path):
        return []
    with open(path) as f:
        mine = [r for r in csv.DictReader(f) if r["study"] == "elastic displacements"]
    varied = lambda r: ("float" if "float" in r["kind"] else "formulation"  # noqa: E731
                        if "corrected" in r["kind"] else "h/dx" if "h1.2" in r["kind"]
                        else "default" if float(r["spacing_m"]) == 0.5 else "spacing")
    return [{"case": "pit (elastic, at rest)", "varied": varied(r), "label": r["setting"],
             "seconds": float(r["wall_seconds"]), "error": float(r["error_percent"]) / 100,
             "recommended": r["recommended"] == "True"} for r in mine]


def number_groups(rows, near=0.06):
    """[(numbers, point)]: the rows' 1-based numbers, those whose points lie within `near` of
    the panel's log-log extent of one another joined under one label ("2,3")."""
    logs = np.log10([[r["seconds"], r["error"]] for r in rows])
    span = np.maximum(logs.max(axis=0) - logs.min(axis=0), 1e-9)
    groups = []
    for k, p in enumerate(logs):
        home = next((g for g in groups if np.all(np.abs((p - logs[g[0]]) / span) < near)), None)
        if home is None:
            groups.append([k])
        else:
            home.append(k)
    return [([k + 1 for k in g], (rows[g[0]]["seconds"], rows[g[0]]["error"])) for g in groups]


def figure(rows, path, pit=()):
    """One panel per case, the pit's first: error against time, the Pareto front joined. The
    points are numbered and each panel lists its numbers' settings, so that no label runs
    into another; the pit's recommended setting is ringed."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    rows = list(pit) + list(rows)
    cases = ["pit (elastic, at rest)"] * bool(pit) + [
        c for c in CASES if any(r["case"] == c for r in rows)]
    columns = 3
    lines = (len(cases) + columns - 1) // columns
    fig, axes = plt.subplots(lines, columns, figsize=(6.2 * columns, 4.4 * lines + 0.8),
                             squeeze=False)
    markers = {"default": "o", "spacing": "s", "h/dx": "^", "cfl": "v", "float": "x",
               "formulation": "D"}
    colours = {"default": "k", "spacing": "C0", "h/dx": "C1", "cfl": "C2", "float": "C3",
               "formulation": "C4"}
    for ax, case in zip(axes.flat, cases):
        mine = sorted((r for r in rows if r["case"] == case),
                      key=lambda r: (r["seconds"], r["error"]))
        front = sorted((mine[k] for k in pareto(mine)), key=lambda r: r["seconds"])
        ax.plot([r["seconds"] for r in front], [r["error"] for r in front], "-", color="grey",
                alpha=0.5)
        key = []
        for number, r in enumerate(mine, start=1):
            ax.plot(r["seconds"], r["error"], markers[r["varied"]], color=colours[r["varied"]])
            if r.get("recommended"):
                ax.plot(r["seconds"], r["error"], "o", ms=16, mfc="none", mec="C3", mew=1.5)
            key.append(f"{number} {r['label']}" + (" (recommended)" if r.get("recommended")
                                                     else ""))
        for numbers, (x, y) in number_groups(mine):
            ax.annotate(",".join(map(str, numbers)), (x, y), fontsize=7,
                        textcoords="offset points", xytext=(4, 3))
        ax.text(1.02, 1.0, "\n".join(key), transform=ax.transAxes, fontsize=6.5, va="top")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_title(case)
        ax.set_xlabel("wall time, 1 thread (s)")
        ax.set_ylabel("relative error")
        ax.grid(True, which="both", alpha=0.3)
    for ax in axes.flat[len(cases):]:
        ax.axis("off")
    handles = [plt.Line2D([], [], marker=m, linestyle="", color=colours[v], label=f"varied: {v}")
               for v, m in markers.items()]
    handles += [plt.Line2D([], [], color="grey", alpha=0.5, label="Pareto front"),
                plt.Line2D([], [], marker="o", ms=12, mfc="none", mec="C3", linestyle="",
                           label="the pit's recommended setting (cases/pit_walls_converged.toml)")]
    fig.legend(handles=handles, loc="lower center", ncol=4, fontsize=8)
    fig.suptitle("What accuracy costs in time (the pit: its elastic displacements' largest "
                 "error against CalculiX over the four parts)")
    fig.tight_layout(rect=(0, 0.8 / (4.4 * lines + 0.8), 1, 1))
    fig.savefig(path, dpi=100)


def main(binary, out_dir, quick, float_binary, only, merge, cases):
    os.makedirs(out_dir, exist_ok=True)
    rows = []
    for case in (c for c in CASES if not cases or c in cases):
        scene, _, _, error_of = CASES[case]
        for varied, spacing, ratio, cfl in variants(case, quick, float_binary is not None, only):
            chosen = float_binary if varied == "float" else binary
            with tempfile.TemporaryDirectory() as work:
                run_dir = os.path.join(work, "run")
                seconds, summary = run(chosen, scene,
                                       overrides_for(case, spacing, ratio, cfl, varied), run_dir)
                error = error_of(run_dir, spacing, ratio)
            label = {"default": "default", "spacing": f"dx {spacing}", "h/dx": f"h/dx {ratio}",
                     "cfl": f"CFL {cfl}", "float": f"float dx {spacing}",
                     "formulation": f"corrected dx {spacing}"}[varied]
            row = {"case": case, "varied": varied, "label": label,
                   "precision": summary.get("precision", "double"), "spacing": spacing,
                   "h_over_dx": ratio, "cfl": cfl, "particles": summary["particles"],
                   "steps": summary["steps"], "dt": summary["sim_time"] / summary["steps"],
                   "seconds": round(seconds, 3), "error": error}
            rows.append(row)
            print(f"{case:12s} {label:12s} {summary['particles']:7d} particles "
                  f"{summary['steps']:6d} steps {seconds:8.2f} s  error {error:.3e}", flush=True)
    if merge:
        redone = {(r["case"], r["label"]) for r in rows}
        with open(merge) as f:
            kept = [r for r in csv.DictReader(f) if (r["case"], r["label"]) not in redone]
        for r in kept:
            for key in ("spacing", "h_over_dx", "cfl", "dt", "seconds", "error"):
                r[key] = float(r[key])
            for key in ("particles", "steps"):
                r[key] = int(r[key])
        rows = kept + rows
    with open(os.path.join(out_dir, "accuracy_cost.csv"), "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    for case in CASES:
        mine = [r for r in rows if r["case"] == case]
        by_space = [r for r in mine if r["varied"] in ("default", "spacing")]
        by_time = [r for r in mine if (r["varied"] in ("default", "cfl"))]
        print(f"{case}: order in space {order(by_space, 'spacing'):.2f} "
              f"(error ~ dx^p over {len(by_space)} levels), "
              f"in time {order(by_time, 'dt'):.2f} (error ~ dt^p over {len(by_time)} levels)")
        for f in (r for r in mine if r["varied"] == "float"):
            same = [r for r in by_space if r["spacing"] == f["spacing"]]
            if same:
                print(f"{case}: float at dx {f['spacing']}: error {f['error']:.3e} against "
                      f"{same[0]['error']:.3e} in double, time x{f['seconds'] / same[0]['seconds']:.2f}")
    figure(rows, os.path.join(out_dir, "accuracy_cost.png"), pit_rows(PIT_COSTS))
    return 0


def replot(out_dir):
    """Redraws OUT_DIR/accuracy_cost.png from its CSV without running anything."""
    with open(os.path.join(out_dir, "accuracy_cost.csv")) as f:
        rows = [dict(r, seconds=float(r["seconds"]), error=float(r["error"]))
                for r in csv.DictReader(f)]
    figure(rows, os.path.join(out_dir, "accuracy_cost.png"), pit_rows(PIT_COSTS))
    return 0


if __name__ == "__main__":
    if len(sys.argv) < 3:
        print(__doc__)
        sys.exit(2)
    rest = sys.argv[3:]
    if sys.argv[1] == "--replot":
        sys.exit(replot(sys.argv[2]))
    float_binary = rest[rest.index("--float") + 1] if "--float" in rest else None
    only = set(rest[rest.index("--only") + 1].split(",")) if "--only" in rest else None
    merge = rest[rest.index("--merge") + 1] if "--merge" in rest else None
    cases = set(rest[rest.index("--cases") + 1].split(",")) if "--cases" in rest else None
    sys.exit(main(sys.argv[1], sys.argv[2], "--quick" in rest, float_binary, only, merge, cases))
