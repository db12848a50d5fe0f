#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# live_cursor_test.sh GAZEBANK BANK_STEM SHARED CLIP OUTDIR: `gazebank live --profile` in a real
# window under Xvfb on a replayed clip. The cursor (the magenta disc) is drawn where `track
# --profile` puts the point of gaze of the same frame, scaled into the window's screen view, in a
# window and full screen; a point off the screen is drawn as a ring on the screen's edge. The
# profiles are fixtures: screens placed so that the clip's gaze lands on one and misses the other
# (cap12's subject looks near the camera), with a small correction so the profile's part shows.
# Exit 77 (skipped) when Xvfb, ImageMagick, the bank or the clip is missing.
set -uo pipefail
gazebank=$1 stem=$2 shared=$3 clip=$4 out=$5
bank=${stem}_$("$(dirname "${BASH_SOURCE[0]}")/../default_pack.sh" "$shared").bank
for need in xvfb-run convert; do
  command -v "$need" >/dev/null || { echo "skipped: needs $need"; exit 77; }
done
[ -f "$bank" ] || { echo "skipped: needs the test bank $bank"; exit 77; }
[ -f "$clip" ] || { echo "skipped: needs $clip (scripts/fetch-recordings)"; exit 77; }
rm -rf "$out" && mkdir -p "$out"
fail() { echo "$1"; [ -n "${2:-}" ] && cat "$2"; exit 1; }
frames=40
profile() {  # FILE TOP_CENTRE_Y_MM: a 520 x 292 mm, 1920 x 1080 px screen, its top edge's centre
  # that far below the lens (negative: above), both eyes 2 deg more yaw and 1 deg less pitch.
  cat >"$1" <<EOF
{"format": "gazebank-calibration", "version": 1, "model": "offset",
 "screen": {"size_mm": [520, 292], "size_px": [1920, 1080], "top_centre_mm": [0, $2, 0],
            "tilt_deg": 0},
 "eyes": [[[1, 0, 2], [0, 1, -1]], [[1, 0, 2], [0, 1, -1]]]}
EOF
}
# The point of gaze that `track --profile` gives frame $frames: "X Y ON_SCREEN".
expected() {  # PROFILE
  "$gazebank" track --input "$clip" --bank "$bank" --index exact --max-frames "$frames" \
    --profile "$1" --jsonl "$out/t.jsonl" >"$out/track.log" 2>&1 || fail "track failed:" "$out/track.log"
  # Frames are numbered from 0 in the JSONL; the face's combined point is its last point_of_gaze
  # (keys are sorted: "eyes", with each eye's, comes first).
  grep -F "\"frame\":$((frames - 1))," "$out/t.jsonl" | grep -o '"point_of_gaze":{[^}]*}' | tail -1 |
    sed -n 's/.*"on_screen":\([a-z]*\),"px":\[\([-0-9.e+]*\),\([-0-9.e+]*\)\].*/\2 \3 \1/p'
}
# The centroid of the pure magenta pixels of a screenshot: "X Y COUNT".
magenta() {
  convert "$1" -depth 8 txt:- | awk -F'[,: ()]+' '/^[0-9]/ {
      if ($3 > 230 && $4 < 40 && $5 > 230) { x += $1; y += $2; k++ } }
    END { if (k) printf "%.1f %.1f %d", x / k, y / k, k }'
}
live() {  # NAME FLAGS...
  local name=$1
  shift
  xvfb-run -a -s "-screen 0 1600x900x24" "$gazebank" live --input "$clip" --bank "$bank" \
    --index exact --screenshot "$out/$name.png" --frames "$frames" "$@" >"$out/$name.log" 2>&1 ||
    fail "live $* failed:" "$out/$name.log"
}
view() {  # LOG: "W H X Y" of the screen view
  sed -n 's/.*screen view: \([0-9]*\) x \([0-9]*\) px at (\([0-9]*\), \([0-9]*\)).*/\1 \2 \3 \4/p' "$1" | head -1
}
near() { awk -v a="$1" -v b="$2" -v x="$3" -v y="$4" -v r="$5" 'BEGIN { exit !((a-x)^2 + (b-y)^2 <= r*r) }'; }

# On the screen: a disc at the point, in a window and full screen.
profile "$out/on.json" -100
read -r px py on <<<"$(expected "$out/on.json")"
[ "$on" = true ] || fail "the fixture's point is not on its screen ('$px $py $on'):" "$out/track.log"
for mode in window fullscreen; do
  flags=(--profile "$out/on.json")
  [ $mode = fullscreen ] && flags+=(--fullscreen)
  live "$mode" "${flags[@]}"
  read -r w h x0 y0 <<<"$(view "$out/$mode.log")"
  [ -n "$w" ] || fail "no screen view in the log:" "$out/$mode.log"
  if [ $mode = fullscreen ]; then
    [ "$w $h $x0 $y0" = "1600 900 0 0" ] || fail "full screen view is $w x $h at $x0,$y0"
  fi
  ex=$(awk -v p="$px" -v w="$w" -v x="$x0" 'BEGIN { print x + p * w / 1920 }')
  ey=$(awk -v p="$py" -v h="$h" -v y="$y0" 'BEGIN { print y + p * h / 1080 }')
  read -r cx cy k <<<"$(magenta "$out/$mode.png")"
  [ -n "$cx" ] || fail "$mode: no cursor in the screenshot"
  [ "$k" -ge 150 ] || fail "$mode: the cursor has only $k px"
  near "$cx" "$cy" "$ex" "$ey" 2 || fail "$mode: cursor at $cx,$cy, the point of gaze at $ex,$ey"
  echo "$mode: cursor at $cx,$cy ($k px), point of gaze $px,$py px -> $ex,$ey"
done

# Off the screen (its top edge 250 mm below the lens, the gaze above it): a ring on the top edge,
# below the point.
profile "$out/off.json" 250
read -r px py on <<<"$(expected "$out/off.json")"
[ "$on" = false ] || fail "the fixture's point is on its screen ('$px $py $on')"
live off --profile "$out/off.json"
read -r w h x0 y0 <<<"$(view "$out/off.log")"
read -r cx cy k <<<"$(magenta "$out/off.png")"
[ -n "$cx" ] || fail "off: no cursor in the screenshot"
ex=$(awk -v p="$px" -v w="$w" -v x="$x0" 'BEGIN { e = x + p * w / 1920; lo = x + 13; hi = x + w - 13;
  if (e < lo) e = lo; if (e > hi) e = hi; print e }')
near "$cx" "$cy" "$ex" "$((y0 + 13))" 2 ||
  fail "off: ring at $cx,$cy, expected on the top edge at $ex,$((y0 + 13)) (point $px,$py)"
echo "off the screen: ring at $cx,$cy ($k px) for the point $px,$py"
echo "ok"
