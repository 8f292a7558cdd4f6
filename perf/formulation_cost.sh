#!/usr/bin/env bash
# What the corrected formulation costs per step against the paper's (issue 17): the walled
# pit and the plate with a hole, each in both formulations, interleaved, REPEATS rounds, one
# thread (a ratio on one core is not moved by whatever holds the other); the median ms/step
# of each, their ratio, and the pair phase's share.
#   perf/formulation_cost.sh [REPEATS (5)] [BINARY]
set -euo pipefail
src=$(cd "$(dirname "$0")/.." && pwd)
repeats=${1:-5}
binary=${2:-$src/build/release/apps/iksph}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs); commit $(git -C "$src" rev-parse --short HEAD); $repeats rounds, 1 thread"
pit=(cases/pit_walls.toml --max-steps 400)
plate=(cases/plate_hole.toml --max-steps 1500)
for round in $(seq "$repeats"); do
  for run in pit_paper pit_corrected plate_paper plate_corrected; do
    case $run in pit*) args=("${pit[@]}") ;; *) args=("${plate[@]}") ;; esac
    (cd "$src" && "$binary" run "${args[@]}" --threads 1 --quiet --no-figures \
      --set "physics.formulation=${run#*_}" --out "$work/$run.$round" > /dev/null)
  done
done
/usr/bin/python3 - "$work" "$repeats" <<'PY'
import json, statistics, sys
work, repeats = sys.argv[1], int(sys.argv[2])
def summaries(run):
    return [json.load(open(f"{work}/{run}.{k}/summary.json")) for k in range(1, repeats + 1)]
def median(run, key):
    return statistics.median(key(s) for s in summaries(run))
step = lambda s: s["ms_per_step"]
pairs = lambda s: 1e3 * s["phases"]["pairs"] / s["steps"]
print("| scene | particles | paper ms/step (pairs) | corrected ms/step (pairs) | corrected / paper |")
print("| --- | --- | --- | --- | --- |")
for scene in ("pit", "plate"):
    n = summaries(f"{scene}_paper")[0]["particles"]
    p, c = median(f"{scene}_paper", step), median(f"{scene}_corrected", step)
    pp, cp = median(f"{scene}_paper", pairs), median(f"{scene}_corrected", pairs)
    print(f"| {scene} | {n} | {p:.3f} ({pp:.3f}) | {c:.3f} ({cp:.3f}) | {c / p:.2f} |")
PY
