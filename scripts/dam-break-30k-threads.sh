#!/usr/bin/env bash
# The foundation's measurement: dam_break_30k with the exact diagonal backend, 80 steps, on
# 1 and 2 threads (summary.json records the peak resident memory). Writes
# results/dam_break_30k-threads/threads-N/{steps.csv,summary.json}. About 30 s on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/lib/pfbench.sh
out=results/dam_break_30k-threads
mkdir -p "$out"
for t in 1 2; do
  single run bench-scenes/dam_break_30k.json --solver diagonal \
    --steps 80 --threads "$t" --out "$out/threads-$t" --force
done
