#!/usr/bin/python3
"""The source's findings that the reduced pit with walls reproduces (cases/README.md), held on
a results folder of tests/scenes/pit_small.toml. usage: check_pit_findings.py RUN_DIR

- The in-situ balance fails nothing: with K0 = nu / (1 - nu) = 0.43 and phi = 28 deg the
  geostatic state lies inside the Mohr-Coulomb envelope at every depth.
- Failure begins at the excavation's corners beside the walls: the first 20 failed particles
  lie a median of at most 3 m (6 dx) from an excavation corner (measured 1.45 m).
- With walls, failure outside the pit grows along the walls (the source's finding 2): at least
  90 % of the failed particles outside the pit's width lie within 5 m of a wall (measured
  100 %, 180 of 180). The rest of finding 2, an intact exposed surface, is not reproduced
  (cases/README.md) and not held here.
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "apps",
                                "iksph"))
from iksph_failures import print_table, report  # noqa: E402


def main(run_dir):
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
    beside = sum(s["beside_wall"]["failed"] for s in r["stages"])
    outside = beside + sum(s["elsewhere"]["failed"] for s in r["stages"])
    if outside == 0 or beside < 0.9 * outside:
        failures.append(f"{beside} of {outside} failed outside the pit lie beside a wall (< 90 %)")
    for f in failures:
        print("FAIL:", f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
