#!/usr/bin/python3
"""Where and when a run's particles failed, stage by stage: the table behind the source's
findings (cases/README.md). Reads a results folder: scene.resolved.toml (the excavation parts,
the walls, the stages), frames.csv and the last frame.

usage: iksph_failures.py RESULTS_DIR [--json]

For each stage: the particles that failed in it (by their failure_step), by mode and by place:
- surface: within 3 m of the ground the excavation has left (the excavated parts' outline),
  inside the pit's width; this is the "exposed surface of the pit";
- under the pit: deeper, inside the pit's width (the excavated parts' x-range);
- beside a wall: outside the pit's width, within 5 m of a wall;
- elsewhere.
And where failure began: the centroid of the first 20 failed particles and the excavation
corner nearest to it. --json prints the same as one JSON object.
"""
import csv
import json
import os
import sys
import tomllib

import numpy as np

SURFACE_BAND = 3.0  # m below the excavated outline that counts as the exposed surface
WALL_BAND = 5.0     # m from a wall's box that counts as beside it
FIRST = 20          # failed particles that say where failure began
MODES = {1: "tension", 2: "shear"}


def read_last_frame(run_dir):
    from iksph_results import last_frame
    return last_frame(run_dir)


def distance_to_segments(points, segments):
    """Distance of each point to the nearest of the segments (a, b)."""
    best = np.full(len(points), np.inf)
    for a, b in segments:
        ab = b - a
        t = np.clip(((points - a) @ ab) / (ab @ ab), 0, 1)
        best = np.minimum(best, np.linalg.norm(points - (a + t[:, None] * ab), axis=1))
    return best


def distance_to_box(points, lower, upper):
    outside = np.maximum(np.maximum(lower - points, points - upper), 0)
    return np.linalg.norm(outside, axis=1)


def inside_polygon(points, polygon):
    """Even-odd rule."""
    x, y = points[:, 0], points[:, 1]
    inside = np.zeros(len(points), dtype=bool)
    n = len(polygon)
    for k in range(n):
        (x1, y1), (x2, y2) = polygon[k], polygon[(k + 1) % n]
        crosses = (y1 > y) != (y2 > y)
        with np.errstate(divide="ignore", invalid="ignore"):
            at = x1 + (y - y1) * (x2 - x1) / (y2 - y1)
        inside ^= crosses & (x < at)
    return inside


def report(run_dir):
    with open(os.path.join(run_dir, "scene.resolved.toml"), "rb") as f:
        scene = tomllib.load(f)
    parts = {p["name"]: np.array(p["polygon"], dtype=float) for p in scene.get("excavation", [])
             if "polygon" in p}
    walls = [b for b in scene.get("bodies", []) if b.get("role") == "wall" and "box" in b]
    with open(os.path.join(run_dir, "frames.csv")) as f:
        ends = [(r["stage_end"], int(r["step"])) for r in csv.DictReader(f)
                if r["stage_end"] not in ("", "start", "last good")]
    points, arrays = read_last_frame(run_dir)
    points = points[:, :2]
    if "eta" not in arrays:
        raise SystemExit(f"{run_dir}: the run had no failure (no 'eta' in its frames)")
    failed = arrays["eta"] == 0
    where, step, mode = points[failed], arrays["failure_step"][failed], arrays["failure_mode"][failed]

    stages, start, excavated = [], 0, []
    for stage, (name, end) in zip(scene["stages"], ends):
        excavated += [parts[p] for p in stage.get("excavate", []) if p in parts]
        in_stage = (step > start) & (step <= end)
        if excavated:
            outline = np.vstack(excavated)
            lo, hi = outline[:, 0].min(), outline[:, 0].max()
            segments = [(poly[k], poly[(k + 1) % len(poly)]) for poly in excavated
                        for k in range(len(poly))]
            in_width = (where[:, 0] > lo) & (where[:, 0] < hi)
            near_outline = distance_to_segments(where, segments) < SURFACE_BAND
            removed = np.zeros(len(where), dtype=bool)
            for poly in excavated:
                removed |= inside_polygon(where, poly)
            surface = in_width & near_outline & ~removed
            under = in_width & ~surface
        else:
            in_width = surface = under = np.zeros(len(where), dtype=bool)
        beside = np.zeros(len(where), dtype=bool)
        for w in walls:
            beside |= distance_to_box(where, np.array(w["box"]["lower"], dtype=float),
                                      np.array(w["box"]["upper"], dtype=float)) < WALL_BAND
        beside &= ~in_width
        elsewhere = ~surface & ~under & ~beside
        row = {"stage": name, "steps": [start, end], "failed": int(in_stage.sum())}
        for label, sel in (("surface", surface), ("under_pit", under), ("beside_wall", beside),
                           ("elsewhere", elsewhere)):
            s = in_stage & sel
            row[label] = {"failed": int(s.sum()),
                          **{m: int(np.sum(mode[s] == k)) for k, m in MODES.items()}}
        after = step[in_stage] - start
        row["median_steps_after_start"] = float(np.median(after)) if len(after) else None
        stages.append(row)
        start = end

    result = {"run": run_dir, "failed": int(failed.sum()),
              **{m: int(np.sum(mode == k)) for k, m in MODES.items()}, "stages": stages}
    if failed.any():
        first = np.argsort(step, kind="stable")[:FIRST]
        corners = [(name, c) for name, poly in parts.items() for c in poly]
        info = {"count": len(first), "steps": [int(step[first].min()), int(step[first].max())],
                "modes": {m: int(np.sum(mode[first] == k)) for k, m in MODES.items()},
                "x_range": [float(where[first, 0].min()), float(where[first, 0].max())],
                "y_range": [float(where[first, 1].min()), float(where[first, 1].max())]}
        if corners:
            # Each early failure's nearest excavation corner; symmetric pits fail at two.
            nearest = [min(corners, key=lambda nc: np.linalg.norm(nc[1] - p)) for p in where[first]]
            distances = [float(np.linalg.norm(c - p)) for (_, c), p in zip(nearest, where[first])]
            labels = [f"{n} {c.tolist()}" for n, c in nearest]
            info["median_distance_to_nearest_corner"] = round(float(np.median(distances)), 2)
            info["nearest_corners"] = {k: labels.count(k) for k in sorted(set(labels))}
        result["first_failures"] = info
    return result


def print_table(r):
    print(f"{r['run']}: {r['failed']} failed ({r['tension']} tension, {r['shear']} shear)")
    print("| stage | failed | exposed surface (< 3 m) | under the pit | beside a wall (< 5 m) "
          "| elsewhere | median steps after start |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    for s in r["stages"]:
        cells = [f"{s[k]['failed']} ({s[k]['tension']} t)" for k in
                 ("surface", "under_pit", "beside_wall", "elsewhere")]
        median = s["median_steps_after_start"]
        print(f"| {s['stage']} | {s['failed']} | " + " | ".join(cells) +
              f" | {'-' if median is None else f'{median:.0f}'} |")
    f = r.get("first_failures")
    if f:
        print(f"First {f['count']} failures (steps {f['steps'][0]}-{f['steps'][1]}, "
              f"{f['modes']['tension']} tension): x {f['x_range'][0]:.1f}-{f['x_range'][1]:.1f} m, "
              f"y {f['y_range'][0]:.1f}-{f['y_range'][1]:.1f} m", end="")
        if "nearest_corners" in f:
            corners = ", ".join(f"{k} ({v})" for k, v in f["nearest_corners"].items())
            print(f"; median {f['median_distance_to_nearest_corner']} m from the nearest "
                  f"excavation corner: {corners}")
        else:
            print()


def main(argv):
    if len(argv) < 2 or argv[1] in ("-h", "--help"):
        print(__doc__)
        return 2
    r = report(argv[1])
    if "--json" in argv[2:]:
        print(json.dumps(r, indent=1))
    else:
        print_table(r)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
