#!/usr/bin/env bash
# The solvers issue's measurement: dam_break_30k, 80 steps, 2 threads, both formulations,
# every solver. Writes results/solvers_30k/<formulation>/<solver>/{steps.csv,summary.json}.
# On a 2-core machine: about 15 minutes for selection; centered takes longer (jacobi to
# 1e-10 needs thousands of sweeps per outer iteration, ldlt factorises ~4e7 entries a step).
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/lib/pfbench.sh
solvers="cg cg:precond=jacobi cg-1 jacobi jacobi-1 ldlt chebyshev ldlt+chebyshev"
for formulation in selection centered; do
  list="$solvers"
  [ "$formulation" = selection ] && list="diagonal $list"
  for solver in $list; do
    dir="results/solvers_30k/$formulation/$(echo "$solver" | sed 's/[:=,]/_/g; s/+/-plus-/g')"
    single run bench-scenes/dam_break_30k.json --formulation "$formulation" \
      --solver "$solver" --steps 80 --threads 2 --out "$dir" --force --quiet \
      || echo "$formulation $solver: exit $?"
  done
done
