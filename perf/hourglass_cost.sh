#!/usr/bin/env bash
# What the hourglass control costs per step (issue 17): the pit's soil column and the walled
# pit, each with and without the `hourglass` effect, interleaved, REPEATS rounds, one thread
# (a ratio on one core is not moved by whatever holds the other); the median ms/step of each
# and their ratio.
#   perf/hourglass_cost.sh [REPEATS (5)] [BINARY]
set -euo pipefail
src=$(cd "$(dirname "$0")/.." && pwd)
repeats=${1:-5}
binary=${2:-$src/build/release/apps/iksph}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs); commit $(git -C "$src" rev-parse --short HEAD); $repeats rounds, 1 thread"
column=(cases/soil_column.toml --max-steps 1500)
pit=(cases/pit_walls.toml --max-steps 400)
declare -A effects=(
  [column_off]='["gravity","damping","viscosity"]'
  [column_on]='["gravity","damping","viscosity","hourglass"]'
  [pit_off]='["gravity","damping","viscosity","failure","excavation"]'
  [pit_on]='["gravity","damping","viscosity","failure","excavation","hourglass"]'
)
for round in $(seq "$repeats"); do
  for run in column_off column_on pit_off pit_on; do
    case $run in column*) args=("${column[@]}") ;; *) args=("${pit[@]}") ;; esac
    (cd "$src" && "$binary" run "${args[@]}" --threads 1 --quiet --no-figures \
      --set "scene.effects=${effects[$run]}" --out "$work/$run.$round" > /dev/null)
  done
done
/usr/bin/python3 - "$work" "$repeats" <<'PY'
import json, statistics, sys
work, repeats = sys.argv[1], int(sys.argv[2])
def median(run):
    return statistics.median(json.load(open(f"{work}/{run}.{k}/summary.json"))["ms_per_step"]
                             for k in range(1, repeats + 1))
print("| scene | particles | ms/step without | ms/step with | with / without |")
print("| --- | --- | --- | --- | --- |")
for scene in ("column", "pit"):
    n = json.load(open(f"{work}/{scene}_off.1/summary.json"))["particles"]
    off, on = median(f"{scene}_off"), median(f"{scene}_on")
    print(f"| {scene} | {n} | {off:.3f} | {on:.3f} | {on / off:.2f} |")
PY
