#!/usr/bin/python3
"""The stiffness sweep against resolution (issue 21): does the trend of the damage with the
walls' stiffness, the source's finding 3, survive a change of the particle spacing?

For each kind (pit_resolution.py's: `mark` is the source's soil, `plastic_corrected` the
recommended one, cases/pit_walls_converged.toml) at each spacing it runs the pit at
E_R/E_F = 2, 5, 10 and 20 on the times of the source's step counts at 0.5 m (3.27 s, then
1.31 s a part), so that every ratio and spacing sees the same excavation in time (a schedule
in steps would give the stiffer walls, whose wave speed sets dt, less time a stage: cases/README,
"stiffness sweep"). The damage is the failed area for the mark (count x dx^2) and the plastic
zone's for the plastic soil (plastic shear strain above 0.5 %), after each part, with the
largest wall deflection and surface settlement for the plastic soil.

usage: pit_sweep.py OUT [--runs mark:1.0+0.5+0.35,plastic_corrected:1.0+0.5+0.35]
                        [--ratios 2,5,10,20] [--binary build/release/apps/iksph] [--threads 1]
Writes OUT/pit_sweep.csv and OUT/pit_sweep.png; the runs go to OUT/KIND_DX (ratio 10, shared
with pit_resolution.py) and OUT/KIND_DX_rR; a run already there is not run again. A run that
stops on a numerical fault (exit 3) counts up to the part it stopped in, marked so.
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import pit_resolution as pr  # noqa: E402

DAMAGE = {"mark": ("failed_area_m2", "failed area (m$^2$)"),
          "plastic": ("plastic_zone_area_m2", "plastic zone, strain > 0.5 % (m$^2$)")}


def run_dir(out, kind, spacing, ratio):
    name = f"{kind}_{spacing:g}" + ("" if ratio == pr.RATIO else f"_r{ratio:g}")
    return os.path.join(out, name)


def sweep_rows(args, kind, spacings, ratios):
    base, variants = pr.split_kind(kind)
    if base not in DAMAGE or "_float" in variants:
        raise SystemExit(f"--runs: the sweep takes mark or plastic kinds in double, not '{kind}'")
    key = DAMAGE[base][0]
    rows = []
    for spacing in spacings:
        for ratio in ratios:
            d = run_dir(args.out, kind, spacing, ratio)
            pr.run({"double": args.binary}, kind, spacing, d, args.threads, ratio)
            s = pr.summary(d)
            print(f"{kind} dx {spacing:g} E_R/E_F {ratio:g}: {s['steps']} steps, "
                  f"{s['wall_seconds']:.0f} s, {s['status']}", flush=True)
            for r in pr.failed_rows(d, spacing):
                rows.append({"kind": kind, "spacing_m": spacing, "ratio": ratio,
                             "stage": r["stage"], "damage_m2": r[key],
                             "settlement_mm": r.get("settlement_mm", ""),
                             "wall_deflection_mm": r.get("wall_deflection_mm", ""),
                             "status": r["status"], "wall_seconds": round(s["wall_seconds"], 1)})
    return rows


def trends(rows):
    """Lines 'kind dx stage: damage at each ratio, change from the stiffest to the softest'."""
    out = []
    keys = sorted({(r["kind"], r["spacing_m"], r["stage"]) for r in rows})
    for kind, dx, stage in keys:
        mine = sorted((r["ratio"], float(r["damage_m2"]), r["status"]) for r in rows
                      if (r["kind"], r["spacing_m"], r["stage"]) == (kind, dx, stage))
        values = " / ".join(f"{v:.0f}" + ("" if st == "ended" else "*") for _, v, st in mine)
        change = (f"{100 * (mine[-1][1] / mine[0][1] - 1):+.0f} % from {mine[0][0]:g} to "
                  f"{mine[-1][0]:g}" if len(mine) > 1 and mine[0][1] > 0 else "")
        out.append(f"{kind} dx {dx:g} {stage}: {values} m^2 ({change})")
    return out


def figure(out, rows, kinds):
    """pit_sweep.png: a row per kind; the damage after part 2 and after the last part each
    run ended, and for plastic soil the walls' deflection after part 4, against E_R/E_F, a
    line per spacing."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    columns = [("excavate part 2", "damage_m2"), ("excavate part 4", "damage_m2"),
               ("excavate part 4", "wall_deflection_mm")]
    fig, axes = plt.subplots(len(kinds), 3, figsize=(15, 3.9 * len(kinds)), squeeze=False)
    for axrow, kind in zip(axes, kinds):
        base = pr.split_kind(kind)[0]
        for ax, (stage, key) in zip(axrow, columns):
            drawn = False
            for dx in sorted({r["spacing_m"] for r in rows if r["kind"] == kind}):
                points = sorted((r["ratio"], float(r[key]), r["status"]) for r in rows
                                if r["kind"] == kind and r["spacing_m"] == dx
                                and r["stage"] == stage and r[key] != "")
                if not points:
                    continue
                drawn = True
                line, = ax.plot([p[0] for p in points], [p[1] for p in points], "-o", ms=4,
                                label=f"dx {dx:g} m")
                pr.mark_faults(ax, points, line.get_color())
            if not drawn:
                ax.axis("off")
                continue
            ax.set_xscale("log")
            ax.minorticks_off()
            ax.set_xticks([2, 5, 10, 20], ["2", "5", "10", "20"])
            ax.set_xlabel("E_R / E_F")
            what = DAMAGE[base][1] if key == "damage_m2" else "largest wall deflection (mm)"
            ax.set_title(f"{kind}: {what}, after {stage.replace('excavate ', '')}", fontsize=9)
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7)
    pr.save_figure(fig, "pit_walls: the stiffness sweep at each particle spacing, stages on the "
                   "source's times (x: the run stopped with a numerical fault)",
                   os.path.join(out, "pit_sweep.png"), 95)


def main(argv):
    parser = argparse.ArgumentParser()
    parser.add_argument("out")
    parser.add_argument("--runs", default="mark:1.0+0.5+0.35,plastic_corrected:1.0+0.5+0.35")
    parser.add_argument("--ratios", default="2,5,10,20")
    parser.add_argument("--binary",
                        default=os.path.join(pr.ROOT, "build", "release", "apps", "iksph"))
    parser.add_argument("--threads", default="1")
    args = parser.parse_args(argv)
    ratios = [float(r) for r in args.ratios.split(",")]
    os.makedirs(args.out, exist_ok=True)
    rows, kinds = [], []
    for item in args.runs.split(","):
        kind, spacings = item.split(":")
        kinds.append(kind)
        rows += sweep_rows(args, kind, [float(v) for v in spacings.split("+")], ratios)
    pr.write(os.path.join(args.out, "pit_sweep.csv"), rows)
    print("\n".join(trends(rows)))
    figure(args.out, rows, kinds)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
