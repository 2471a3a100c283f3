#!/usr/bin/env bash
# Table 1 over whole runs: the 30k and 88k dam breaks for 2 s of simulated time, the
# paper's six solvers at tau = 1e-3, under both time-step controls: a fixed 2 ms step and
# the CFL step (the paper's setting), one trial each, 2 threads, phases of 0.25 s. Writes
# results/table1_whole/<scene>/fixed_2ms/ and results/table1_whole/<scene>/cfl/, and (with the
# 30k fixed step) `cg-1` with the speed-gain bound in results/table1_whole/dam_break_30k/fixed_2ms_speed_gain/.
# SCENES="..." runs a subset, CONTROLS="cfl" one control; BIN=... uses a built binary
# (copy it out of target/ first, so that a build cannot change it during the hours of a
# run); --resume keeps the cases the same build already completed, so a run cut off by
# the end of a session goes on where it stopped (with the same BIN).
#
# No reference run by default (REFERENCE=none; REFERENCE=diagonal runs one): after 2 s of a
# splashing flow every run, the reference included, is about 10 d from every other (the
# trajectories separate), and the reference does not converge (at 30k with the fixed 2 ms
# step it ended 970 of its 1000 steps at K_max and took 29 min), so a deviation measures
# the flow's sensitivity, not a solver's error. The physical artifacts (an early end, a
# blow-up, escapes, the density error) still count. On a 2-core machine: hours; at 30k
# with the fixed 2 ms step the six solvers took 65 min in all (commit 602fb8b), 88k is
# about 3 times that.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/lib/pfbench.sh
for s in ${SCENES:-dam_break_30k dam_break_88k}; do
  for control in ${CONTROLS:-fixed:0.002 cfl}; do
    name=$([ "$control" = cfl ] && echo cfl || echo fixed_2ms)
    experiment compare "bench-scenes/$s.json" --duration 2 --time-step "$control" \
      --tau 1e-3 --repeat 1 --reference "${REFERENCE:-none}" --max-deviation 1000 \
      --threads 2 --out "${OUT:-results/table1_whole}/$s/$name" --resume
  done
done
# `cg-1`, which diverges in the 30k run under the fixed 2 ms step, once more with the
# speed-gain bound (README, "With the speed-gain bound"), when that run is among these.
if [[ " ${SCENES:-dam_break_30k} " == *" dam_break_30k "* && " ${CONTROLS:-fixed:0.002} " == *" fixed:0.002 "* ]]; then
  experiment compare bench-scenes/dam_break_30k.json --solvers cg-1 --max-speed-gain 0.05 \
    --duration 2 --time-step fixed:0.002 --tau 1e-3 --repeat 1 --reference none \
    --max-deviation 1000 --threads 2 --out "${OUT:-results/table1_whole}/dam_break_30k/fixed_2ms_speed_gain" \
    --resume
fi
