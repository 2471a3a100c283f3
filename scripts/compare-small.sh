#!/usr/bin/env bash
# `pfbench compare` with its defaults (no scene: the built-in small dam break, the paper's
# six solvers, tau 1e-3, 1e-2 and 1e-4, a reference run), kept under results/compare_small/.
# On a 2-core machine: about a minute.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/lib/pfbench.sh
experiment compare --threads 2 --out results/compare_small --force --quiet
