#!/usr/bin/env bash
# The paper's Figure 4: mean time per step of the first 80 steps of the 88k dam break against
# Chebyshev's rho from 0.80 to 0.99, on 2 threads; then `tune-rho`, the paper's way of
# choosing rho without a sweep. Writes results/rho_sweep_88k/ (sweep.csv, sweep.json,
# sweep_ms.png/svg, sweep_iterations.png/svg, cases/, tune-rho.txt, tune-rho/), and a coarse sweep over
# 0.30-0.99 to results/rho_sweep_88k_wide/ (the paper's range holds no clear minimum here).
# On a 2-core machine: about 17 minutes (44 runs of 80 steps at ~0.2 s, then the search).
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/lib/pfbench.sh
out=results/rho_sweep_88k
experiment sweep-rho bench-scenes/dam_break_88k.json --rho 0.80:0.99:0.01 \
  --steps 80 --threads 2 --out "$out" --force
single tune-rho bench-scenes/dam_break_88k.json --threads 2 --quiet \
  --out "$out/tune-rho" --force \
  | tee "$out/tune-rho.txt"
experiment sweep-rho bench-scenes/dam_break_88k.json --rho 0.30:0.99:0.03 \
  --steps 80 --threads 2 --out results/rho_sweep_88k_wide --force
