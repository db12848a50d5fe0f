#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# window_test.sh GAZEBANK BANK_STEM SHARED CLIP OUTDIR (the test bank of the default pack,
# <stem>_<pack>.bank, see tests/default_pack.sh): runs `gazebank live` in a real window under Xvfb,
# takes the window's screenshot after 40 frames, and checks what it shows: the clip's frame on
# the left (normalised cross-correlation with the frame itself, overlay and all), the dark
# Dear ImGui panel with text on the right. Exit 77 (skipped) when Xvfb, the bank or the clip
# is missing. A second run presses I twice (--keys) and checks that the search switches both ways.
set -uo pipefail
gazebank=$1 stem=$2 shared=$3 clip=$4 out=$5
bank=${stem}_$("$(dirname "${BASH_SOURCE[0]}")/../default_pack.sh" "$shared").bank
for need in xvfb-run convert compare ffmpeg; do
  command -v "$need" >/dev/null || { echo "skipped: needs $need"; exit 77; }
done
[ -f "$bank" ] || { echo "skipped: needs the test bank $bank"; exit 77; }
[ -f "$clip" ] || { echo "skipped: needs $clip (scripts/fetch-recordings)"; exit 77; }
mkdir -p "$out"
shot=$out/live.png
rm -f "$shot"
xvfb-run -a -s "-screen 0 1280x800x24" "$gazebank" live --input "$clip" --bank "$bank" \
  --screenshot "$shot" --frames 40 --index exact || { echo "gazebank live failed"; exit 1; }
[ -f "$shot" ] || { echo "no screenshot"; exit 1; }
size=$(identify -format "%wx%h" "$shot")
[ "$size" = "1100x600" ] || { echo "window is $size, expected 1100x600 (2x400x300 + panel)"; exit 1; }
# The last frame processed before the shot is frame 39 (0-based): the video area shows it.
ffmpeg -v error -i "$clip" -vf "select=eq(n\,39),scale=800:600" -frames:v 1 -y "$out/frame39.png"
# A part of the picture the overlay leaves alone (left of the face, below the crops).
convert "$shot" -crop 250x400+0+180 +repage "$out/video.png"
convert "$out/frame39.png" -crop 250x400+0+180 +repage "$out/frame39_part.png"
ncc=$(compare -metric NCC "$out/video.png" "$out/frame39_part.png" null: 2>&1)
panel_mean=$(convert "$shot" -crop 300x600+800+0 -colorspace gray -format "%[fx:mean]" info:)
panel_sd=$(convert "$shot" -crop 300x600+800+0 -colorspace gray -format "%[fx:standard_deviation]" info:)
echo "video NCC with frame 39: $ncc; panel mean $panel_mean, sd $panel_sd"
awk -v n="$ncc" 'BEGIN { exit !(n > 0.95) }' || { echo "the video area does not show the clip"; exit 1; }
awk -v m="$panel_mean" -v s="$panel_sd" 'BEGIN { exit !(m < 0.25 && s > 0.05) }' ||
  { echo "the panel is not a dark panel with text"; exit 1; }
# I switches between the two searches, both built once at start (the approximate index, hnswlib's
# by default, is not rebuilt on a press), and back again.
log=$(xvfb-run -a -s "-screen 0 1280x800x24" "$gazebank" live --input "$clip" --bank "$bank" \
  --screenshot "$out/live_switch.png" --frames 10 --index exact --keys II 2>&1) ||
  { echo "gazebank live --keys II failed:"; echo "$log"; exit 1; }
grep -q "switched to hnswlib" <<<"$log" || { echo "I did not switch to hnsw:"; echo "$log"; exit 1; }
grep -q "switched to exact" <<<"$log" || { echo "a second I did not switch back:"; echo "$log"; exit 1; }
builds=$(grep -c "built hnswlib" <<<"$log")
[ "$builds" -eq 1 ] || { echo "the hnsw index was built $builds times, expected once"; exit 1; }
echo "ok"
