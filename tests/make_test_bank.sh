#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# make_test_bank.sh SYNTH_EXE SHARED_DIR OUT: renders the bank the replay and eval tests share
# (3000 samples, paper crop, fast preset, seed 1) once per build tree; a CTest fixture runs it
# before them. Without the UnityEyes pack it does nothing, and those tests report themselves
# skipped.
set -euo pipefail
synth=$1 shared=$2 out=$3
if [ ! -f "$shared/unityeyes/SPEC.md" ]; then
  echo "no UnityEyes pack under $shared: the tests that need a bank will be skipped"
  exit 0
fi
mkdir -p "$(dirname "$out")"
exec "$synth" bank --out "$out" --count 3000 --seed 1 --preset fast --crop paper \
  --assets "$shared/unityeyes"
