#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# heatmap_test.sh GAZEBANK BANK_STEM SHARED CLIP OUTDIR: `gazebank heatmap` on the CSVs of a real
# clip. From a CSV with the screen columns (track --screen) and from one without them, whose
# points are computed from its gaze and head pose through a profile (here one with the same
# screen and no correction, so both give the same points): the picture has the screen's size and
# the fixations are written. Bad flags exit 2, bad files exit 1, and a picture already there is
# left as it was. Exit 77 (skipped) when the bank, the clip or ImageMagick is missing.
set -uo pipefail
gazebank=$1 stem=$2 shared=$3 clip=$4 out=$5
bank=${stem}_$("$(dirname "${BASH_SOURCE[0]}")/../default_pack.sh" "$shared").bank
command -v identify >/dev/null || { echo "skipped: needs ImageMagick"; exit 77; }
[ -f "$bank" ] || { echo "skipped: needs the test bank $bank"; exit 77; }
[ -f "$clip" ] || { echo "skipped: needs $clip (scripts/fetch-recordings)"; exit 77; }
rm -rf "$out" && mkdir -p "$out"
fail() { echo "$1"; [ -n "${2:-}" ] && cat "$2"; exit 1; }
track() {  # LOG FLAGS...
  local log=$1
  shift
  "$gazebank" track --input "$clip" --bank "$bank" --index exact --max-frames 250 "$@" >"$out/$log" 2>&1 ||
    fail "track $* failed:" "$out/$log"
}
heatmap() {  # LOG FLAGS...; its exit status
  local log=$1
  shift
  "$gazebank" heatmap "$@" >"$out/$log" 2>&1
}
track screen.log --screen --csv "$out/screen.csv"
track plain.log --csv "$out/plain.csv"
cat >"$out/p.json" <<'EOF'
{"format": "gazebank-calibration", "version": 1, "model": "none",
 "screen": {"size_mm": [344, 194], "size_px": [1920, 1080], "top_centre_mm": [0, 0, 0],
            "tilt_deg": 0},
 "eyes": [[[1, 0, 0], [0, 1, 0]], [[1, 0, 0], [0, 1, 0]]]}
EOF

heatmap a.log --csv "$out/screen.csv" --screen --out "$out/a.png" --fixations "$out/a.csv" ||
  fail "heatmap of the screen columns failed:" "$out/a.log"
[ "$(identify -format "%wx%h" "$out/a.png")" = 1920x1080 ] || fail "a.png is not 1920x1080"
head -1 "$out/a.csv" | grep -q "^start_s,end_s,duration_ms,x_px,y_px,samples,on_screen$" ||
  fail "no fixations header:" "$out/a.csv"
[ "$(wc -l <"$out/a.csv")" -ge 2 ] || fail "no fixation in 250 frames:" "$out/a.log"
grep -q "from its screen columns" "$out/a.log" || fail "not read from the screen columns:" "$out/a.log"

# The plain CSV through the profile: the same frames have a point, nearly the same on screen
# (the CSV's rounding may move a point across the screen's edge).
heatmap b.log --csv "$out/plain.csv" --profile "$out/p.json" --out "$out/b.png" ||
  fail "heatmap through the profile failed:" "$out/b.log"
grep -q "computed from its gaze and head pose" "$out/b.log" || fail "not computed:" "$out/b.log"
counts() { sed -n 's/.* \([0-9]*\) with a point of gaze (\([0-9]*\) on the screen).*/\1 \2/p' "$1"; }
read -r pa sa <<<"$(counts "$out/a.log")"
read -r pb sb <<<"$(counts "$out/b.log")"
if [ -z "$pa" ] || [ "$pa" -lt 200 ]; then fail "only '$pa' of 250 frames have a point:" "$out/a.log"; fi
[ "$pa" = "$pb" ] || fail "$pa frames with a point from the columns, $pb through the profile"
awk -v a="$sa" -v b="$sb" -v n="$pa" 'BEGIN { d = a - b; exit !(d * d <= (0.02 * n) ^ 2) }' ||
  fail "$sa on the screen from the columns, $sb through the profile"
echo "the same points both ways: $pa frames, $sa / $sb on the screen"

# Another screen size and a background.
convert -size 640x360 gradient:white-navy "$out/bg.png"
heatmap d.log --csv "$out/screen.csv" --screen --screen-px 1280x720 --background "$out/bg.png" \
  --out "$out/d.png" || fail "heatmap over a background failed:" "$out/d.log"
[ "$(identify -format "%wx%h" "$out/d.png")" = 1280x720 ] || fail "d.png is not 1280x720"
# Where nothing was looked at the background shows as it is (resized: 640 -> 1280 px).
px() { convert "$1" -format "%[fx:int(255*r)],%[fx:int(255*g)],%[fx:int(255*b)]" -crop "1x1+$2+$3" info:; }
bg=$(px "$out/bg.png" 10 150) shown=$(px "$out/d.png" 20 300)
awk -v a="$bg" -v b="$shown" 'BEGIN { split(a, x, ","); split(b, y, ",");
  for (i = 1; i <= 3; i++) if ((x[i] - y[i]) ^ 2 > 9) exit 1 }' ||
  fail "the background at (20, 300) is $shown, the image there $bg"

# Refused: a plain CSV with no profile, a CSV with no rows, a missing background (exit 1); no
# screen, a .jpg, --profile with --screen (exit 2). The picture already there is kept.
cp "$out/a.png" "$out/keep.png"
head -1 "$out/screen.csv" >"$out/empty.csv"
expect() {  # CODE WORDS LOG FLAGS...
  local code=$1 words=$2 log=$3
  shift 3
  heatmap "$log" "$@"
  local rc=$?
  [ "$rc" -eq "$code" ] || fail "heatmap $* exited $rc, expected $code:" "$out/$log"
  grep -q -- "$words" "$out/$log" || fail "heatmap $* did not say '$words':" "$out/$log"
}
expect 1 "--profile" r1.log --csv "$out/plain.csv" --screen --out "$out/keep.png"
expect 1 "no rows" r2.log --csv "$out/empty.csv" --screen --out "$out/keep.png"
expect 1 "nothing.png" r3.log --csv "$out/screen.csv" --screen --background "$out/nothing.png" \
  --out "$out/keep.png"
expect 1 "missing.csv" r4.log --csv "$out/missing.csv" --screen --out "$out/keep.png"
expect 2 "which screen" r5.log --csv "$out/screen.csv" --out "$out/keep.png"
expect 2 "expected a .png" r6.log --csv "$out/screen.csv" --screen --out "$out/x.jpg"
expect 2 "leave out --screen" r7.log --csv "$out/screen.csv" --screen --profile "$out/p.json" \
  --out "$out/keep.png"
cmp -s "$out/a.png" "$out/keep.png" || fail "a failed heatmap changed the picture already there"
[ ! -e "$out/x.jpg" ] || fail "a refused heatmap wrote x.jpg"
echo "ok"
