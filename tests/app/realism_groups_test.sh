#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# realism_groups_test.sh GAZEBANK GAZEBANK_SYNTH SHARED OUTDIR (#30, item 4): `eval realism --group-by`
# summarises the nearest crops' gaze per group of the MPIIGaze dev eyes: "all" and each range,
# whose counts add up and whose means are the CSV's own rows averaged; a bad range and a missing
# list file are usage errors. Exit 77 (skipped) when the dev eyes are missing.
set -uo pipefail
gazebank=$1 synth=$2 shared=$3 out=$4
eyes=$shared/data/mpiigaze_eyes
[ -d "$eyes" ] || { echo "skipped: needs $eyes (../shared/data)"; exit 77; }
rm -rf "$out" && mkdir -p "$out"
# A small bank in MPIIGaze's 60x36 crop (the dev eyes' size), of the default pack. The test
# compares the groups with the CSV's rows, not with figures.
bank=$out/mpii.bank
"$synth" bank --out "$bank" --count 400 --crop mpiigaze --scene webcam --preset fast \
  >"$out/bank.log" 2>&1 || { echo "bank failed:"; cat "$out/bank.log"; exit 1; }
json=$("$gazebank" eval realism --bank "$bank" --images "$eyes" --group-by 0-1499,1500-2999 \
  --csv "$out/r.csv" --json 2>"$out/log") || { echo "eval realism failed:"; cat "$out/log"; exit 1; }
python3 - "$json" "$out/r.csv" <<'PY' || exit 1
import csv, json, sys
j = json.loads(sys.argv[1])
rows = list(csv.DictReader(open(sys.argv[2])))
groups = {g["group"]: g for g in j["nearest_gaze"]}
assert list(groups) == ["all", "0-1499", "1500-2999"], list(groups)
assert groups["all"]["n"] == j["n"] == len(rows), (groups["all"], j["n"], len(rows))
assert groups["0-1499"]["n"] + groups["1500-2999"]["n"] == j["n"], groups
for name, lo, hi in (("0-1499", 0, 1499), ("1500-2999", 1500, 2999)):
    mine = [r for r in rows if lo <= int(r["image"].split(".")[0]) <= hi]
    assert len(mine) == groups[name]["n"] > 0, (name, len(mine))
    for key, col in (("mean_pitch_deg", "neighbour_pitch_deg"), ("mean_yaw_deg", "neighbour_yaw_deg"),
                     ("mean_pixel_error", "pixel_error")):
        want = sum(float(r[col]) for r in mine) / len(mine)
        assert abs(groups[name][key] - want) < 2e-3, (name, key, groups[name][key], want)
print("eval realism --group-by:", {n: (g["n"], round(g["mean_pitch_deg"], 2)) for n, g in groups.items()})
PY
for bad in 5-2 x-3 @"$out/missing.txt"; do
  "$gazebank" eval realism --bank "$bank" --images "$eyes" --group-by "$bad" >"$out/bad.log" 2>&1
  rc=$?
  [ $rc = 2 ] || { echo "--group-by $bad exited $rc, expected 2:"; cat "$out/bad.log"; exit 1; }
done
echo ok
