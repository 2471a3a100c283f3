#!/usr/bin/env bash
# The scenes issue's measurement: obstacle_298k with chebyshev and the exact diagonal solve
# (80 steps, 2 threads), then each paper scene simulated with chebyshev and pictured: 1 s
# (500 steps of 2 ms) for the single dam breaks, 0.3 s (150 steps) for the two larger scenes,
# whose later steps cost several seconds each on 2 cores. Writes results/paper_scenes/ (summaries and
# PNGs; the frames stay in results/runs/, which git ignores). About 60 minutes on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/lib/pfbench.sh
out=results/paper_scenes
mkdir -p "$out"
for solver in chebyshev diagonal; do
  single run bench-scenes/obstacle_298k.json --solver "$solver" --steps 80 --threads 2 \
    --out "$out/obstacle_298k-$solver" --force --quiet
done
for spec in "dam_break_30k 500 1s" "dam_break_88k 500 1s" "double_dam_break_128k 150 0.3s" \
  "obstacle_298k 150 0.3s"; do
  set -- $spec
  run=results/runs/one-second/$1
  single run "bench-scenes/$1.json" --solver chebyshev --steps "$2" --threads 2 \
    --frames "$2" --out "$run" --force --quiet
  "$bin" snapshot "$run" --frame "$2" --view iso --out "$out/$1-$3-iso.png"
  "$bin" snapshot "bench-scenes/$1.json" --view iso --out "$out/$1-0s-iso.png"
  cp "$run/summary.json" "$out/$1-$3-summary.json"
done
