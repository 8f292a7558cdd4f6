#!/usr/bin/env bash
# The plate with a hole under uniaxial load (issue #17) against its CalculiX reference, at
# a = 10 dx (or 20 dx with --fine: the long check), on the lattice (cases/plate_hole.toml) in
# both formulations and on rings (cases/plate_hole_rings.toml). What it holds, measured
# (compare_plate_hole.py; fractions of the FE hoop stress at the first row's particles; on
# rings, positive: the particles read above the FE's magnitude):
#   lattice a = 10 dx   paper: pole 21 % low, axis 13 % low; corrected 15 %, 11 %
#   lattice a = 20 dx   paper: 25 %, 21 % (no convergence); corrected 13.5 %, 12 %
#   rings   a = 10 dx   corrected: pole -0.9 %, axis +0.0 %, the row's RMS 1.6 %; paper -8.4, -1.1
#   rings   a = 20 dx   corrected: pole -2.8 %, axis -3.8 %, RMS 1.7 %; paper -16, -12
#   rows 2-4 behind the edge, on rings, corrected: mean size 6.8 % at 10 dx, 1.9 % at 20 dx
# The lattice's staircase is what holds the first row low (cases/README.md, "Corrected
# formulation"); on rings the corrected formulation meets the issue's 10 %. The first row's
# few per cent do not fall from 10 to 20 dx (the formulations' own equilibrium on rings,
# discrete_equilibrium.py, gives 3.4 / 5.5 % at both); the rows behind it converge.
# Usage: test_plate_hole_fe.sh IKSPH_BINARY SOURCE_DIR [--fine]
set -eu
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
dx=0.01
[ "${3:-}" = "--fine" ] && dx=0.005
reference="$2/cases/reference/plate_hole"
compare() {  # BINARY SCENE DX FORMULATION NAME
  "$1" run "$SRC/cases/$2.toml" --out "$work/$5" --quiet --no-figures \
    --set physics.formulation=$4 --set scene.spacing=$3
  /usr/bin/python3 "$SRC/tests/verification/compare_plate_hole.py" "$work/$5" "$reference" $3 \
    > "$work/$5.json"
  echo "$5: $(cat "$work/$5.json")"
}
SRC=$2
for formulation in paper corrected; do
  compare "$1" plate_hole $dx $formulation $formulation
done
compare "$1" plate_hole_rings $dx corrected rings
compare "$1" plate_hole_rings $dx paper rings_paper
# The fine check also runs the rings at 10 dx, to see the error fall.
[ $dx = 0.005 ] && compare "$1" plate_hole_rings 0.01 corrected rings_coarse
/usr/bin/python3 - "$work" $dx <<'PY'
import json, os, sys
work, dx = sys.argv[1], float(sys.argv[2])
def load(name):
    return json.load(open(f"{work}/{name}.json"))["point"]
paper, corrected, rings = load("paper"), load("corrected"), load("rings")
failures = []
def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)
for where in ("pole", "axis"):
    p, c = abs(paper[where]["error"]), abs(corrected[where]["error"])
    # The corrected formulation's edge is the closer: measured by 0.06 and 0.02 at 10 dx,
    # 0.12 and 0.09 at 20 dx; a tenth of that is the run-to-run spread of the last digit.
    check(c < p, f"{where}: corrected {c:.3f} closer than paper {p:.3f}")
    # Its error as measured (0.150 / 0.113 at 10 dx, 0.135 / 0.122 at 20 dx), with 0.02 of room:
    # a regression of the corrected pair force shows as 0.2 and more (the paper's own).
    bound = {0.01: {"pole": 0.17, "axis": 0.135}, 0.005: {"pole": 0.155, "axis": 0.145}}[dx]
    check(c < bound[where], f"{where}: corrected {c:.3f} below {bound[where]}")
    # On rings: the issue's 10 % at both resolutions (measured 0.009 / 0.000 at 10 dx, 0.028 /
    # 0.038 at 20 dx; the lattice's 0.15 is what a lost ring layout would show).
    r = abs(rings[where]["error"])
    check(r < 0.10, f"{where}: corrected on rings {r:.3f} within the issue's 0.10")
# The whole first ring, RMS over the FE peak: measured 0.016 at 10 dx, 0.017 at 20 dx.
check(rings["ring"]["rms_error"] < 0.05, f"rings: first row RMS {rings['ring']['rms_error']:.3f} below 0.05")
if os.path.exists(f"{work}/rings_coarse.json"):
    coarse = load("rings_coarse")
    fine_rows, coarse_rows = rings["rows_2_to_4"]["mean_size"], coarse["rows_2_to_4"]["mean_size"]
    # Converging behind the edge: rows 2-4 at the pole and on the axis, 0.068 at 10 dx and
    # 0.019 at 20 dx; first order would give 0.034, so 0.04 still says "falling", not "level".
    check(fine_rows < 0.04 and fine_rows < coarse_rows,
          f"rings: rows 2-4 off by {fine_rows:.3f} at 20 dx, {coarse_rows:.3f} at 10 dx")
sys.exit(1 if failures else 0)
PY
