#!/usr/bin/env bash
# The reduced pit with walls (tests/scenes/pit_small.toml) against the source's findings it
# reproduces (tests/verification/check_pit_findings.py). Usage: test_pit_findings.sh IKSPH SRC
set -eu
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$1" run "$2/tests/scenes/pit_small.toml" --out "$work/run" --quiet --no-figures
/usr/bin/python3 "$2/tests/verification/check_pit_findings.py" "$work/run"
