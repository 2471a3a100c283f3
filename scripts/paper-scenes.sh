#!/usr/bin/env bash
# The scenes issue's measurement: obstacle_298k with chebyshev and the exact diagonal solve
# (80 steps, 2 threads), then each paper scene simulated for 1 s (500 steps of 2 ms) with
# chebyshev and pictured. Writes results/paper_scenes/ (summaries and PNGs; the frames stay
# in results/runs/, which git ignores). About 25 minutes on a 2-core machine.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release -p pf-bench
bin=./target/release/pfbench
out=results/paper_scenes
mkdir -p "$out"
for solver in chebyshev diagonal; do
  $bin run bench-scenes/obstacle_298k.json --solver "$solver" --steps 80 --threads 2 \
    --out "$out/obstacle_298k-$solver" --force --quiet
done
for scene in dam_break_30k dam_break_88k double_dam_break_128k obstacle_298k; do
  run=results/runs/one-second/$scene
  $bin run "bench-scenes/$scene.json" --solver chebyshev --steps 500 --threads 2 \
    --frames 500 --out "$run" --force --quiet
  $bin snapshot "$run" --frame 500 --view iso --out "$out/$scene-1s-iso.png"
  $bin snapshot "bench-scenes/$scene.json" --view iso --out "$out/$scene-0s-iso.png"
  cp "$run/summary.json" "$out/$scene-1s-summary.json"
done
