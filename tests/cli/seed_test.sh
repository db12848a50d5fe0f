#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# seed_test.sh SYNTH OUTDIR: `gazebank-synth render --seed N` renders seed N's scenes (the flag
# was once parsed and then dropped, so every held-out set silently repeated the bank's seed 1).
set -uo pipefail
synth=$1 out=$2
rm -rf "$out" && mkdir -p "$out"
for s in 1 2; do
  "$synth" render --out "$out/s$s" --count 1 --seed $s --preset fast --size 80x60 >/dev/null 2>&1 ||
    { echo "render --seed $s failed"; exit 1; }
done
python3 - "$out" <<'PY' || exit 1
import json, sys
out = sys.argv[1]
a = json.load(open(f"{out}/s1/1.json"))["gazebank"]
b = json.load(open(f"{out}/s2/1.json"))["gazebank"]
assert json.load(open(f"{out}/s2/dataset.json"))["seed"] == 2, "dataset.json does not say seed 2"
assert a["seed"] == 1 and b["seed"] == 2, (a["seed"], b["seed"])
assert (a["gaze_pitch_deg"], a["gaze_yaw_deg"]) != (b["gaze_pitch_deg"], b["gaze_yaw_deg"]), \
    "seeds 1 and 2 drew the same gaze"
PY
echo ok
