#!/usr/bin/env bash
# The paper's Table 1: its four scenes, its six solvers, 80 steps of a fixed 2 ms from the
# same start state under the same stop rule (tau = 1e-3, K_max = 100; 3e-3 and 1e-2 as
# further points of the accuracy-against-time plots), REPEAT trials each, interleaved
# (default 3,3,1,1: three for 30k and 88k, one for the big scenes; 3 for a SCENES subset), a
# reference run per scene (the exact diagonal solve at tau = 1e-5), 2 threads. Writes
# results/table1/ (table.md, table.csv, table.json, plan.json, cases/, plots). SCENES="..."
# runs a subset, OUT=DIR writes elsewhere, REPEAT=N (or one count per scene) sets the trials.
# On a 2-core machine (533db13, the AMD EPYC VM, 2026-12-21): 30k 6 minutes, 88k 10 and
# 128k 11 (30 and 24 in a slowed sitting), 298k 21 with one trial.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/lib/pfbench.sh
scenes=${SCENES:-"dam_break_30k dam_break_88k double_dam_break_128k obstacle_298k"}
repeat=${REPEAT:-$([ -z "${SCENES:-}" ] && echo 3,3,1,1 || echo 3)}
files=()
for s in $scenes; do files+=("bench-scenes/$s.json"); done
experiment compare "${files[@]}" --tau 1e-3,3e-3,1e-2 --steps 80 \
  --time-step fixed:0.002 --repeat "$repeat" --threads 2 \
  --out "${OUT:-results/table1}" --force
