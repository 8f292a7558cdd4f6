#!/usr/bin/env bash
# The pit case's steps per second against the thread count, one prepared run per count:
#   perf/scaling.sh BINARY STEPS REPS "1 2 4 8 16" [OUT.csv]
# Each count runs REPS times, interleaved with the others (1 2 4 ... 1 2 4 ...), STEPS steps
# from the start of pit_walls (the balance stage: the same work per step as the later
# stages to about 10 %, perf/RESULTS.md), and the best and median steps per second of each
# count are printed (the step's phases from summary.json: not the set-up, not the frames
# written) with the speed-up against the best run of the first count, and every run's
# state_hash, which must be one and the same. For a machine lent for minutes: build, then e.g.
#   perf/scaling.sh build/release/apps/iksph 1000 3 "1 2 4 8 16" "$OUT/scaling.csv"
set -euo pipefail
binary=$1 steps=$2 reps=$3 counts=$4 csv=${5:-}
scene=$(cd "$(dirname "$0")/.." && pwd)/cases/pit_walls.toml
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
for ((r = 0; r < reps; ++r)); do
  for threads in $counts; do
    "$binary" run "$scene" --out "$work/run" --quiet --no-figures --threads "$threads" \
      --max-steps "$steps" >/dev/null
    cp "$work/run/summary.json" "$work/t${threads}_r${r}.json"
  done
done
/usr/bin/python3 - "$work" "$reps" "$steps" "$csv" $counts <<'PY'
import json, statistics, sys
work, reps, steps, csv, counts = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4], sys.argv[5:]
rows, hashes = [], set()
for t in counts:
    runs = [json.load(open(f"{work}/t{t}_r{r}.json")) for r in range(reps)]
    hashes.update(run["state_hash"] for run in runs)
    # steps per second of the stepping alone: its phases, not the set-up or the frames
    rates = [steps / sum(v for k, v in run["phases"].items() if k != "output") for run in runs]
    pairs = [run["phases"]["pairs"] for run in runs]
    rows.append((int(t), max(rates), statistics.median(rates), min(pairs)))
base = rows[0][1]
print(f"{'threads':>7} {'best steps/s':>12} {'median':>8} {'speed-up':>8} {'pairs (s)':>9}")
for t, best, median, pairs in rows:
    print(f"{t:>7} {best:>12.1f} {median:>8.1f} {best / base:>8.2f} {pairs:>9.3f}")
print("state_hash:", " ".join(sorted(hashes)), "(one value: the same bits on every count)")
if csv:
    with open(csv, "w") as f:
        f.write("threads,best_steps_per_s,median_steps_per_s,speedup,least_pairs_s\n")
        for t, best, median, pairs in rows:
            f.write(f"{t},{best:.3f},{median:.3f},{best / base:.3f},{pairs:.4f}\n")
PY
