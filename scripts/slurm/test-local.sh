#!/usr/bin/env bash
# The cluster path tested on a real SLURM: installs Debian's slurm-wlm and munge when missing,
# starts a one-node cluster on this machine (munged, slurmctld, slurmd; no init system is
# needed), plans a small compare, submits it with submit.sh, waits, and checks that the
# collected report has the single-machine report's structure and figures; then plans it
# again, cancels an array task in the middle of a case, checks that the collect job was cancelled and
# wrote nothing, resubmits with --missing and checks the report; runs an experiment and a
# single command through scripts/lib/pfbench.sh with PFBENCH_SLURM=1; then stops the daemons.
# Run as root (slurmd and the package install need it). PFBENCH=... tests a built binary;
# default: builds the debug binary (the one `cargo test` builds).
set -euo pipefail
cd "$(dirname "$0")/../.."
repo=$PWD

if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get install -y -q slurm-wlm munge >/dev/null 2>&1 ||
    { apt-get update -q >/dev/null && apt-get install -y -q slurm-wlm munge >/dev/null; }
fi
if [ -z "${PFBENCH:-}" ]; then
  cargo build -q -p pf-bench
  PFBENCH=$repo/target/debug/pfbench
fi
export PFBENCH
state=$(mktemp -d /tmp/pfbench-slurm.XXXXXX)
export SLURM_CONF=$state/slurm.conf

stop() { # the daemons, by their pid files; waits until they are gone (10 s, then SIGKILL)
  local pids=() f
  for f in "$state"/slurmd.pid "$state"/slurmctld.pid "$state"/munge/munged.pid; do
    [ -f "$f" ] && pids+=("$(cat "$f")")
  done
  [ ${#pids[@]} -gt 0 ] || return 0
  kill "${pids[@]}" 2>/dev/null || true
  local alive p
  for _ in $(seq 20); do
    alive=0
    for p in "${pids[@]}"; do kill -0 "$p" 2>/dev/null && alive=1; done
    [ "$alive" = 0 ] && return 0
    sleep 0.5
  done
  kill -9 "${pids[@]}" 2>/dev/null || true
}
trap stop EXIT
fail() {
  echo "slurm test FAILED: $*" >&2
  for log in "$state"/*.log "$state"/munge/*.log; do echo "--- $log" >&2; tail -n 20 "$log" >&2; done
  exit 1
}

start_cluster() {
  mkdir -p /run/munge "$state/ctld" "$state/d" "$state/munge"
  chmod 755 "$state"
  chown munge:munge /run/munge "$state/munge"
  [ -f /etc/munge/munge.key ] || runuser -u munge -- mungekey --create
  runuser -u munge -- munged --pid-file="$state/munge/munged.pid" \
    --log-file="$state/munge/munged.log" --socket=/run/munge/munge.socket.2 --force
  local host node
  host=$(hostname -s)
  node=$(slurmd -C | head -n 1)
  cat >"$SLURM_CONF" <<EOF
ClusterName=pfbench-test
SlurmctldHost=$host
SlurmUser=root
AuthType=auth/munge
StateSaveLocation=$state/ctld
SlurmdSpoolDir=$state/d
SlurmctldPidFile=$state/slurmctld.pid
SlurmdPidFile=$state/slurmd.pid
SlurmctldLogFile=$state/slurmctld.log
SlurmdLogFile=$state/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
MpiDefault=none
ReturnToService=2
MinJobAge=3600
SchedulerParameters=batch_sched_delay=0,sched_min_interval=0
$node State=UNKNOWN
PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
  slurmctld
  slurmd
  for _ in $(seq 60); do
    sinfo -h -o %t 2>/dev/null | grep -q idle && return 0
    sleep 1
  done
  fail "the node did not come up"
}

source scripts/slurm/jobs.sh
wait_done_5min() { wait_done -t 300 "$@" || fail "jobs $* did not finish in 5 minutes"; }
submit() { # submit DIR [--missing]: prints the array and collect job ids
  scripts/slurm/submit.sh "$@" | tee "$state/submit.out" >&2
  tail -n 1 "$state/submit.out" | sed 's/^ids: //'
}
plan() { # plan DIR STEPS
  "$PFBENCH" plan compare bench-scenes/dam_break_small.json --solvers jacobi-1,chebyshev \
    --steps "$2" --tau 1e-2 --warmup 0 --repeat 2 --threads 1 --quiet --out "$1" >/dev/null
}

start_cluster
work=$state/results
mkdir -p "$work"

# 1. A planned compare through the cluster has the single-machine report.
"$PFBENCH" compare bench-scenes/dam_break_small.json --solvers jacobi-1,chebyshev --steps 3 \
  --tau 1e-2 --warmup 0 --repeat 2 --threads 1 --quiet --out "$work/single" >/dev/null
plan "$work/cluster" 3
read -r array collect < <(submit "$work/cluster")
wait_done_5min "$array" "$collect"
job_state "$collect" | grep -q COMPLETED || fail "collect job $collect: $(job_state "$collect")"
python3 - "$work/single/table.json" "$work/cluster/table.json" <<'EOF' || fail "reports differ"
import json, sys
def runs(path):
    scene = json.load(open(path))["scenes"][0]
    out = []
    for r in scene["runs"] + [scene["reference"]]:
        t = (r.get("timing") or {}).get("mean_ms_per_step", {}).get("values", [])
        f = r["figures"]
        out.append((r["solver"]["spec"], r["tau"], len(t), f["steps"],
                    f["outer_iterations_per_step"], f["density_error_mean"]))
    return out
a, b = runs(sys.argv[1]), runs(sys.argv[2])
assert a == b, f"{a}\n!=\n{b}"
print(f"slurm test: the collected report matches the single-machine one ({len(a)} runs)")
EOF

# 2. A task cancelled mid-run: no report; --missing completes it. The tasks hold between
# steps while the pause file exists (PFBENCH_PAUSE_FILE, exported to the jobs), so that the
# cancel surely lands in the middle of a case.
plan "$work/killed" 3
touch "$state/hold"
read -r array collect < <(PFBENCH_PAUSE_FILE=$state/hold submit "$work/killed")
for _ in $(seq 120); do
  ls -d "$work/killed/cases/"*.partial >/dev/null 2>&1 && break
  sleep 0.5
done
task=$(squeue -h -j "$array" -t RUNNING -o %i | head -n 1)
[ -n "$task" ] || fail "no array task was running to cancel"
scancel "$task"
rm -f "$state/hold"
wait_done_5min "$array" "$collect"
state_now=$(job_state "$collect")
echo "slurm test: cancelled $task; the collect job is now: $state_now"
echo "$state_now" | grep -q COMPLETED && fail "the collect job ran after a cancelled task"
[ -f "$work/killed/table.json" ] && fail "a report was written after a cancelled task"
"$PFBENCH" work "$work/killed" --groups | awk -F'\t' '!/^#/ && $3 < $4 { found = 1 } END { exit !found }' ||
  fail "no incomplete group after the cancel"
read -r array collect < <(submit "$work/killed" --missing)
wait_done_5min "$array" "$collect"
job_state "$collect" | grep -q COMPLETED || fail "collect job $collect after --missing: $(job_state "$collect")"
[ -f "$work/killed/table.json" ] || fail "no report after --missing"

# 3. The reproduction scripts' wrapper (scripts/lib/pfbench.sh) under PFBENCH_SLURM=1: an
# experiment through plan, submit and the collect job's state; a command that cannot be
# planned through srun.
(
  export PFBENCH_SLURM=1 BIN=$PFBENCH
  source scripts/lib/pfbench.sh
  experiment compare bench-scenes/dam_break_small.json --solvers jacobi-1 --steps 2 \
    --tau 1e-2 --repeat 1 --reference none --threads 1 --quiet --out "$work/wrapped" >/dev/null
  single run bench-scenes/dam_break_small.json --steps 2 --threads 1 --quiet --out "$work/single-run"
) || fail "the PFBENCH_SLURM=1 wrapper failed"
[ -f "$work/wrapped/table.json" ] && [ -f "$work/single-run/summary.json" ] ||
  fail "the PFBENCH_SLURM=1 wrapper wrote no report"
echo "slurm test: passed (state in $state)"
