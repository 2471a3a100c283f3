#!/usr/bin/env bash
# The stability frontiers: every solver of the stability suite in both formulations, along
# the seven stress axes, two searches per line (the scene's start and a jittered one), one
# thread per probe (the scenes have about a thousand particles). Writes results/frontier/
# (frontier.md, frontier.csv, frontier.json, a chart per axis, cases/). Resumable: a rerun
# keeps every probe this build completed and runs the rest of the search.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/lib/pfbench.sh
experiment frontier --threads 1 --out "${OUT:-results/frontier}" --resume --quiet "$@"
