#!/usr/bin/env bash
# Times the full pit_walls case (50,400 particles, 13,000 steps, stage-end frames) with the
# given binaries, on 1 and 2 threads, REPS times each, interleaved, checking before every
# 2-thread run (and at the end) that both cores are free (two busy loops side by side: user
# time about twice wall time, about 2.3 s wall when the machine is quiet).
#   perf/pit_timing.sh REPS BINARY...     e.g. perf/pit_timing.sh 3 build/release/apps/iksph
# With PIT_TIMING_KEEP=DIR the last run's results folder is kept there.
set -euo pipefail
reps=$1
shift
scene=$(cd "$(dirname "$0")/.." && pwd)/cases/pit_walls.toml
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
both_cores() {
  /usr/bin/time -f "both-cores check: wall %e s, user %U s (free: user about 2 x wall)" \
    bash -c 'for k in 1 2; do (for ((i = 0; i < 2000000; ++i)); do :; done) & done; wait'
}
both_cores
for ((r = 1; r <= reps; ++r)); do
  for threads in 2 1; do
    for binary in "$@"; do
      # The other tenants come and go: a 2-thread run is only as good as the check before it.
      if [ "$threads" = 2 ]; then both_cores; fi
      start=$(date +%s.%N)
      "$binary" run "$scene" --out "$work/run" --quiet --no-figures --threads "$threads" >/dev/null
      end=$(date +%s.%N)
      /usr/bin/python3 - "$work/run/summary.json" "$binary" "$threads" "$r" "$start" "$end" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
wall = float(sys.argv[6]) - float(sys.argv[5])
phases = " ".join(f"{k} {v:.1f}" for k, v in s["phases"].items() if v > 0.05)
print(f"{sys.argv[2]} threads {sys.argv[3]} rep {sys.argv[4]}: {wall:.1f} s, "
      f"{s['ms_per_step']:.2f} ms/step, failed {s['failed_count']}, "
      f"hash {s['state_hash']}; phases (s): {phases}", flush=True)
PY
    done
  done
done
if [ -n "${PIT_TIMING_KEEP:-}" ]; then rm -rf "$PIT_TIMING_KEEP" && cp -r "$work/run" "$PIT_TIMING_KEEP"; fi
both_cores
