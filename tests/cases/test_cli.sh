#!/usr/bin/env bash
# The real program on a real scene: a short run writes its results; bad input exits 2 and
# writes nothing. Usage: test_cli.sh IKSPH_BINARY SOURCE_DIR
set -u
iksph=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

"$iksph" run "$src/cases/geostatic_column.toml" --out "$work/run" --max-steps 30 --quiet
rc=$?
[ $rc -eq 0 ] || fail "short run exited $rc"
for f in particles.pvd history.csv summary.json scene.resolved.toml frames/frame_000000.vtu \
         fields.png history.png; do
  [ -s "$work/run/$f" ] || fail "short run did not write $f"
done
grep -q '"status": "stopped after --max-steps 30"' "$work/run/summary.json" || fail "summary status"
grep -q '"steps": 30' "$work/run/summary.json" || fail "summary steps"
ls "$work/run" | grep -q '\.tmp' && fail "temporary files left behind"

# The resolved scene runs again to the same state.
"$iksph" run "$work/run/scene.resolved.toml" --out "$work/again" --max-steps 30 --quiet --no-figures ||
  fail "resolved scene"
h1=$(grep state_hash "$work/run/summary.json")
h2=$(grep state_hash "$work/again/summary.json" 2>/dev/null)
[ "$h1" = "$h2" ] || fail "resolved scene gave another state ($h1 vs $h2)"

expect_refusal() {
  local what=$1 pattern=$2
  shift 2
  out=$("$iksph" run "$@" --out "$work/bad" --quiet 2>&1)
  rc=$?
  [ $rc -eq 2 ] || fail "$what: exit $rc, expected 2"
  echo "$out" | grep -q -- "$pattern" || fail "$what: message '$out' lacks '$pattern'"
  [ -e "$work/bad" ] && fail "$what: wrote $work/bad" && rm -rf "$work/bad"
}
expect_refusal "impossible nu" "poisson_ratio = 0.7: must be in (-1, 0.5)" \
  "$src/cases/geostatic_column.toml" --set materials.soil.poisson_ratio=0.7
expect_refusal "unknown --set key" "no key 'walls.stiffness_ratio'" \
  "$src/cases/geostatic_column.toml" --set walls.stiffness_ratio=20
expect_refusal "missing file" "cannot open" "$work/none.toml"
printf '\x00\x01\x02garbage' > "$work/binary.toml"
expect_refusal "binary garbage" "binary data" "$work/binary.toml"
expect_refusal "bad option" "unknown option --frobnicate" "$src/cases/geostatic_column.toml" --frobnicate
expect_refusal "balance without damping" "balance = true: the balanced start is a damped" \
  "$src/cases/soil_column.toml" --set geostatic.balance=true \
  --set 'scene.effects=["gravity","viscosity"]'
expect_refusal "balanced start not at rest" "balance: not at rest after 0.20.*(particle [0-9]* at (" \
  "$src/cases/soil_column.toml" --set geostatic.balance=true \
  --set geostatic.balance_tolerance=1e-12 --set physics.damping=200

# Several mistakes in one scene: every one on a line of its own, in the file's order of tables.
out=$("$iksph" run "$src/cases/geostatic_column.toml" --out "$work/bad" --quiet \
  --set materials.soil.poisson_ratio=0.7 --set time_step.cfl=2.0 --set output.history_every=0 2>&1)
rc=$?
[ $rc -eq 2 ] || fail "several mistakes: exit $rc, expected 2"
[ "$(echo "$out" | wc -l)" -eq 3 ] || fail "several mistakes: expected 3 lines, got: $out"
for part in "poisson_ratio = 0.7" "time_step.cfl = 2" "output.history_every = 0"; do
  echo "$out" | grep -q "^iksph: .*$part" || fail "several mistakes: no line for '$part' in: $out"
done
[ -e "$work/bad" ] && fail "several mistakes: wrote $work/bad" && rm -rf "$work/bad"

# The key reference: printed, and cases/README.md agrees with it.
"$iksph" keys | grep -q "^| \`smoothing_ratio\` | \`1.3\` |" || fail "keys: no smoothing_ratio row"
"$iksph" keys --check "$src/cases/README.md" > /dev/null || fail "keys --check cases/README.md"

"$iksph" check "$src/cases/geostatic_column.toml" > "$work/check.txt" || fail "check exited $?"
grep -q "particles: 1908" "$work/check.txt" || fail "check: particle count"
grep -q "estimated wall time" "$work/check.txt" || fail "check: estimate"
grep -q "^warning:" "$work/check.txt" && fail "check: a warning for a sound scene"
# A fragile set-up is warned of, and check still succeeds.
"$iksph" check "$src/cases/geostatic_column.toml" --set scene.smoothing_ratio=1.5 \
  > "$work/check_fragile.txt" || fail "check of a fragile scene exited $?"
grep -q "^warning: scene.smoothing_ratio = 1.5: outside 1.2-1.3" "$work/check_fragile.txt" ||
  fail "check: no warning for h/dx = 1.5"

# A numerical fault stops with exit 3, a diagnosis naming the step, and a summary marked as
# failed. Trigger: a collapse bound so tight that the time step's first dip trips it.
out=$("$iksph" run "$src/cases/geostatic_column.toml" --out "$work/fault" \
  --set time_step.collapse_fraction=0.99999 --quiet --no-figures 2>&1)
rc=$?
[ $rc -eq 3 ] || fail "numerical fault: exit $rc, expected 3"
echo "$out" | grep -q "numerical fault: step [0-9]*: the time step collapsed" || fail "fault message: $out"
grep -q '"status": "numerical fault: ' "$work/fault/summary.json" || fail "fault summary"

# summary.json is JSON with the promised keys; --trace writes Chrome trace events.
"$iksph" run "$src/cases/geostatic_column.toml" --out "$work/traced" --max-steps 20 --quiet \
  --no-figures --trace "$work/trace.json" || fail "traced run"
/usr/bin/python3 - "$work/traced/summary.json" "$work/trace.json" <<'PY' || fail "summary or trace is not what was promised"
import json, sys
summary = json.load(open(sys.argv[1]))
for key in ("scene", "version", "threads", "thread_choice", "particles", "particles_by_role", "steps", "sim_time",
            "wall_seconds", "ms_per_step", "pair_evaluations", "failed_count", "failed_by_mode",
            "phases", "status", "state_hash"):
    assert key in summary, key
assert summary["steps"] == 20 and summary["pair_evaluations"] > 0
trace = json.load(open(sys.argv[2]))["traceEvents"]
assert {e["name"] for e in trace} >= {"sort", "cells", "pairs", "update"}
assert all(e["ph"] == "X" and e["dur"] >= 0 for e in trace)
PY
# Not on a terminal, the progress is a plain line (here: the stage-end report at least).
IKSPH_PROGRESS_SECONDS=0 "$iksph" run "$src/cases/geostatic_column.toml" --out "$work/plain" \
  --max-steps 5 --no-figures > "$work/plain.txt" 2>&1 || fail "plain run"
grep -q "^\[stage 1/1 settle\] step 5 " "$work/plain.txt" || fail "no plain progress line"
grep -q "phase" "$work/plain.txt" || fail "no phase table"
grep -q "ms/step" "$work/plain.txt" || fail "no closing line"

# The same bits on 1 and 2 threads.
for t in 1 2; do
  "$iksph" run "$src/cases/geostatic_column.toml" --out "$work/t$t" --max-steps 40 --threads $t \
    --quiet --no-figures || fail "run on $t threads"
done
[ "$(grep state_hash "$work/t1/summary.json")" = "$(grep state_hash "$work/t2/summary.json")" ] ||
  fail "state_hash differs between 1 and 2 threads"

# --threads auto (the default) switches counts as it measures and keeps the bits; its
# summary says how it chose. 40 steps: probes at 1 and 2 threads, then the choice.
"$iksph" run "$src/cases/geostatic_column.toml" --out "$work/auto" --max-steps 40 --quiet \
  --no-figures || fail "run with the default --threads auto"
[ "$(grep state_hash "$work/auto/summary.json")" = "$(grep state_hash "$work/t1/summary.json")" ] ||
  fail "state_hash differs between --threads auto and 1 thread"
/usr/bin/python3 - "$work/auto/summary.json" <<'PY' || fail "thread_choice is not what was promised"
import json, sys
choice = json.load(open(sys.argv[1]))["thread_choice"]
assert choice["mode"] == "auto", choice
assert sum(choice["steps_at"].values()) == 40, choice
assert choice["measurements"] >= 1 and choice["last_measurements"][0]["chose"] in choice["candidates"]
PY
expect_refusal "--threads 0" "expected a positive whole number or auto" \
  "$src/cases/geostatic_column.toml" --threads 0

# A sweep: one run per value, sweep.csv and the damage-count figure.
"$iksph" sweep "$src/cases/geostatic_column.toml" --vary physics.damping=30,60 --max-steps 20 \
  --jobs 2 --out "$work/sweep" > /dev/null || fail "sweep exited $?"
[ "$(wc -l < "$work/sweep/sweep.csv")" -eq 3 ] || fail "sweep.csv should hold 2 runs"
[ -s "$work/sweep/damage_count.png" ] || fail "sweep figure"
# The same sweep emitted as a job list, run by hand, then collected.
"$iksph" sweep "$src/cases/geostatic_column.toml" --vary physics.damping=30,60 --max-steps 20 \
  --emit parallel --out "$work/emitted" --no-figures > /dev/null || fail "emit"
[ "$(wc -l < "$work/emitted/jobs.txt")" -eq 2 ] || fail "jobs.txt should hold 2 runs"
while read -r line; do eval "$line" || fail "emitted job failed"; done < "$work/emitted/jobs.txt"
"$iksph" sweep --collect "$work/emitted" --no-figures > /dev/null || fail "collect"
cut -d, -f1-8 "$work/sweep/sweep.csv" > "$work/a.csv"
cut -d, -f1-8 "$work/emitted/sweep.csv" > "$work/b.csv"
cmp -s "$work/a.csv" "$work/b.csv" || fail "collected sweep differs from the direct one"
"$iksph" sweep "$src/cases/geostatic_column.toml" --emit slurm --vary physics.damping=30,60 \
  --out "$work/slurm" > /dev/null || fail "emit slurm"
grep -q "#SBATCH --array=0-1" "$work/slurm/sweep.slurm" || fail "slurm array"

if [ $failures -eq 0 ]; then echo "cli: all checks passed"; else exit 1; fi
