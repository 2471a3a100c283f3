#!/usr/bin/env bash
# Table 1 over whole runs: the 30k and 88k dam breaks for 2 s of simulated time, the
# paper's six solvers at tau = 1e-3, under both time-step controls: a fixed 2 ms step and
# the CFL step (the paper's setting), one trial each, 2 threads, phases of 0.25 s. Writes
# results/table1_whole/fixed_2ms/ and results/table1_whole/cfl/. SCENES="..." runs a
# subset, CONTROLS="cfl" one control; --resume keeps the cases already complete, so a run
# cut off by the end of a session goes on where it stopped. The deviation bound is off
# (--max-deviation 1000): after 2 s of a splashing flow every run, the reference included,
# is about 10 d from every other (the trajectories separate), which measures the flow's
# sensitivity, not a solver's error; the physical artifacts (an early end, escapes, the
# density error) still count. On a 2-core machine: hours. At 30k with the fixed 2 ms step:
# the reference 29 min (K_max in 970 of 1000 steps), the six solvers 65 min in all
# (commit 602fb8b); 88k is about 3 times that.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release -p pf-bench
scenes=${SCENES:-"dam_break_30k dam_break_88k"}
files=()
for s in $scenes; do files+=("bench-scenes/$s.json"); done
for control in ${CONTROLS:-fixed:0.002 cfl}; do
  name=$([ "$control" = cfl ] && echo cfl || echo fixed_2ms)
  ./target/release/pfbench compare "${files[@]}" --duration 2 --time-step "$control" \
    --tau 1e-3 --repeat 1 --max-deviation 1000 --threads 2 \
    --out "${OUT:-results/table1_whole}/$name" --resume
done
