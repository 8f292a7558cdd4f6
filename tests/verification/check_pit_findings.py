#!/usr/bin/python3
"""The source's findings that the reduced pits reproduce (cases/README.md), held on a results
folder of tests/scenes/pit_small.toml (walls) or pit_small_no_walls.toml (no walls).
usage: check_pit_findings.py RUN_DIR walls|no_walls

Both:
- The in-situ balance fails nothing: with K0 = nu / (1 - nu) = 0.43 and phi = 28 deg the
  geostatic state lies inside the Mohr-Coulomb envelope at every depth.
- Failure begins at the excavation's corners: the first 20 failed particles lie a median of
  at most 3 m (6 dx) from an excavation corner (measured 1.45 m with walls, 0.91 m without).
With walls (the source's finding 2): failure outside the pit grows along the walls: at least
  90 % of the failed particles outside the pit's width lie within 5 m of a wall (measured
  100 %, 180 of 180). The rest of finding 2, an intact exposed surface, is not reproduced
  (cases/README.md) and not held here.
Without walls (finding 1): the zone grows into depth, every part after the first adding
  failures under the pit (measured 2, 4, 34), and failed particles lie on the slopes: at
  least 20 % of all within 3 m of the excavated outline (measured 34 %, 218 of 636). Where
  failure begins (part 2's corner in the source, part 1's here) is not reproduced.
The bounds leave room for a change of the sums' rounding, which moves single failures.
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "apps",
                                "iksph"))
from iksph_failures import print_table, report  # noqa: E402


def main(run_dir, kind):
    walls = kind == "walls"
    r = report(run_dir)
    print_table(r)
    failures = []
    balance = r["stages"][0]
    if balance["failed"] != 0:
        failures.append(f"{balance['failed']} failed during the balance")
    if r["failed"] == 0:
        failures.append("nothing failed during the excavation")
    first = r.get("first_failures", {})
    if first.get("median_distance_to_nearest_corner", 1e9) > 3.0:
        failures.append(f"the first failures lie {first.get('median_distance_to_nearest_corner')} "
                        "m from the excavation's corners (more than 3 m)")
    if walls:
        beside = sum(s["beside_wall"]["failed"] for s in r["stages"])
        outside = beside + sum(s["elsewhere"]["failed"] for s in r["stages"])
        if outside == 0 or beside < 0.9 * outside:
            failures.append(f"{beside} of {outside} failed outside the pit lie beside a wall "
                            "(< 90 %)")
    else:
        deeper = [s["under_pit"]["failed"] for s in r["stages"][2:]]
        if min(deeper, default=0) == 0:
            failures.append(f"a part after the first added no failure under the pit: {deeper}")
        surface = sum(s["surface"]["failed"] for s in r["stages"])
        if surface < 0.2 * r["failed"]:
            failures.append(f"{surface} of {r['failed']} failed lie on the excavated outline "
                            "(< 20 %)")
    for f in failures:
        print("FAIL:", f)
    return 1 if failures else 0


if __name__ == "__main__":
    if len(sys.argv) != 3 or sys.argv[2] not in ("walls", "no_walls"):
        print(__doc__)
        sys.exit(2)
    sys.exit(main(sys.argv[1], sys.argv[2]))
