#!/usr/bin/env bash
# Error against run time inside one time step (Wang 2015's plots) on the 30k dam break: the
# state after 60 steps of the exact diagonal solve, the paper's six solvers for 50 outer
# iterations each, 2 threads. Writes results/convergence_30k/.
# On a 2-core machine: about 2 minutes.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release -p pf-bench
./target/release/pfbench convergence bench-scenes/dam_break_30k.json --step 60 --threads 2 \
  --out results/convergence_30k --force --quiet
