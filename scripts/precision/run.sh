#!/usr/bin/env bash
# The work-precision result (results/precision/): a bank of start states of the 30k dam
# break at the bank's eight default times (0.05 to 2.0 s: calm fall, first impact, the wave
# at the far wall, splash, settling), then one step from every state with ten
# solvers under both relaxations, every outer iteration measured, 3 interleaved trials;
# then a second sitting of one trial, to see whether the ranking holds. Resumable: run it
# again after an interruption and it goes on with the cases not done (cases made by
# another build are run again).
#
# The state files (bank_*/cases/*/states/*.state) and the measured cases' full curves are
# not committed; this script regenerates them, and bank.json's hashes tell whether the
# states came out the same.
#
# Environment: SIZES (default "30k"; "30k 88k" adds the 88k dam break), FORMULATIONS
# (default "selection"), BANK_TIMES (default: the bank's eight), REPEAT (default 3),
# SOLVERS, SITTING2 (default 1: the second sitting; 0: none), STUDIES (default 0; 1: the
# side studies below), LARGE (default 0; 1: the 128k double dam break and the 298k
# obstacle scene, below), TRIALS88 (default 0; 1: three trials at four 88k states, below),
# PFBENCH (the binary). The committed result: the defaults with
# SITTING2=0 (the 30k dam break at its eight states), its second sitting from an earlier run
# with BANK_TIMES=0.15,0.5,1.0; then SIZES=88k REPEAT=1 SITTING2=0 (the 88k dam break at its
# eight states, one trial), its second sitting from an earlier run with BANK_TIMES=0.15,0.5;
# then STUDIES=1 SITTING2=0, then LARGE=1 SIZES= SITTING2=0 (the 128k and 298k scenes), then
# TRIALS88=1 SIZES= SITTING2=0 with PFBENCH set to a build of the 88k report's commit.
set -euo pipefail
cd "$(dirname "$0")/../.."
PFBENCH=${PFBENCH:-target/release/pfbench}
[ -x "$PFBENCH" ] || cargo build --release -p pf-bench
SIZES=${SIZES-30k}
FORMULATIONS=${FORMULATIONS:-selection}
BANK_TIMES=${BANK_TIMES:-}
REPEAT=${REPEAT:-3}
SITTING2=${SITTING2:-1}
# The Table 1 solvers, the sweep's best rho at 30k (results/accelerators/rho_dam_break_30k)
# beside the paper's 0.925, adaptive rho, Anderson.
SOLVERS=${SOLVERS:-diagonal,jacobi,jacobi-1,cg,cg-1,ldlt,chebyshev,chebyshev:rho=0.89,chebyshev:rho=adaptive,jacobi-1+anderson}
precision() { # precision BANK OUT FORMULATION REPEAT [OPTION...]
  "$PFBENCH" precision "$1" --formulations "$3" --relaxations none,neighbor_count \
    --solvers "$SOLVERS" --repeat "$4" --out "$2" --resume --quiet "${@:5}"
}
for size in $SIZES; do
  bank=results/precision/bank_$size
  "$PFBENCH" bank "bench-scenes/dam_break_$size.json" ${BANK_TIMES:+--times "$BANK_TIMES"} \
    --out "$bank" --resume --quiet
  for formulation in ${FORMULATIONS//,/ }; do
    out=results/precision/dam_break_${size}_$formulation
    precision "$bank" "$out" "$formulation" "$REPEAT"
    [ "$SITTING2" = 1 ] && precision "$bank" "${out}_sitting2" "$formulation" 1
  done
done
# The side studies (STUDIES=1): the centered formulation on the eight 30k states, the
# process's CPU time on 1 and 2 threads, and the damped relaxation s_j = gamma n_j.
if [ "${STUDIES:-0}" = 1 ]; then
  b=results/precision/bank_30k
  "$PFBENCH" precision "$b" --formulations centered --relaxations none,neighbor_count \
    --solvers jacobi-1,cg-1,ldlt,chebyshev,chebyshev:rho=adaptive,jacobi-1+anderson --repeat 1 \
    --out results/precision/dam_break_30k_centered --resume --quiet
  for t in 1 2; do
    "$PFBENCH" precision "$b" --times 0.5 --relaxations none \
      --solvers jacobi-1,cg-1,ldlt,chebyshev,jacobi-1+anderson --repeat 2 --threads "$t" \
      --out "results/precision/dam_break_30k_selection_threads$t" --resume --quiet
  done
  "$PFBENCH" precision "$b" --relaxations damped:0.5,damped:0.25 \
    --solvers jacobi-1,cg-1,chebyshev,chebyshev:rho=adaptive,jacobi-1+anderson --repeat 1 \
    --out results/precision/dam_break_30k_selection_damped --resume --quiet
fi
# The large scenes (LARGE=1): four states each (0.05 to 0.5 s), seven solvers, 1 trial (CPU
# time and counted work carry their ranking).
if [ "${LARGE:-0}" = 1 ]; then
  large=jacobi-1,cg-1,ldlt,chebyshev,chebyshev:rho=0.89,chebyshev:rho=adaptive,jacobi-1+anderson
  for pair in "128k double_dam_break_128k" "298k obstacle_298k"; do
    set -- $pair
    "$PFBENCH" bank "bench-scenes/$2.json" --times 0.05,0.15,0.3,0.5 \
      --out "results/precision/bank_$1" --resume --quiet
    "$PFBENCH" precision "results/precision/bank_$1" --relaxations none,neighbor_count \
      --solvers "$large" --repeat 1 --out "results/precision/$2_selection" --resume --quiet
  done
fi
# Three interleaved trials at the 88k dam break's first four states (TRIALS88=1), for the
# spread its one trial does not show; the committed result was measured with the build of
# the one-trial report (bank.json's hashes tell whether the states came out the same).
if [ "${TRIALS88:-0}" = 1 ]; then
  "$PFBENCH" bank bench-scenes/dam_break_88k.json --out results/precision/bank_88k --resume --quiet
  precision results/precision/bank_88k results/precision/dam_break_88k_selection_trials3 \
    selection 3 --times 0.05,0.15,0.3,0.5
fi
# The pages without links to the uncommitted cases: each page is written with its cases
# moved out of the result directory, and moved back.
aside=$(mktemp -d)
for dir in results/precision/*_selection*/ results/precision/*_centered/; do
  dir=${dir%/}
  mv "$dir/cases" "$aside/cases"
  "$PFBENCH" report "$dir" > /dev/null
  mv "$aside/cases" "$dir/cases"
done
rmdir "$aside"
