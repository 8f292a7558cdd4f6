#!/usr/bin/env bash
# The reduced pits with and without walls (tests/scenes/pit_small*.toml) against the source's
# findings they reproduce (tests/verification/check_pit_findings.py).
# Usage: test_pit_findings.sh IKSPH SRC
set -eu
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$1" run "$2/tests/scenes/pit_small.toml" --out "$work/walls" --quiet --no-figures
"$1" run "$2/tests/scenes/pit_small_no_walls.toml" --out "$work/no_walls" --quiet --no-figures
status=0
/usr/bin/python3 "$2/tests/verification/check_pit_findings.py" "$work/walls" walls || status=1
/usr/bin/python3 "$2/tests/verification/check_pit_findings.py" "$work/no_walls" no_walls || status=1
exit $status
