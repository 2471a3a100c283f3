#!/usr/bin/env bash
# The committed work-precision result (results/precision/): a bank of start states per
# scene, then one step from every state with every solver, every outer iteration measured.
# Resumable: run it again after an interruption and it goes on with the cases not done.
# The state files (cases/*/states/*.state) and the cases' full curves are not committed;
# this script regenerates them, and bank.json's hashes tell whether they came out the same.
#
# Environment: SIZES (default "30k"), FORMULATIONS (default "selection"), BANK_TIMES (the
# bank's times; default: pfbench bank's eight), TIMES (those of them to measure; default:
# all), REPEAT (default 3), SOLVERS, PFBENCH (the binary).
set -euo pipefail
cd "$(dirname "$0")/../.."
PFBENCH=${PFBENCH:-target/release/pfbench}
[ -x "$PFBENCH" ] || cargo build --release -p pf-bench
SIZES=${SIZES:-30k}
FORMULATIONS=${FORMULATIONS:-selection}
REPEAT=${REPEAT:-3}
# The Table 1 solvers, the sweep's best rho at 30k beside the paper's, adaptive rho, Anderson.
SOLVERS=${SOLVERS:-diagonal,jacobi,jacobi-1,cg,cg-1,ldlt,chebyshev,chebyshev:rho=0.89,chebyshev:rho=adaptive,jacobi-1+anderson}
for size in $SIZES; do
  bank=results/precision/bank_$size
  bank_times=()
  [ -n "${BANK_TIMES:-}" ] && bank_times=(--times "$BANK_TIMES")
  "$PFBENCH" bank "bench-scenes/dam_break_$size.json" "${bank_times[@]}" --out "$bank" \
    --resume --quiet
  for formulation in ${FORMULATIONS//,/ }; do
    times=()
    [ -n "${TIMES:-}" ] && times=(--times "$TIMES")
    "$PFBENCH" precision "$bank" "${times[@]}" --formulations "$formulation" \
      --relaxations none,neighbor_count --solvers "$SOLVERS" --repeat "$REPEAT" \
      --out "results/precision/dam_break_${size}_$formulation" --resume
  done
done
