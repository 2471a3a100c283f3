#!/usr/bin/env bash
# Every committed result under results/ again, with this checkout's code and one binary
# (issue 19): each directory's script in turn (results/README.md names them), then the
# pages (`pfbench report results`). Locally, or through the cluster with PFBENCH_SLURM=1
# (scripts/lib/pfbench.sh: plan, submit.sh, wait; BIN and the repository on a filesystem
# the nodes see).
#
# STAGES="..." runs a part, in the order given (default: every stage but `whole`):
#   compare_small threads table1 rho_sweep convergence stability bounds validation
#   paper_scenes solvers accelerators perf
# WHOLE=1 adds `whole`: the 2 s whole runs of results/table1_whole/ and of the accelerators
# (hours per case at 88k on a 2-core machine).
# BIN=... uses a built binary (copy it out of target/ first); default: a fresh release build.
#
# It resumes: each part that ends is marked done for this binary (its SHA-256) in
# $REPRODUCE_STATE (default target/reproduce-all/), and the same command again, with the
# same BIN, skips the marked parts; the whole runs also keep the cases this build completed
# (`--resume`). So a reproduction cut off (the end of a session, a reboot) goes on where it
# stopped. RESTART=1 forgets the marks of this binary first. The accelerators stage is six
# parts (sweeps, table, centered, params, trace, residual: the 30k table under the residual
# stop measure), `whole` two (table1, accelerators).
# On a 2-core machine, without `whole`: about 8 hours.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/lib/pfbench.sh
export BIN=$bin
stages=${STAGES:-"compare_small threads table1 rho_sweep convergence stability bounds validation paper_scenes solvers accelerators perf"}
[ "${WHOLE:-0}" = 1 ] && stages="$stages whole"
known=" compare_small threads table1 rho_sweep convergence stability bounds validation paper_scenes solvers accelerators perf whole "
for stage in $stages; do
  [[ $known == *" $stage "* ]] || { echo "reproduce-all: unknown stage '$stage'; stages:$known" >&2; exit 2; }
done
marks=${REPRODUCE_STATE:-target/reproduce-all}/$(sha256sum "$bin" | cut -c1-16)
[ "${RESTART:-0}" = 1 ] && rm -rf "$marks"

# The parts of stage $1, each run and marked on its own.
parts_of() {
  case $1 in
  accelerators) echo accelerators.sweeps accelerators.table accelerators.centered \
    accelerators.params accelerators.trace accelerators.residual ;;
  whole) echo whole.table1 whole.accelerators ;;
  *) echo "$1" ;;
  esac
}

# Runs part $1.
run_part() {
  case $1 in
  compare_small) scripts/compare-small.sh ;;
  threads) scripts/dam-break-30k-threads.sh ;;
  table1) scripts/reproduce-table1.sh ;;
  rho_sweep) scripts/rho-sweep.sh ;;
  convergence) scripts/convergence-30k.sh ;;
  stability) scripts/stability.sh ;;
  bounds)
    experiment stability --max-correction 0.05 --threads 2 --out results/stability_bounded \
      --force --quiet
    experiment stability --max-speed-gain 0.05 --threads 2 --out results/stability_speed_gain \
      --force --quiet ;;
  validation)
    scripts/validate.sh
    RADII=0.025,0.02,0.015,0.01 SOLVERS=diagonal,chebyshev OUT=results/validation_resolution \
      scripts/validate.sh ;;
  paper_scenes) scripts/paper-scenes.sh ;;
  solvers) scripts/solvers-30k.sh ;;
  accelerators.sweeps | accelerators.table | accelerators.centered | accelerators.params)
    STAGE=${1#accelerators.} scripts/accelerators.sh ;;
  accelerators.trace)
    experiment convergence bench-scenes/dam_break_88k.json --step 74 \
      --solvers jacobi-1,chebyshev:rho=0.83,chebyshev:rho=adaptive --iterations 100 \
      --reference-iterations 300 --threads 2 --out results/accelerators/trace_88k_step75 \
      --force --quiet ;;
  accelerators.residual)
    STOP_ON=residual STAGE=table SCENES=dam_break_30k TAUS=1e-3 scripts/accelerators.sh ;;
  perf) scripts/perf.sh ;;
  whole.table1) scripts/table1-whole.sh ;;
  whole.accelerators) STAGE=whole scripts/accelerators.sh ;;
  esac
}

for stage in $stages; do
  for part in $(parts_of "$stage"); do
    if [ -e "$marks/$part" ]; then
      echo "reproduce-all: $part done by this binary at $(cat "$marks/$part"); skipped"
      continue
    fi
    echo "reproduce-all: $part, $(date -u +%FT%TZ)"
    run_part "$part"
    mkdir -p "$marks"
    date -u +%FT%TZ > "$marks/$part"
  done
done
"$bin" report results
