#!/usr/bin/env bash
# The column of aluminium bars (cases/column_collapse.toml) at Bui et al. 2008's a = 0.5, at
# dx = 0.83 mm (240 particles across the column; the wall and the floor three layers thick),
# where the experiment's thin front is resolved: the toe against the experiment's 0.42-0.44 m,
# with the default test's other checks (tests/verification/check_column_collapse.py --toe).
# The overlap check is at 0.01 h: at dx <= 1.25 mm two particles of the front's bottom row
# pass within 0.05 h of each other and separate again (cases/README.md). A long check
# (`ctest -L long`): 980 s on one thread of a shared 2-core machine.
# Usage: test_column_collapse_fine.sh IKSPH SRC
set -eu
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
dx=0.000833333333333
layers=0.0025
"$1" run "$2/cases/column_collapse.toml" --out "$work/fine" --quiet --no-figures \
  --set "scene.spacing=$dx" --set 'scene.domain={lower=[-0.05,-0.05],upper=[0.75,0.2]}' \
  --set "bodies.1.box={lower=[-$layers,0.0],upper=[0.0,0.15]}" \
  --set "bodies.2.box={lower=[-$layers,-$layers],upper=[0.7,0.0]}" \
  --set checks.overlap_fraction=0.01 > /dev/null
/usr/bin/python3 "$2/tests/verification/check_column_collapse.py" "$work/fine" 0.5 "$dx" --toe
