#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# bank_adapt_test.sh MODE GAZEBANK GAZEBANK_SYNTH BANK_STEM SHARED CLIP OUTDIR (issue 31):
# `gazebank bank-adapt`, a bank rendered for the scene in front of the camera.
#   renders: a rendered scene whose truth is known (one camera pose within 2 deg, an 18 px eye,
#            both eyes): the measured eye width is within 10% of it and each eye's view within the
#            pose noise; the adapted bank holds both eyes' views, records the scene in its
#            metadata, and tracks the scene's eyes; bad input fails with a message and writes
#            nothing.
#   clip:    a real clip measured with the test bank: a face, both eyes' views and a webcam-sized
#            eye (exit 77, skipped, when the clip or the test bank is missing).
set -uo pipefail
mode=$1 gazebank=$2 synth=$3 stem=$4 shared=$5 clip=$6 out=$7
fail() { echo "FAIL: $1"; [ -n "${2:-}" ] && [ -f "$2" ] && tail -n 30 "$2"; exit 1; }
rm -rf "$out" && mkdir -p "$out"

if [ "$mode" = clip ]; then
  bank=${stem}_$("$(dirname "${BASH_SOURCE[0]}")/../default_pack.sh" "$shared").bank
  [ -f "$bank" ] || { echo "skipped: needs the test bank $bank"; exit 77; }
  [ -f "$clip" ] || { echo "skipped: needs the clip $clip (scripts/fetch-recordings)"; exit 77; }
  "$gazebank" bank-adapt --input "$clip" --bank "$bank" --seconds 2 --measure-only \
    --out "$out/clip.bank" >"$out/clip.log" 2>&1 || fail "bank-adapt on the clip" "$out/clip.log"
  [ ! -e "$out/clip.bank" ] || fail "--measure-only rendered a bank"
  /usr/bin/python3 - "$out/clip.bank.scene.json" <<'PY' || exit 1
import json, sys
d = json.load(open(sys.argv[1]))
assert d["version"] == 1 and d["source_kind"] == "video", d
assert d["frames"] >= 30 and d["frames_with_face"] >= 0.9 * d["frames"], d
assert 10 <= d["eye_px"]["median"] <= 40, d["eye_px"]
for e in (0, 1):
    v = d["views_deg"][e]
    assert v["yaw"]["n"] > 0 and abs(v["yaw"]["median"]) < 45 and abs(v["pitch"]["median"]) < 45, v
assert d["camera"]["from"].startswith("--fov"), d["camera"]
print(f"clip: eye {d['eye_px']['median']:.1f} px, views "
      f"{[(round(v['pitch']['median'], 1), round(v['yaw']['median'], 1)) for v in d['views_deg']]}")
PY
  echo ok
  exit 0
fi

# One scene: the camera 12 deg above and 18 deg to the side (+-2), an 18 px eye, both eyes.
"$synth" render --out "$out/scene" --count 60 --seed 7 --scene webcam --eye both \
  --camera 12,18,2,2 --capture webcam,eye=18 --preset fast >"$out/render.log" 2>&1 ||
  fail "render" "$out/render.log"
"$gazebank" bank-adapt --input "$out/scene" --out "$out/a.bank" --measure-only --pose-noise 5 \
  >"$out/measure.log" 2>&1 || fail "bank-adapt --measure-only" "$out/measure.log"
grep -q "scene: 60 frames" "$out/measure.log" || fail "no scene summary in the log" "$out/measure.log"
/usr/bin/python3 - "$out/a.bank.scene.json" <<'PY' || exit 1
import json, sys
d = json.load(open(sys.argv[1]))
assert d["version"] == 1 and d["source_kind"] == "renders" and d["pose_noise_deg"] == 5, d
eye = d["eye_px"]["median"]
assert abs(eye - 18) <= 1.8, f"eye width {eye} px, not within 10% of 18"
# Eye 0 is the subject's right eye: its crop is stored mirrored, so it sees the camera at -18.
for e, yaw in ((0, -18), (1, 18)):
    v = d["views_deg"][e]
    assert v["yaw"]["n"] > 10, v
    assert abs(v["pitch"]["median"] - 12) < 5 and abs(v["yaw"]["median"] - yaw) < 5, (e, v)
print(f"renders: eye {eye:.1f} px, views "
      f"{[(round(v['pitch']['median'], 1), round(v['yaw']['median'], 1)) for v in d['views_deg']]}")
PY

# The bank: both views, the scene in the metadata, and the scene's eyes tracked from it.
"$gazebank" bank-adapt --input "$out/scene" --out "$out/a.bank" --count 200 --pose-noise 5 \
  >"$out/adapt.log" 2>&1 || fail "bank-adapt" "$out/adapt.log"
"$gazebank" bank-info "$out/a.bank" >"$out/info.txt" 2>&1 || fail "bank-info" "$out/info.txt"
/usr/bin/python3 - "$out/info.txt" <<'PY' || exit 1
import json, sys
line = [l for l in open(sys.argv[1]) if l.startswith("metadata: ")][0]
meta = json.loads(line[len("metadata: "):])
cams = meta["camera_deg"]
assert len(cams) == 2 and all(len(c) == 4 for c in cams), cams
assert cams[0][1] < 0 < cams[1][1], cams
assert meta["scene"]["source_kind"] == "renders", meta.get("scene")
assert meta["capture"].startswith("eye="), meta["capture"]
print("bank:", cams, meta["capture"])
PY
"$gazebank" eval gaze --bank "$out/a.bank" --dataset "$out/scene" --json >"$out/eval.json" \
  2>"$out/eval.log" || fail "eval gaze on the adapted bank" "$out/eval.log"
grep -qE '"n": *60[,}]' "$out/eval.json" || fail "eval gaze did not measure the 60 eyes" "$out/eval.json"

# Bad input: a message, a non-zero exit, and nothing written.
expect() {  # CODE PATTERN ARGS...
  local code=$1 pattern=$2
  shift 2
  "$gazebank" bank-adapt "$@" >"$out/bad.log" 2>&1
  local rc=$?
  [ "$rc" -eq "$code" ] || fail "bank-adapt $* exited $rc, not $code" "$out/bad.log"
  grep -qE "$pattern" "$out/bad.log" || fail "bank-adapt $*: no '$pattern'" "$out/bad.log"
}
expect 2 "pose-noise" --input "$out/scene" --out "$out/b.bank" --pose-noise -1
expect 2 "seconds" --input "$out/scene" --out "$out/b.bank" --seconds 0
expect 2 "pose margin" --input "$out/scene" --out "$out/b.bank" --pose-margin -3
expect 1 "nowhere" --input "$out/nowhere.mp4" --out "$out/b.bank" --bank "$out/a.bank"
mkdir -p "$out/blank"
/usr/bin/python3 -c "import cv2, numpy; cv2.imwrite('$out/blank/0001.png', numpy.full((240, 320, 3), 128, numpy.uint8))"
expect 1 "no face" --input "$out/blank" --out "$out/b.bank" --bank "$out/a.bank"
expect 2 "already an estimate" --input "$out/blank" --out "$out/b.bank" --pose-noise 2
for f in b.bank b.bank.scene.json; do [ ! -e "$out/$f" ] || fail "a failed run left $f"; done
echo ok
