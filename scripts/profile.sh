#!/usr/bin/env bash
# Where the time of a step goes: samples `pfbench run` of a scene (default dam_break_30k)
# at 3 outer passes per step with perf (DWARF call graphs, so inlined code is seen), then
# charges every sample to the innermost function of pfbench's own crates on its stack
# (scripts/profile-attribute.py). Needs Linux perf (Debian: linux-perf) and python3.
# Usage: scripts/profile.sh [SCENE] [THREADS] [STEPS]   (defaults: 30k, 2, 40)
set -euo pipefail
cd "$(dirname "$0")/.."
scene=${1:-bench-scenes/dam_break_30k.json}
threads=${2:-2}
steps=${3:-40}
cargo build --release -p pf-bench
data=$(mktemp -d)
perf record -F 999 --call-graph dwarf,16384 -o "$data/perf.data" \
    ./target/release/pfbench run "$scene" --passes 3 --steps "$steps" --threads "$threads" \
    --out "$data/run" --force --quiet 2> "$data/record.log"
perf script -i "$data/perf.data" --inline --full-source-path -F ip,sym,srcline 2>/dev/null |
    python3 scripts/profile-attribute.py ${LINES_SHOWN:-12}
rm -rf "$data"
