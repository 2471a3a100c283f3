#!/usr/bin/env bash
# The accelerators side by side (issue 14): the unaccelerated `jacobi-1`, fixed-rho
# Chebyshev (the paper's 0.925, and each scene's best fixed rho from a coarse sweep),
# `chebyshev:rho=adaptive` (no test run) and Anderson (`jacobi-1+anderson`, m = 5), on the
# same cases under the same stop rule, 2 threads, fixed 2 ms steps. STAGE selects a part:
#   sweeps   coarse rho sweeps (0.77-0.98, step 0.03) per paper scene -> results/accelerators/rho_<scene>/
#   table    Table 1's 80 steps, the four paper scenes, 3,3,1,1 trials -> results/accelerators/table/
#   whole    2 s of the 30k and 88k dam breaks, no reference run (as in
#            table1-whole.sh: whole trajectories separate); the 30k under the fixed 2 ms
#            step, the 88k under the CFL step (at 88k the fixed 2 ms step lets every solver
#            but the exact LDLT solve blow up from step 565-665, README "The 88k whole run,
#            fixed 2 ms step")              -> results/accelerators/whole/<scene>/<control>/
#   centered the 30k dam break in the centered formulation: one Jacobi sweep and Jacobi-
#            preconditioned CG under each accelerator (an ldlt step costs ~4 s at 30k;
#            the reference is jacobi-1 at tau/100, not ldlt, for the same reason)
#   params   sweeps of Anderson's m and the adaptive gate on the 88k dam break
# (default: all, in that order). BEST="r30 r88 r128 r298" passes the best fixed rho per scene
# to `table` and `whole` (default: read from the sweeps' sweep.json). STOP_ON=residual runs
# `table`, `whole` and `centered` under the residual stop measure (docs/design.md §5.1) into
# results/accelerators/residual/ (default: the paper's increment). TAUS=list sets the
# table's stop tolerances (default 1e-3,3e-3,1e-2); SCENES="..." the table's scenes (default
# the four); WHOLE="0" runs the whole run of the 30k scene alone ("1": the 88k);
# TIME_STEP=cfl or fixed:0.002 sets both scenes' control.
# On a 2-core machine (5424caf, 2026-12-19): sweeps 11 min, table 29 min, centered 2 min,
# params 3 min; whole (2026-12-20): 45 min at 30k, 3.0 h at 88k (9-49 min per solver).
set -euo pipefail
cd "$(dirname "$0")/.."
# BIN=path runs a binary built before (a copy outside target/, so that later builds do not
# change it mid-run); default: build this checkout's.
source scripts/lib/pfbench.sh
out=results/accelerators
stop_on=${STOP_ON:-increment}
runs=$out
[ "$stop_on" = increment ] || runs=$out/$stop_on
scenes=(dam_break_30k dam_break_88k double_dam_break_128k obstacle_298k)
stages=${STAGE:-"sweeps table whole centered params"}
best_of() { python3 -c "import json,sys; print(round(json.load(open(sys.argv[1]))['best']['value'], 4))" "$out/rho_$1/sweep.json"; }
solvers_for() { # the solvers of a scene: its best fixed rho beside the rest
  echo "jacobi-1,chebyshev,chebyshev:rho=$1,chebyshev:rho=adaptive,jacobi-1+anderson"
}
for stage in $stages; do
  case $stage in
  sweeps)
    for s in "${scenes[@]}"; do
      experiment sweep-rho "bench-scenes/$s.json" --values 0.77:0.98:0.03 --steps 80 --threads 2 \
        --out "$out/rho_$s" --force --quiet
    done ;;
  table)
    best=(${BEST:-$(for s in "${scenes[@]}"; do best_of "$s"; done)})
    for i in "${!scenes[@]}"; do
      s=${scenes[$i]}
      [[ " ${SCENES:-${scenes[*]}} " == *" $s "* ]] || continue
      experiment compare "bench-scenes/$s.json" --solvers "$(solvers_for "${best[$i]}")" \
        --tau "${TAUS:-1e-3,3e-3,1e-2}" --steps 80 --time-step fixed:0.002 --repeat "$([ "$i" -lt 2 ] && echo 3 || echo 1)" \
        --threads 2 --stop-on "$stop_on" --out "$runs/table/$s" --resume --quiet
    done ;;
  whole)
    best=(${BEST:-$(for s in "${scenes[@]}"; do best_of "$s"; done)})
    for i in ${WHOLE:-0 1}; do
      s=${scenes[$i]}
      step=${TIME_STEP:-$([ "$i" = 1 ] && echo cfl || echo fixed:0.002)}
      experiment compare "bench-scenes/$s.json" --solvers "$(solvers_for "${best[$i]}")" \
        --tau 1e-3 --duration 2 --time-step "$step" --repeat 1 --threads 2 \
        --reference none --stop-on "$stop_on" --out "$runs/whole/$s/$(control_dir "$step")" --resume --quiet
    done ;;
  centered)
    experiment compare bench-scenes/dam_break_30k.json --formulation centered \
      --solvers "jacobi-1,chebyshev,chebyshev:rho=adaptive,jacobi-1+anderson,cg:precond=jacobi,cg:precond=jacobi+chebyshev:rho=adaptive,cg:precond=jacobi+anderson" \
      --reference jacobi-1 --tau 1e-3 --steps 80 --repeat 1 --threads 2 --stop-on "$stop_on" --out "$runs/centered" --resume --quiet ;;
  params)
    experiment sweep-rho bench-scenes/dam_break_88k.json --solver jacobi-1+anderson --param m \
      --values 1:10:1 --steps 80 --threads 2 --out "$out/anderson_m" --force --quiet
    experiment sweep-rho bench-scenes/dam_break_88k.json --solver chebyshev:rho=adaptive --param gate \
      --values 0:6:1 --steps 80 --threads 2 --out "$out/adaptive_gate" --force --quiet ;;
  *) echo "unknown stage '$stage'" >&2; exit 2 ;;
  esac
done
