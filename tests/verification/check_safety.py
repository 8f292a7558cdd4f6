#!/usr/bin/python3
"""Checks a safety folder (`iksph safety ... --out DIR`): the factor against a reference
within a tolerance, the bracket no wider than the search's tolerance, and optionally the
mechanism of the first trial that failed, from its first and last frames:
  --toe-circle TOE_X,TOE_Y,CREST_X,H   the sliding soil reaches the toe, stays above it, and
                                       leaves the crest less than H behind it;
  --deep TOE_Y,H                       the sliding soil reaches H/2 below the toe's level;
  --limit METRES                       the trials' displacement limit, which the scene leaves
                                       to the default (2 % of the free surface's relief), is
                                       that within 1 % (the stage's end, where it is
                                       measured, has moved by millimetres since the start).
Usage: check_safety.py DIR REFERENCE TOLERANCE [--toe-circle ...] [--deep ...] [--limit ...]"""
import json
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "apps", "iksph"))
import numpy as np  # noqa: E402

import iksph_figures  # noqa: E402


def sliding_soil(folder, trial):
    """Where the particles began that moved more than 10 % of the most
    any particle moved in it: the sliding mass."""
    listed = iksph_figures.frames(os.path.join(folder, trial["folder"]))
    p0, a0 = iksph_figures.read_frame(listed[0][1])
    p1, a1 = iksph_figures.read_frame(listed[-1][1])
    start = {int(i): k for k, i in enumerate(a0["id"])}
    index = np.array([start.get(int(i), -1) for i in a1["id"]])
    kept = index >= 0
    moved = np.linalg.norm(p1[kept, :2] - p0[index[kept], :2], axis=1)
    start_positions = p0[index[kept], :2]
    return start_positions[moved > 0.1 * moved.max()]


def main():
    folder, reference, tolerance = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
    with open(os.path.join(folder, "safety.json")) as f:
        result = json.load(f)
    stage = result["stages"][0]
    if stage["factor"] is None:
        sys.exit(f"no factor: the stage {stage['verdict']} ({stage['start_state']})")
    factor, (stood, failed) = stage["factor"], stage["bracket"]
    error = factor / reference - 1
    print(f"F = {factor:.4f} (stands at {stood:.4f}, fails at {failed:.4f}; "
          f"{len(stage['trials'])} trials), reference {reference}: {100 * error:+.2f} %")
    ok = abs(error) <= tolerance
    if failed - stood > result["tolerance"] * stood * (1 + 1e-9):
        print("the bracket is wider than the search's tolerance")
        ok = False
    first = min((t for t in stage["trials"] if t["verdict"] == "failed"), key=lambda t: t["factor"])
    args = sys.argv[4:]
    for flag, values in zip(args[::2], args[1::2]):
        v = [float(x) for x in values.split(",")]
        if flag == "--limit":
            limit = stage.get("displacement_limit")
            print(f"displacement limit {limit} m ({stage.get('displacement_limit_basis')}), "
                  f"expected {v[0]} m")
            ok &= limit is not None and abs(limit / v[0] - 1) <= 0.01
            continue
        mass = sliding_soil(folder, first)
        if flag == "--toe-circle":
            toe_x, toe_y, crest_x, height = v
            near_toe = np.hypot(mass[:, 0] - toe_x, mass[:, 1] - toe_y).min()
            deepest = mass[:, 1].min()
            rear = mass[mass[:, 1] > toe_y + 0.9 * height, 0].max()
            print(f"mechanism: {len(mass)} particles slide; nearest the toe {near_toe:.3g} m, "
                  f"deepest at y = {deepest:.3g} m, rear on the crest {rear - crest_x:.3g} m "
                  f"behind it")
            # Within 0.2 H of the toe: at H/20 the slope is a staircase of 1 m steps and its
            # lowest sliding particles lie 1.9 m up it (0.96 m at H/40); a face circle would
            # come out higher up the face. Not below the toe: the base is firm there.
            ok &= near_toe <= 0.2 * height and deepest >= toe_y - 0.05 * height
            ok &= 0 < rear - crest_x < height
        elif flag == "--deep":
            toe_y, height = v
            deepest = mass[:, 1].min()
            print(f"mechanism: {len(mass)} particles slide, the deepest from y = {deepest:.3g} m")
            ok &= deepest <= toe_y - 0.5 * height
        else:
            sys.exit(f"unknown option {flag}")
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
