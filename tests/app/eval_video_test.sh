#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# eval_video_test.sh GAZEBANK BANK_STEM SHARED CLIP OUTDIR: `gazebank eval video` on the first 150
# frames of a clip with the test bank: one JSON line with every measure (finite where the clip
# allows it), a per-frame CSV with a row per frame, a readable sheet, and a usage error for a bad
# --looks-at. Exit 77 (skipped) when the bank or the clip is missing.
set -uo pipefail
gazebank=$1 stem=$2 shared=$3 clip=$4 out=$5
bank=${stem}_$("$(dirname "${BASH_SOURCE[0]}")/../default_pack.sh" "$shared").bank
[ -f "$bank" ] || { echo "skipped: needs the test bank $bank"; exit 77; }
[ -f "$clip" ] || { echo "skipped: needs $clip (scripts/fetch-recordings)"; exit 77; }
rm -rf "$out" && mkdir -p "$out"
json=$("$gazebank" eval video --input "$clip" --bank "$bank" --looks-at camera --max-frames 150 \
  --csv "$out/frames.csv" --sheet "$out/sheet.png" --json 2>"$out/log") ||
  { echo "eval video failed:"; cat "$out/log"; exit 1; }
python3 - "$json" "$out" <<'PY' || exit 1
import csv, json, math, sys
j = json.loads(sys.argv[1])
out = sys.argv[2]
keys = ["frames", "both_eyes_share", "median_disagreement_deg", "median_pixel_error",
        "median_jitter_deg", "median_camera_angle_deg", "median_yaw_offset_deg",
        "median_pitch_offset_deg", "share_within", "median_vergence_deg",
        "median_expected_vergence_deg", "median_vergence_error_deg", "median_head_distance_mm",
        "descriptor", "perspective"]
missing = [k for k in keys if k not in j]
assert not missing, f"missing keys {missing} in {j}"
assert j["frames"] == 150, j
# A face looking into a webcam: both eyes are measured nearly always, every measure is finite.
assert j["both_eyes_share"] > 0.9, j
for k in keys[2:13]:
    assert isinstance(j[k], float) and math.isfinite(j[k]), (k, j[k])
# The subject sits 35-70 cm from a laptop's camera: a vergence of 5-10 deg is expected there, for
# the default 63 mm, and the per-frame error is the median of vergence minus expectation.
assert j["ipd_mm"] == 63, j
assert 350 < j["median_head_distance_mm"] < 700, j
assert 5 < j["median_expected_vergence_deg"] < 10, j
assert 0 < j["median_pixel_error"] < 1, j
assert 0 <= j["share_within"] <= 1, j
# Hubs: per eye, the share of its frames matched to its most frequent bank crop, and how many.
for e in (0, 1):
    assert 0 < j["top_neighbor_share"][e] <= 1, j
    assert 1 <= j["distinct_neighbors"][e] <= 150, j
rows = list(csv.DictReader(open(f"{out}/frames.csv")))
assert len(rows) == 150, len(rows)
assert rows[0]["frame"] == "0" and "camera_angle_deg" in rows[0], rows[0]
for r in rows:  # per frame: signed vergence and its expectation where both eyes and a pose are
    if r["eye0_measured"] == "1" and r["eye1_measured"] == "1" and r["head_distance_mm"] != "nan":
        d, e = float(r["head_distance_mm"]), float(r["expected_vergence_deg"])
        assert abs(e - math.degrees(2 * math.atan(31.5 / d))) < 2e-3, r
        assert math.isfinite(float(r["vergence_deg"])), r
assert all(int(r["eye0_neighbor_row"]) >= 0 for r in rows if r["eye0_measured"] == "1"), rows[0]
with open(f"{out}/sheet.png", "rb") as f:
    assert f.read(8) == b"\x89PNG\r\n\x1a\n", "the sheet is not a PNG"
print("eval video:", {k: j[k] for k in keys})
PY
# The eye-size match on a real clip: cap12's eyes are 16-19 px between the corners, so with R = 2
# every nearest row must come from a sensor eye of at most 38 px (fill-up from the rest is not
# needed: about 80% of a 12-48 px bank is within reach). bank-info says what the rows record.
"$gazebank" bank-info "$bank" | grep -Eq "^sensor eye width: 1[0-9]\.\.4[0-9] px" ||
  { echo "bank-info does not list the rows' sensor eye widths"; exit 1; }
json=$("$gazebank" eval video --input "$clip" --bank "$bank" --max-frames 60 --eye-size-match 2 \
  --csv "$out/sized.csv" --json 2>"$out/log") || { echo "eval video --eye-size-match failed:"; cat "$out/log"; exit 1; }
python3 - "$json" "$out" "$bank" <<'PY' || exit 1
import csv, json, struct, sys
j = json.loads(sys.argv[1])
assert j["eye_size_match"]["max_ratio"] == 2, j
raw = open(sys.argv[3], "rb").read()
records, = struct.unpack_from("<Q", raw, 88)
size = lambda row: raw[records + 64 * row + 45]  # BankRecord::sensor_eye_px
rows = list(csv.DictReader(open(f"{sys.argv[2]}/sized.csv")))
near = [size(int(r[f"eye{e}_neighbor_row"])) for r in rows for e in (0, 1) if r[f"eye{e}_measured"] == "1"]
assert len(near) > 100, len(near)
assert all(8 <= s <= 38 for s in near), sorted(near)
print("eye-size match: nearest rows' sensor eyes", min(near), "..", max(near), "px")
PY
"$gazebank" eval video --input "$clip" --bank "$bank" --looks-at screen2 >/dev/null 2>&1
rc=$?
[ $rc = 2 ] || { echo "--looks-at screen2 exited $rc, expected 2 (usage)"; exit 1; }
"$gazebank" eval video --input "$clip" --bank "$bank" --ipd-mm 6.3 >"$out/ipd.log" 2>&1
rc=$?
[ $rc = 2 ] && grep -q "interpupillary" "$out/ipd.log" ||
  { echo "--ipd-mm 6.3 exited $rc, expected 2 (usage):"; cat "$out/ipd.log"; exit 1; }
echo "ok"
