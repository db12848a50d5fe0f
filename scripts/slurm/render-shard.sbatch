#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# One array task of scripts/slurm/submit-bank: renders shard $SLURM_ARRAY_TASK_ID of
# $SLURM_ARRAY_TASK_COUNT of the bank described in $GAZEBANK_SLURM_WORK/job.conf, in resumable
# chunks (gazebank-synth bank keeps every finished chunk under shard-K.bank.parts/).
#
# When the task has to stop before its shard is done, it asks Slurm to requeue it, and the next run
# continues from the chunks already written:
#   - gazebank-synth stopped at --max-chunks (exit 3): a time-limited partition's slice is used up;
#   - the batch shell got SIGUSR1 (submit-bank asks for it before --time runs out, sbatch
#     --signal=B:USR1@SECS): gazebank-synth is stopped and the task requeued;
#   - gazebank-synth was killed (a signal, exit > 128: the OOM killer, a node that went bad), at most
#     MAX_RESTARTS times.
# Bad flags or input (exit 1 or 2) fail the task at once: a rerun would fail the same way.
#SBATCH --job-name=gazebank-render
#SBATCH --requeue
#SBATCH --open-mode=append
set -uo pipefail
work=${GAZEBANK_SLURM_WORK:?"render-shard: GAZEBANK_SLURM_WORK is not set (submit with scripts/slurm/submit-bank)"}
# shellcheck source=/dev/null
source "$work/job.conf" # SYNTH, COUNT, SHARDS, MAX_CHUNKS, MAX_RESTARTS
mapfile -t bank_args <"$work/bank-args"
k=${SLURM_ARRAY_TASK_ID:?"render-shard: not an array task"}
restarts=${SLURM_RESTART_COUNT:-0}
log() { echo "render-shard $k/$SHARDS (job ${SLURM_JOB_ID:-?}, run $((restarts + 1))): $*"; }

requeue() {
  log "$1; asking Slurm to requeue this task"
  # An array task is named ARRAY_TASK: SLURM_JOB_ID of the last task is the whole array's id.
  if scontrol requeue "${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID}"; then
    # Slurm ends this run itself; wait for it rather than end the task as failed or done.
    sleep 600
  fi
  log "scontrol requeue failed; the task ends incomplete (run submit-bank again to continue)"
  exit 3
}

stop_requested=0
# shellcheck disable=SC2317 # called by the trap
on_usr1() {
  stop_requested=1
  [ -n "${child:-}" ] && kill -TERM "$child" 2>/dev/null
}
trap on_usr1 USR1

# llvmpipe starts one rasterising thread per CPU of the machine, not of the task: a one-CPU task
# holds it to one (measured 91 samples/s with the machine's 2 threads, 108/s with 1). With more
# CPUs, gazebank-synth's render processes each rasterise on their own thread.
if [ "${SLURM_CPUS_PER_TASK:-1}" = 1 ] && [ -z "${LP_NUM_THREADS:-}" ]; then
  export LP_NUM_THREADS=1
fi

# One render process per CPU of the task (one: gazebank-synth renders in its own process, which
# is what the requeue logic below watches).
log "rendering on $(hostname -s) with ${SLURM_CPUS_PER_TASK:-1} CPUs"
"$SYNTH" bank --count "$COUNT" --shard "$k/$SHARDS" --max-chunks "$MAX_CHUNKS" \
  --processes "${SLURM_CPUS_PER_TASK:-1}" --out "$work/shard-$k-of-$SHARDS.bank" "${bank_args[@]}" &
child=$!
# wait returns early when a trapped signal arrives; wait again until the child is gone.
while true; do
  wait "$child"
  rc=$?
  kill -0 "$child" 2>/dev/null || break
done
child=

if [ "$stop_requested" -eq 1 ] && [ "$rc" -ne 0 ]; then
  requeue "stopped before the time limit (SIGUSR1)"
fi
case $rc in
  0)
    log "shard complete"
    exit 0
    ;;
  3) requeue "stopped after --max-chunks $MAX_CHUNKS with chunks left" ;;
  *)
    if [ "$rc" -gt 128 ] && [ "$restarts" -lt "$MAX_RESTARTS" ]; then
      requeue "gazebank-synth was killed by signal $((rc - 128)) (restart $((restarts + 1)) of $MAX_RESTARTS)"
    fi
    log "gazebank-synth failed with exit $rc; not retried"
    exit "$rc"
    ;;
esac
