#!/usr/bin/env bash
# SPHERIC test 2 (the MARIN dam break with a box, Kleefsman et al. 2005) against the
# experiment: the water heights at the four gauges, 0-6 s, per solver, into
# results/validation/. SOLVERS="..." picks the solvers (default: the default solver
# `diagonal` and Table 1's six), RADII="..." the particle radii (default 0.02 m; the
# resolution study runs RADII=0.025,0.02,0.015 with one solver, OUT=results/validation_resolution);
# BIN=... uses a built binary; --resume keeps the cases the same build already completed.
# On a 2-core machine (5424caf, 2026-12-19) each 6 s run at r = 20 mm (9,360 particles) takes
# 1-1.7 minutes (the seven: 8.6 min); the resolution study 7.7 min.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/lib/pfbench.sh
experiment validate bench-scenes/validation/spheric_test2.json \
  --solvers "${SOLVERS:-diagonal,cg-1,cg,ldlt,jacobi-1,jacobi,chebyshev}" \
  --radii "${RADII:-0.02}" --duration 6 --threads 2 \
  --out "${OUT:-results/validation}" --resume --quiet
