#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The job that runs after every array task of scripts/slurm/submit-bank has succeeded
# (--dependency=afterok): joins the shard banks into the bank (gazebank-synth bank-merge checks
# that together they cover every index, and writes the bank atomically), then removes the shards
# unless KEEP_SHARDS=1.
#SBATCH --job-name=gazebank-merge
#SBATCH --open-mode=append
set -euo pipefail
work=${GAZEBANK_SLURM_WORK:?"merge: GAZEBANK_SLURM_WORK is not set (submit with scripts/slurm/submit-bank)"}
# shellcheck source=/dev/null
source "$work/job.conf" # SYNTH, SHARDS, OUT, KEEP_SHARDS
shards=()
# shellcheck disable=SC2153 # SHARDS comes from job.conf
for k in $(seq 0 $((SHARDS - 1))); do
  shards+=("$work/shard-$k-of-$SHARDS.bank")
done
echo "merge: joining ${SHARDS} shard(s) into $OUT"
"$SYNTH" bank-merge --out "$OUT" "${shards[@]}"
if [ "${KEEP_SHARDS:-0}" != 1 ]; then
  for s in "${shards[@]}"; do
    rm -rf "$s" "$s.parts"
  done
fi
echo "merge: done: $OUT"
