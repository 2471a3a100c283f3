#!/usr/bin/env bash
# Error against run time inside one time step (Wang 2015's plots) on the 30k dam break: the
# state after 60 steps of the exact diagonal solve, the paper's six solvers for 200 outer
# iterations each, 2 threads, against the fixed point of that step (the diagonal solve to
# tau = 1e-10, at most 2000 iterations); once with the scene's relaxation (neighbor_count,
# whose iteration stalls near 5e-4 d: no fixed point is reached) and once with relaxation
# none (which converges). Writes results/convergence_30k/ and results/convergence_30k_none/.
# On a 2-core machine: about 5 minutes.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/lib/pfbench.sh
experiment convergence bench-scenes/dam_break_30k.json --step 60 --threads 2 \
  --iterations 200 --out results/convergence_30k --force --quiet
experiment convergence bench-scenes/dam_break_30k.json --step 60 --threads 2 \
  --iterations 200 --relaxation none --out results/convergence_30k_none --force --quiet
