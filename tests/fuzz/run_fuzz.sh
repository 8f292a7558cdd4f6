#!/usr/bin/env bash
# Fuzzes the scene parser for SECONDS (default 60), seeded from cases/ and tests/bad_scenes.
# Exit 0 when the run found no crash, hang or sanitizer report; the reproducer is kept in
# build/fuzz/findings otherwise. Usage: run_fuzz.sh FUZZ_BINARY [SECONDS]
set -euo pipefail
binary=$(realpath "$1")
seconds=${2:-60}
root=$(cd "$(dirname "$0")/../.." && pwd)
work=$(dirname "$binary")
corpus=$work/corpus
findings=$work/findings
mkdir -p "$corpus" "$findings"
cp "$root"/cases/*.toml "$root"/tests/bad_scenes/*.toml "$root"/tests/fuzz/regressions/* "$corpus"/
# A hang is an input that takes over 10 s; inputs are capped at 64 kB (scenes are a few kB).
"$binary" "$corpus" -max_total_time="$seconds" -timeout=10 -max_len=65536 \
  -dict="$root/tests/fuzz/scene.dict" -artifact_prefix="$findings/" -print_final_stats=1 \
  -close_fd_mask=1 2>&1 | tail -n 25
echo "fuzz: ${seconds} s without a finding"
