#!/usr/bin/env bash
# `iksph safety` against references (tests/verification/check_safety.py), each search to a
# bracket of 1 %:
#   - Griffiths & Lane's example 1 (cases/slope_griffiths_lane.toml) at dx = H/20 and H/40:
#     F within 3 % of 1.38 (Bishop & Morgenstern; tests/verification/slope_circles.py gives
#     1.378 for this geometry), the mechanism a toe circle;
#   - their undrained slope (cases/slope_undrained.toml): within 3 % of Taylor's 1.47, a
#     deep circle (the circle search: 1.470, tangent to the firm base);
#   - the vertical cut in undrained clay (cases/undrained_cut.toml at H = 1.6 m): F = Hc / H
#     with Hc between 3.83 and 4 c/gamma, within 5 %: 0.95 * 3.83 * 0.3125 <= F <=
#     1.05 * 4 * 0.3125.
# The scenes leave the displacement limit to the default, 2 % of the free surface's relief:
# each check asserts it came out as 2 % of the slope's or the cut's height (--limit).
# The 3 % is the issue's: the paper's own finite elements bracket 1.35-1.40 around 1.38.
# About 3 minutes on 2 cores; skipped (exit 77) under IKSPH_TEST_QUICK.
# Usage: test_safety.sh IKSPH SRC
set -eu
[ -n "${IKSPH_TEST_QUICK:-}" ] && { echo "skipped under IKSPH_TEST_QUICK"; exit 77; }
iksph=$1 src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
check=("/usr/bin/python3" "$src/tests/verification/check_safety.py")
safety() { "$iksph" safety "$@" --jobs 2 --tolerance 0.01 --no-figures > "$work/log" || { cat "$work/log"; exit 1; }; }

safety "$src/cases/slope_griffiths_lane.toml" --range 1.0,2.0 --out "$work/gl20"
"${check[@]}" "$work/gl20" 1.38 0.03 --toe-circle 0,0,20,10 --limit 0.2
safety "$src/cases/slope_griffiths_lane.toml" --set scene.spacing=0.25 --range 1.0,2.0 \
  --out "$work/gl40"
"${check[@]}" "$work/gl40" 1.38 0.03 --toe-circle 0,0,20,10 --limit 0.2

safety "$src/cases/slope_undrained.toml" --range 1.0,2.0 --out "$work/undrained"
"${check[@]}" "$work/undrained" 1.47 0.03 --deep 10,10 --limit 0.2

safety "$src/cases/undrained_cut.toml" --stage "cut to 1.6 m" --range 0.8,2.0 --out "$work/cut"
# The reference is the middle of the accepted band, the tolerance its half-width.
low=$(python3 -c "print(0.95 * 3.83 * 0.3125)") high=$(python3 -c "print(1.05 * 4 * 0.3125)")
"${check[@]}" "$work/cut" "$(python3 -c "print(($low + $high) / 2)")" \
  "$(python3 -c "print(($high - $low) / ($high + $low))")" --limit 0.032
