#!/usr/bin/env bash
# Submits a planned experiment to SLURM: one array task per group of its plan (`pfbench work
# DIR --array`, SLURM_ARRAY_TASK_ID being the group index; --cpus-per-task from the plan's
# threads), then `pfbench collect DIR` with --dependency=afterok:<array> and
# --kill-on-invalid-dep=yes, so that the report is written only when every task succeeded.
#
#   scripts/slurm/submit.sh DIR [--missing] [sbatch options...]
#
# DIR comes from `pfbench plan EXPERIMENT ARGS... --out DIR` and must be on a filesystem
# every node sees, as must the pfbench binary (PFBENCH=/shared/path/pfbench; default: the
# `pfbench` on PATH, resolved to an absolute path here). --missing submits only the groups
# with cases not complete (after failed or cancelled tasks); complete cases are never redone
# either way. Other options go to both sbatch calls (e.g. --partition=..., --time=...).
# Prints the job ids and how to watch them; task logs go to DIR/slurm/.
set -euo pipefail
if [ $# -lt 1 ] || [ "${1:-}" = "-h" ] || [ "${1:-}" = "--help" ]; then
  sed -n '2,15p' "$0" | sed 's/^# \{0,1\}//'
  exit 2
fi
dir=$(realpath "$1")
shift
missing=0
if [ "${1:-}" = "--missing" ]; then
  missing=1
  shift
fi
pfbench=$(command -v "${PFBENCH:-pfbench}" || true)
if [ -z "$pfbench" ]; then
  echo "submit.sh: no pfbench binary (set PFBENCH=/path/to/pfbench on a shared filesystem)" >&2
  exit 1
fi
pfbench=$(realpath "$pfbench")
if [ ! -f "$dir/plan.json" ]; then
  echo "submit.sh: $dir/plan.json: no plan (write one with pfbench plan ... --out $dir)" >&2
  exit 1
fi

# The group table: index, threads, complete, cases, ids (tab-separated, after a header).
table=$("$pfbench" work "$dir" --groups)
selected=$(echo "$table" | awk -F'\t' -v m="$missing" '!/^#/ && (m == 0 || $3 < $4) { print $1 }' | paste -sd, -)
threads=$(echo "$table" | awk -F'\t' -v m="$missing" '!/^#/ && (m == 0 || $3 < $4) && $2 > t { t = $2 } END { print t + 0 }')
mkdir -p "$dir/slurm"
if [ -z "$selected" ]; then
  echo "every case of $dir is complete; submitting the collect job alone"
  dependency=()
else
  array=$(sbatch --parsable --job-name=pfbench-work --array="$selected" \
    --cpus-per-task="$threads" --output="$dir/slurm/work-%A_%a.log" "$@" \
    --wrap "exec '$pfbench' work '$dir' --array")
  array=${array%%;*}
  echo "array job $array: groups $selected, $threads CPUs per task"
  dependency=(--dependency="afterok:$array" --kill-on-invalid-dep=yes)
fi
collect=$(sbatch --parsable --job-name=pfbench-collect --cpus-per-task=1 \
  --output="$dir/slurm/collect-%j.log" ${dependency[@]+"${dependency[@]}"} "$@" \
  --wrap "exec '$pfbench' collect '$dir'")
collect=${collect%%;*}
echo "collect job $collect (runs when every array task succeeded; cancelled otherwise)"
echo "watch:  squeue -j ${array:+$array,}$collect    logs: $dir/slurm/"
echo "after failed or cancelled tasks: $0 $dir --missing"
echo "ids: ${array:-none} $collect"
