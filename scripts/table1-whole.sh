#!/usr/bin/env bash
# Table 1 over whole runs: the 30k and 88k dam breaks for 2 s of simulated time, the
# paper's six solvers at tau = 1e-3, under both time-step controls: a fixed 2 ms step and
# the CFL step (the paper's setting), one trial each, 2 threads, phases of 0.25 s. Writes
# results/table1_whole/<scene>/fixed_2ms/ and results/table1_whole/<scene>/cfl/, and (with the
# 30k fixed step) pictures of the `jacobi-1` run in results/table1_whole/dam_break_30k/fixed_2ms/pictures/
# and `cg-1` with the speed-gain bound in results/table1_whole/dam_break_30k/fixed_2ms_speed_gain/.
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
# the six solvers took 54 min with the fixed 2 ms step and 50 min with the CFL step (533db13,
# AMD EPYC VM); at 88k 4.6 h and 5.1 h of steps (be25754).
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/lib/pfbench.sh
scenes=${SCENES:-dam_break_30k dam_break_88k}
controls=${CONTROLS:-fixed:0.002 cfl}
out=${OUT:-results/table1_whole}
# One whole run: scene $1, time-step control $2, into $3; further arguments go to compare.
whole() {
  experiment compare "bench-scenes/$1.json" --duration 2 --time-step "$2" \
    --tau 1e-3 --repeat 1 --reference "${REFERENCE:-none}" --max-deviation 1000 \
    --threads 2 --out "$3" --resume "${@:4}"
}
for s in $scenes; do
  for control in $controls; do
    whole "$s" "$control" "$out/$s/$(control_dir "$control")"
  done
done
# With the 30k run under the fixed 2 ms step among these, two more runs of it:
# - pictures of the flow: `jacobi-1` again alone with frames every 0.5 s (the same run as the
#   table's: 2 threads, results bitwise equal to the compare case), an iso view at 0, 0.5, 1,
#   1.5 and 2 s, into <that run's directory>/pictures/ (run again on every call: 16 min at 533db13 on the AMD VM);
# - `cg-1`, which diverges there, once more with the speed-gain bound (README, "With the
#   speed-gain bound").
if [[ " $scenes " == *" dam_break_30k "* && " $controls " == *" fixed:0.002 "* ]]; then
  pics=$out/dam_break_30k/fixed_2ms/pictures
  run=results/runs/table1-whole-pictures/jacobi-1
  mkdir -p "$pics"
  single run bench-scenes/dam_break_30k.json --solver jacobi-1 --steps 1000 --threads 2 \
    --frames 250 --out "$run" --force --quiet
  "$bin" snapshot bench-scenes/dam_break_30k.json --view iso --out "$pics/jacobi-1-0s-iso.png"
  for f in "250 0.5s" "500 1s" "750 1.5s" "1000 2s"; do
    set -- $f
    "$bin" snapshot "$run" --frame "$1" --view iso --out "$pics/jacobi-1-$2-iso.png"
  done
  cp "$run/summary.json" "$pics/jacobi-1-summary.json"
  whole dam_break_30k fixed:0.002 "$out/dam_break_30k/fixed_2ms_speed_gain" \
    --solvers cg-1 --max-speed-gain 0.05
fi
