#!/usr/bin/env bash
# Every scene in cases/ passes `iksph check`, and cases/pit_walls_converged.toml is the run
# perf/accuracy_cost measured for its recommendation: pit_resolution.py's plastic_corrected
# at 0.5 m (the same stages, and the same state after 30 steps to the bit), so that the
# figures quoted for it in cases/README.md are the scene's.
# Usage: test_shipped_scenes.sh IKSPH_BINARY SOURCE_DIR
set -u
iksph=$(realpath "$1")
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0 count=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

for scene in "$src"/cases/*.toml; do
  count=$((count + 1))
  "$iksph" check "$scene" > "$work/check.txt" 2>&1 || fail "$(basename "$scene"): check exited $?: $(tail -3 "$work/check.txt")"
done
[ $count -ge 17 ] || fail "only $count scenes in cases/"

# The study's scene and --set lines for its recommended run, from the study's own code.
study=$(/usr/bin/python3 -c "
import shlex, sys
sys.path.insert(0, '$src/perf/accuracy_cost')
import pit_resolution as pr
line = pr.command({'double': 'iksph'}, 'plastic_corrected', 0.5, 'unused', 1)
sets = [a for k, a in enumerate(line) if a == '--set' or line[k - 1] == '--set']
print(shlex.join([line[2]] + sets))
") || fail "pit_resolution.py gave no command"
stages() { grep '^stage ' "$1"; }
eval "\"$iksph\" check $study" > "$work/study_check.txt" 2>&1 || fail "check of the study's run"
"$iksph" check "$src/cases/pit_walls_converged.toml" > "$work/scene_check.txt" 2>&1
[ -n "$(stages "$work/scene_check.txt")" ] || fail "no stages in the converged scene's check"
[ "$(stages "$work/study_check.txt")" = "$(stages "$work/scene_check.txt")" ] ||
  fail "stages differ: $(stages "$work/study_check.txt") against $(stages "$work/scene_check.txt")"
eval "\"$iksph\" run $study --out \"$work/study\" --quiet --no-figures --threads 1 --max-steps 30" \
  > /dev/null 2>&1 || fail "the study's run exited $?"
"$iksph" run "$src/cases/pit_walls_converged.toml" --out "$work/scene" --quiet --no-figures \
  --threads 1 --max-steps 30 > /dev/null 2>&1 || fail "the converged scene's run exited $?"
hash() { /usr/bin/python3 -c "import json; print(json.load(open('$1/summary.json'))['state_hash'])"; }
a=$(hash "$work/study") b=$(hash "$work/scene")
[ -n "$a" ] && [ "$a" = "$b" ] || fail "state_hash of the study's run $a, of the scene $b"

if [ $failures -eq 0 ]; then
  echo "shipped scenes: all $count pass check; pit_walls_converged is the study's run ($a)"
else
  exit 1
fi
