#!/usr/bin/env bash
# The stability suite: every scene of bench-scenes/stability/ with every solver in both
# formulations, and the Chebyshev parameter grid on its base case, 2 threads. Writes
# results/stability/ (stability.md, stability.csv, stability.json, heat maps, cases/).
# On a 2-core machine: about 5 minutes.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/lib/pfbench.sh
experiment stability --threads 2 --out results/stability --force --quiet
