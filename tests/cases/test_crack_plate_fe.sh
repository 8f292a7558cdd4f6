#!/usr/bin/env bash
# The crack plate in full (12,000 particles, 5,600 steps) against its CalculiX reference.
# Usage: test_crack_plate_fe.sh IKSPH_BINARY SOURCE_DIR
set -eu
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$1" run "$2/cases/crack_plate.toml" --out "$work/run" --quiet --no-figures
/usr/bin/python3 "$2/tests/verification/compare_crack_plate.py" "$work/run" \
  "$2/cases/reference/crack_plate"
