#!/usr/bin/env bash
# The pit's factor of safety after each excavation part against the walls' stiffness
# (issue 19): `iksph safety cases/pit_walls_plastic.toml` after parts 1-4 for E_R/E_F =
# 2, 5, 10, 20, one search per ratio (all chosen stages at once, --jobs 2), to a bracket of
# TOLERANCE (default 2 %), trials limited to 6 s. Then factors.csv and factors.png in OUT.
# The study adds the `hourglass` effect to the scene's own: without it issue 17's
# particle-scale mode keeps the pit from coming to rest (after part 1 and 13 s of damping the
# fastest particle still moved at 2 cm/s), and the search needs each stage's end at rest.
# Before the mode control the study ran at alpha = beta = 2 instead (cases/README.md says
# what that gave). SPACING defaults to the scene's 0.5 m.
#   perf/safety_pit/run_study.sh OUT [SPACING] [BINARY] [RATIOS] [PARTS] [TOLERANCE]
set -euo pipefail
out=$1 spacing=${2:-0.5}
src=$(cd "$(dirname "$0")/../.." && pwd)
binary=${3:-$src/build/release/apps/iksph}
ratios=${4:-2 5 10 20} parts=${5:-1 2 3 4} tolerance=${6:-0.02}
mkdir -p "$out"
stages=()
for part in $parts; do stages+=(--stage "excavate part $part"); done
for ratio in $ratios; do
  "$binary" safety "$src/cases/pit_walls_plastic.toml" "${stages[@]}" --range 0.5,4 \
    --tolerance "$tolerance" --jobs 2 --no-figures --out "$out/ratio_$ratio" \
    --set walls.stiffness_ratio="$ratio" --set scene.spacing="$spacing" \
    --set 'scene.effects=["gravity","damping","viscosity","excavation","hourglass"]' \
    --set safety.time_limit=6 \
    | grep -E "F = [0-9.]+ \(it|warning" || true
done
/usr/bin/python3 "$src/perf/safety_pit/plot_factors.py" "$out"
