#!/usr/bin/env bash
# A/B of two pfbench binaries on one scene: `run --passes 3 --steps 100`, the binaries
# alternating, then the median [range] over the trials of each one's mean step and parts
# (ms). The pairs of README's Performance section were measured with it.
# Usage: scripts/ab.sh BIN_A BIN_B [SCENE] [TRIALS] [THREADS]
#        (defaults: bench-scenes/dam_break_30k.json, 3, 2; runs go to $AB_OUT or a temp dir)
set -euo pipefail
a=$(realpath "$1"); b=$(realpath "$2")
cd "$(dirname "$0")/.."
scene=${3:-bench-scenes/dam_break_30k.json}; trials=${4:-3}; threads=${5:-2}
out=${AB_OUT:-$(mktemp -d)}
for k in $(seq "$trials"); do
    for tag in A B; do
        if [ "$tag" = A ]; then bin=$a; else bin=$b; fi
        "$bin" run "$scene" --passes 3 --steps 100 --threads "$threads" \
            --out "$out/$tag-$k" --force --quiet
    done
done
python3 - "$out" "$trials" <<'PY'
import json, statistics, sys
out, trials = sys.argv[1], int(sys.argv[2])
keys = ["mean_ms_per_step", "mean_local_ms", "mean_global_ms", "mean_neighbour_ms", "mean_other_ms"]
for tag in "AB":
    runs = [json.load(open(f"{out}/{tag}-{k}/summary.json"))["figures"] for k in range(1, trials + 1)]
    cells = []
    for key in keys:
        v = [r[key] for r in runs]
        cells.append(f"{key.replace('mean_', '')}={statistics.median(v):.2f} [{min(v):.2f}-{max(v):.2f}]")
    print(tag, " ".join(cells))
PY
echo "runs in $out (steps.csv of each trial)"
