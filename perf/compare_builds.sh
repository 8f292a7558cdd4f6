#!/usr/bin/env bash
# Runs two or more iksph binaries on one scene, interleaved (A B A B ...), and prints the
# median ms/step and the median and least phase seconds of each: on a shared, noisy machine
# interleaving spreads the other tenants' load over all variants alike, and the least of a
# phase is the run that the other tenants disturbed least.
#   perf/compare_builds.sh SCENE STEPS REPS THREADS BINARY...
# e.g. perf/compare_builds.sh cases/pit_walls.toml 200 7 1 /tmp/iksph_before build/release/apps/iksph
set -euo pipefail
scene=$1 steps=$2 reps=$3 threads=$4
shift 4
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for ((r = 0; r < reps; ++r)); do
  k=0
  for binary in "$@"; do
    "$binary" run "$scene" --out "$work/run" --quiet --no-figures --threads "$threads" \
      --max-steps "$steps" >/dev/null
    cp "$work/run/summary.json" "$work/b${k}_r${r}.json"
    k=$((k + 1))
  done
done
/usr/bin/python3 - "$work" "$reps" "$@" <<'PY'
import json, statistics, sys
work, reps, binaries = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
for k, binary in enumerate(binaries):
    runs = [json.load(open(f"{work}/b{k}_r{r}.json")) for r in range(reps)]
    ms = statistics.median(run["ms_per_step"] for run in runs)
    phases = {p: statistics.median(run["phases"][p] for run in runs) for p in runs[0]["phases"]}
    least = {p: min(run["phases"][p] for run in runs) for p in runs[0]["phases"]}
    shown = " ".join(f"{p} {v:.3f}" for p, v in phases.items() if v > 0)
    shown_min = " ".join(f"{p} {v:.3f}" for p, v in least.items() if v > 0)
    print(f"{binary}: median {ms:.2f} ms/step (min {min(r['ms_per_step'] for r in runs):.2f}); "
          f"phases (s): {shown}; state_hash {runs[0]['state_hash']}\n"
          f"    phases' minima (s): {shown_min}")
PY
