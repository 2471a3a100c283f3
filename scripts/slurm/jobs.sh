# Sourced: SLURM job states without accounting (sacct does not work on a cluster without
# it, and `sbatch --wait` returns 0 for a job cancelled by a failed dependency).

# job_state ID: the states of a job's tasks (one word per distinct state), from scontrol,
# which knows a finished job for MinJobAge seconds; GONE once it forgot it.
job_state() {
  local s
  s=$(scontrol -o show job "$1" 2>/dev/null | grep -o 'JobState=[A-Z_]*' | sort -u | tr '\n' ' ')
  echo "${s:-GONE}"
}

# wait_done [-t SECONDS] ID...: until none of the jobs is pending, configuring, running or
# completing; 1 after SECONDS (default: no limit).
wait_done() {
  local limit=0 start=$SECONDS id busy
  if [ "$1" = -t ]; then limit=$2; shift 2; fi
  while :; do
    busy=0
    for id in "$@"; do
      job_state "$id" | grep -qE 'PENDING|CONFIGURING|RUNNING|COMPLETING|SUSPENDED' && busy=1
    done
    [ "$busy" = 0 ] && return 0
    if [ "$limit" -gt 0 ] && [ $((SECONDS - start)) -ge "$limit" ]; then return 1; fi
    sleep 2
  done
}
