#!/usr/bin/env bash
# The plate with a hole under uniaxial load (issue #17) against its CalculiX reference, both
# formulations, at a = 10 dx (or 20 dx with --fine: the long check). What it holds, measured
# (compare_plate_hole.py; fractions of the FE hoop stress at the first row's particles):
#   a = 10 dx   paper: pole 21 % low, axis 13 % low; corrected 15 %, 11 %
#   a = 20 dx   paper: 25 %, 21 % (no convergence); corrected 13.5 %, 12 %
# so the corrected formulation is the closer at both and the only one whose pole error falls,
# but not within the issue's 10 % (cases/README.md, "Stress at free faces").
# Usage: test_plate_hole_fe.sh IKSPH_BINARY SOURCE_DIR [--fine]
set -eu
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
dx=0.01
[ "${3:-}" = "--fine" ] && dx=0.005
reference="$2/cases/reference/plate_hole"
for formulation in paper corrected; do
  "$1" run "$2/cases/plate_hole.toml" --out "$work/$formulation" --quiet --no-figures \
    --set physics.formulation=$formulation --set scene.spacing=$dx
  /usr/bin/python3 "$2/tests/verification/compare_plate_hole.py" "$work/$formulation" \
    "$reference" $dx > "$work/$formulation.json"
  cat "$work/$formulation.json"
done
/usr/bin/python3 - "$work" $dx <<'PY'
import json, sys
work, dx = sys.argv[1], float(sys.argv[2])
paper = json.load(open(f"{work}/paper.json"))["point"]
corrected = json.load(open(f"{work}/corrected.json"))["point"]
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
sys.exit(1 if failures else 0)
PY
