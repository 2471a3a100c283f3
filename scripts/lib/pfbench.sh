# Sourced by the reproduction scripts (from the repository root):
#   bin                       the pfbench binary: $BIN, else a fresh release build
#   experiment EXP ARGS...    a pfbench experiment (compare, sweep-rho, convergence,
#                             stability, perf, validate) with its --out DIR: run here, or,
#                             with PFBENCH_SLURM=1, through the cluster: `pfbench plan`,
#                             scripts/slurm/submit.sh (PFBENCH_SBATCH: more sbatch options)
#                             and a wait for the collect job, whose state decides
#   single CMD ARGS...        a command that cannot be planned (run, tune-rho): here, or
#                             with PFBENCH_SLURM=1 as one job (srun, the CPUs of --threads)
#   control_dir STEP          the directory name of a --time-step value: cfl, fixed_2ms ...
# With PFBENCH_SLURM=1, BIN and the repository must be on a filesystem the nodes see.
if [ -z "${BIN:-}" ]; then
  cargo build --release -p pf-bench
  BIN=$PWD/target/release/pfbench
fi
bin=$BIN
source "$(dirname "${BASH_SOURCE[0]}")/../slurm/jobs.sh"

# The value of option $1 in the rest of the arguments (`--opt V` or `--opt=V`).
option_value() {
  local name=$1 prev=
  shift
  for a in "$@"; do
    [ "$prev" = "$name" ] && { echo "$a"; return; }
    case $a in "$name="*) echo "${a#*=}"; return ;; esac
    prev=$a
  done
}

control_dir() {
  case $1 in
  cfl) echo cfl ;;
  fixed:*) awk -v h="${1#fixed:}" 'BEGIN { printf "fixed_%gms\n", h * 1000 }' ;;
  *) echo "control_dir: unknown time step '$1'" >&2; return 2 ;;
  esac
}

experiment() {
  if [ "${PFBENCH_SLURM:-0}" != 1 ]; then
    "$bin" "$@"
    return
  fi
  local out ids array collect
  out=$(option_value --out "$@")
  [ -n "$out" ] || { echo "experiment: $1 needs --out DIR under PFBENCH_SLURM=1" >&2; return 2; }
  "$bin" plan "$@"
  # shellcheck disable=SC2086
  ids=$(PFBENCH=$bin scripts/slurm/submit.sh "$out" ${PFBENCH_SBATCH:-} | tail -n 1)
  read -r array collect <<<"${ids#ids: }"
  wait_done "$collect" ${array:+"$array"}
  if ! job_state "$collect" | grep -q COMPLETED; then
    echo "experiment $1 -> $out: the collect job $collect ended $(job_state "$collect");" \
      "see $out/slurm/, then scripts/slurm/submit.sh $out --missing" >&2
    return 1
  fi
}

single() {
  if [ "${PFBENCH_SLURM:-0}" != 1 ]; then
    "$bin" "$@"
    return
  fi
  local threads
  threads=$(option_value --threads "$@")
  # shellcheck disable=SC2086
  srun --job-name="pfbench-$1" --cpus-per-task="${threads:-1}" ${PFBENCH_SBATCH:-} "$bin" "$@"
}
