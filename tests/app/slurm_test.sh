#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# slurm_test.sh SOURCE_DIR SYNTH OUTDIR: a bank rendered on a real (single-node) Slurm cluster.
# Starts munged, slurmctld and slurmd on this machine (scripts/slurm/local-cluster), submits a
# 3-task array with scripts/slurm/submit-bank, and while it runs:
#   - kills task 1's gazebank-synth with SIGKILL once it has a finished chunk (a crash): Slurm must
#     requeue it and the rerun keep that chunk;
#   - sends task 2's batch shell SIGUSR1, as sbatch --signal does before a time limit: it must stop
#     and requeue;
#   - every task stops after --max-chunks 2 of its 4 chunks and requeues (a time-limited partition).
# Then the merge job must run (afterok) and write a bank byte-identical to one local
# `gazebank-synth bank` run with the same flags, the shard banks must be gone, and Slurm must
# report the restarts. Every daemon it started is stopped on the way out.
# Exit 77 (skipped) when it cannot run the daemons: not root, or slurm-wlm/munge not installed.
set -uo pipefail
src=$1 synth=$2 out=$3
for tool in munged slurmctld slurmd sbatch scontrol; do
  command -v "$tool" >/dev/null || { echo "skipped: $tool not installed (scripts/setup installs slurm-wlm and munge)"; exit 77; }
done
[ "$(id -u)" -eq 0 ] || { echo "skipped: slurmd must run as root to start jobs"; exit 77; }
rm -rf "$out" && mkdir -p "$out"
fail() { echo "FAIL: $1"; [ -n "${2:-}" ] && [ -f "$2" ] && tail -n 40 "$2"; exit 1; }

# The cluster's folder holds munge's socket, whose path must stay short (108 bytes).
cluster=$(mktemp -d /tmp/gazebank-slurm.XXXXXX)
cleanup() {
  "$src/scripts/slurm/local-cluster" stop "$cluster" >/dev/null 2>&1
  rm -rf "$cluster"
}
trap cleanup EXIT
"$src/scripts/slurm/local-cluster" start "$cluster" >"$out/cluster.log" 2>&1 ||
  fail "the local cluster did not start" "$out/cluster.log"
export SLURM_CONF=$cluster/slurm.conf

# Flags submit-bank must refuse before it submits anything.
submit=$src/scripts/slurm/submit-bank
for bad in "--count 0 --shards 1" "--count 10 --shards 0" "--count 3 --shards 4" \
  "--count 10 --shards 2 -- --shard 0/2" "--count 10 --shards 2 --max-chunks -1"; do
  # shellcheck disable=SC2086
  if "$submit" --out "$out/bad.bank" $bad >"$out/bad.log" 2>&1; then
    fail "submit-bank accepted '$bad'" "$out/bad.log"
  fi
  grep -q "^submit-bank: " "$out/bad.log" || fail "no message for '$bad'" "$out/bad.log"
done
[ -z "$(squeue -h)" ] || fail "a refused submission left jobs behind"

# 3 shards of 48 samples, 4 chunks of 12 each (small: the test is of the scheduling, not the renders).
flags=(--chunk 12 --scene webcam --preset fast --seed 3)
"$submit" --out "$out/bank/cluster.bank" --count 144 --shards 3 --max-chunks 2 --synth "$synth" \
  -- "${flags[@]}" >"$out/submit.log" 2>&1 || fail "submit-bank" "$out/submit.log"
cat "$out/submit.log"
work=$out/bank/cluster.bank.slurm
# shellcheck source=/dev/null
source "$work/jobs"
{ [ -n "${ARRAY_JOB:-}" ] && [ -n "${MERGE_JOB:-}" ]; } || fail "no job ids in $work/jobs"

killed=0 signalled=0
for _ in $(seq 1 1200); do
  if [ "$killed" -eq 0 ]; then
    pid=$(pgrep -f -- "--shard 1/3" | head -1)
    if [ -n "$pid" ] && compgen -G "$work/shard-1-of-3.bank.parts/chunk-*.bank" >/dev/null; then
      kill -KILL "$pid" && killed=1 && echo "killed task 1's gazebank-synth (pid $pid)"
    fi
  fi
  if [ "$signalled" -eq 0 ] && pgrep -f -- "--shard 2/3" >/dev/null; then
    scancel --batch --signal=USR1 "${ARRAY_JOB}_2" && signalled=1 && echo "sent task 2 SIGUSR1"
  fi
  state=$(scontrol show job "$MERGE_JOB" 2>/dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p')
  case $state in
    COMPLETED) break ;;
    FAILED | CANCELLED | TIMEOUT | NODE_FAIL | OUT_OF_MEMORY)
      cat "$work"/logs/*.log
      fail "the merge job ended $state"
      ;;
  esac
  sleep 0.25
done
[ "$state" = COMPLETED ] || { cat "$work"/logs/*.log; fail "the merge job did not finish in 5 minutes (state '$state')"; }
[ "$killed" -eq 1 ] || fail "task 1 was never seen rendering with a finished chunk"
[ "$signalled" -eq 1 ] || fail "task 2 was never seen rendering"
cat "$work"/logs/*.log | grep -v '^\[' >"$out/logs.txt"
cat "$out/logs.txt"
grep -q "render-shard 1/3 .*killed by signal 9" "$out/logs.txt" || fail "task 1 was not requeued after the kill" "$out/logs.txt"
grep -q "render-shard 2/3 .*stopped before the time limit" "$out/logs.txt" ||
  fail "task 2 was not requeued after SIGUSR1" "$out/logs.txt"
for k in 0 1 2; do
  grep -q "render-shard $k/3 .*stopped after --max-chunks 2" "$out/logs.txt" ||
    fail "task $k never stopped at --max-chunks" "$out/logs.txt"
  grep -q "render-shard $k/3 .*shard complete" "$out/logs.txt" || fail "task $k did not complete" "$out/logs.txt"
  restarts=$(scontrol show job "${ARRAY_JOB}_$k" | sed -n 's/.*Restarts=\([0-9]*\).*/\1/p')
  [ "${restarts:-0}" -ge 1 ] || fail "Slurm reports $restarts restarts for task $k"
  echo "task $k: $restarts restart(s)"
done
# The run after the kill continued from task 1's finished chunks instead of starting again.
grep -q "rendered [0-9]*, kept [1-9][0-9]* from an earlier run" "$work/logs/render-1.log" ||
  fail "task 1's reruns kept no chunk" "$work/logs/render-1.log"
{ [ ! -e "$work/shard-0-of-3.bank" ] && [ ! -e "$work/shard-1-of-3.bank.parts" ]; } ||
  fail "the shard banks were left after the merge"

# One local run with the same flags gives the same bytes.
"$synth" bank --out "$out/local.bank" --count 144 "${flags[@]}" >"$out/local.log" 2>&1 ||
  fail "the local run" "$out/local.log"
cmp "$out/bank/cluster.bank" "$out/local.bank" || fail "the cluster's bank differs from one local run"
echo "the cluster's bank is byte-identical to one local run ($(stat -c %s "$out/local.bank") bytes)"
