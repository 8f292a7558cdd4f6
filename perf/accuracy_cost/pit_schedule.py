#!/usr/bin/python3
"""The pit's schedule against its answer and its cost (issue 21): cases/pit_walls.toml at its
own dx = 0.5 m with the source's failure mark, E_R/E_F = 10, its 5000-step balance, and its
four parts ended four ways:
- `source`: 2000 steps a part (the source's; 1.31 s);
- `equilibrium`: each part ends once its kinetic energy has fallen below 1 % of its peak in
  the stage (`equilibrium = 0.01`, at most 20,000 steps);
- `equilibrium_hourglass`: the same with `hourglass` on (the odd-even mode grows in long
  runs without it, cases/README.md "Hourglass control");
- `ramp`: each part released by a ramp over 0.8 s of its 2000 steps (`release = "ramp"`),
  the gradual release of cases/README.md's "Gradual excavation".
For each: failed area per stage and mode (count x dx^2), the failed zone's outline, the
kinetic energy and the largest speed at each stage's end, the displacements at the control
points of cases/reference/pit (pit_displacements.py's, as increments since the balance), and
the wall time.

usage: pit_schedule.py OUT [--schedules source,equilibrium,...] [--binary ...] [--threads 1]
Writes OUT/pit_schedule.csv; a run already in OUT (its summary.json) is not run again.
"""
import argparse
import os
import sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import pit_resolution as pr  # noqa: E402

SPACING = 0.5
POINTS = ["bottom centre at 67 m", "bottom centre at 62.5 m", "bottom centre at 58.5 m",
          "bottom centre at 55.5 m", "left wall face at 70 m", "surface 5 m behind left"]


def stages(schedule):
    parts = []
    for k, part in enumerate(pr.PARTS):
        end = ("equilibrium=0.01, max_steps=20000" if schedule.startswith("equilibrium")
               else "steps=2000")
        parts.append(f'{{name="excavate part {k + 1}", {end}, damping=true, excavate=["{part}"]}}')
    return ('stages=[{name="in-situ balance", steps=5000, damping=true}, ' + ", ".join(parts)
            + "]")


def run(binary, schedule, out, threads):
    if os.path.exists(os.path.join(out, "summary.json")):
        return
    command = [binary, "run", os.path.join(ROOT, "cases", "pit_walls.toml"), "--quiet",
               "--threads", str(threads), "--no-figures", "--out", out,
               "--set", f"walls.stiffness_ratio={pr.RATIO}", "--set", stages(schedule)]
    if schedule.endswith("hourglass"):
        command += ["--set", 'scene.effects=["gravity","damping","viscosity","failure",'
                             '"excavation","hourglass"]']
    if schedule == "ramp":
        for part in pr.PARTS:
            command += ["--set", f'excavation.{pr.PARTS.index(part)}.release="ramp"',
                        "--set", f"excavation.{pr.PARTS.index(part)}.release_time=0.8"]
    pr.run_iksph(command, out)


def displacement_values(run_dir):
    """{(stage, point): (ux, uy) in mm} of the control points, from pit_displacements.py."""
    rows = pr.displacement_rows(run_dir, SPACING)
    return {(r["stage"], r["point"]): (float(r["sph_ux_mm"]), float(r["sph_uy_mm"])) for r in rows}


def main(argv):
    parser = argparse.ArgumentParser()
    parser.add_argument("out")
    parser.add_argument("--schedules", default="source,equilibrium,equilibrium_hourglass,ramp")
    parser.add_argument("--binary", default=os.path.join(ROOT, "build", "release", "apps", "iksph"))
    parser.add_argument("--threads", default="1")
    args = parser.parse_args(argv)
    os.makedirs(args.out, exist_ok=True)
    rows = []
    for schedule in args.schedules.split(","):
        run_dir = os.path.join(args.out, schedule)
        run(args.binary, schedule, run_dir, args.threads)
        s = pr.summary(run_dir)
        moved = displacement_values(run_dir) if s["status"] == "done" else {}
        for r in pr.failed_rows(run_dir, SPACING):
            stage = r["stage"]
            bottom = POINTS[int(stage.split()[-1]) - 1]
            row = {"schedule": schedule, **r,
                   "bottom_heave_mm": moved.get((stage, bottom), (0, float("nan")))[1],
                   "left_wall_top_ux_mm": moved.get((stage, "left wall face at 70 m"),
                                                    (float("nan"),))[0],
                   "surface_5m_behind_left_uy_mm": moved.get((stage, "surface 5 m behind left"),
                                                             (0, float("nan")))[1],
                   "steps": s["steps"], "sim_time_s": round(s["sim_time"], 3),
                   "wall_seconds": round(s["wall_seconds"], 1), "threads": s["threads"]}
            rows.append(row)
            print(", ".join(f"{k} {v}" for k, v in row.items()), flush=True)
    pr.write(os.path.join(args.out, "pit_schedule.csv"), rows)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
