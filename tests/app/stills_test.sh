#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# stills_test.sh GAZEBANK BANK_STEM SHARED CLIP OUTDIR: `gazebank track` on a folder of two images,
# a face (a frame of the clip) and then the next frame blurred past recognition. As a frame
# sequence the tracker may carry the face into the second image (it does today: tracked landmarks
# and a gaze, as a user found with unrelated photos); with --stills each image stands alone, so
# the second has no face. The log says which mode was used (#11, item 8). A truncated image in the
# folder is reported and skipped, the others are still tracked, and the run ends incomplete
# (exit 3) (#14). Exit 77 (skipped) when ffmpeg, the bank or the clip is missing.
set -uo pipefail
gazebank=$1 stem=$2 shared=$3 clip=$4 out=$5
bank=${stem}_$("$(dirname "${BASH_SOURCE[0]}")/../default_pack.sh" "$shared").bank
command -v ffmpeg >/dev/null || { echo "skipped: needs ffmpeg"; exit 77; }
[ -f "$bank" ] || { echo "skipped: needs the test bank $bank"; exit 77; }
[ -f "$clip" ] || { echo "skipped: needs $clip (scripts/fetch-recordings)"; exit 77; }
rm -rf "$out" && mkdir -p "$out/images"
ffmpeg -v error -i "$clip" -vf "select=eq(n\,30)" -frames:v 1 "$out/images/1.png" &&
  ffmpeg -v error -i "$clip" -vf "select=eq(n\,31),boxblur=20:5" -frames:v 1 "$out/images/2.png" ||
  { echo "ffmpeg could not extract the frames"; exit 1; }
row2() { awk -F, 'NR == 3 { print $2 "," $5 }' "$1"; }  # face_id,success of image 2
seq_log=$("$gazebank" track --input "$out/images" --bank "$bank" --index exact \
  --csv "$out/sequence.csv" 2>&1) || { echo "track failed:"; echo "$seq_log"; exit 1; }
grep -q "read as a frame sequence" <<<"$seq_log" || { echo "no sequence-mode line:"; echo "$seq_log"; exit 1; }
st_log=$("$gazebank" track --input "$out/images" --bank "$bank" --index exact --stills \
  --csv "$out/stills.csv" 2>&1) || { echo "track --stills failed:"; echo "$st_log"; exit 1; }
grep -q "per-image mode" <<<"$st_log" || { echo "no per-image line:"; echo "$st_log"; exit 1; }
[ "$(awk -F, 'NR == 2 { print $5 }' "$out/stills.csv")" = 1 ] ||
  { echo "--stills lost the face of image 1:"; cat "$out/stills.csv"; exit 1; }
[ "$(row2 "$out/stills.csv")" = "0,0" ] ||
  { echo "--stills carried a face into the blurred image 2:"; cat "$out/stills.csv"; exit 1; }
# A half-truncated JPEG between two good images: reported, skipped, the rest tracked, exit 3.
mkdir -p "$out/damaged"
cp "$out/images/1.png" "$out/damaged/1.png" && cp "$out/images/1.png" "$out/damaged/3.png"
ffmpeg -v error -i "$out/images/1.png" -y "$out/full.jpg" || { echo "ffmpeg jpeg failed"; exit 1; }
head -c $(($(stat -c %s "$out/full.jpg") / 2)) "$out/full.jpg" >"$out/damaged/2.jpg"
"$gazebank" track --input "$out/damaged" --bank "$bank" --index exact --stills \
  --csv "$out/damaged.csv" >"$out/damaged.log" 2>&1
rc=$?
[ "$rc" = 3 ] || { echo "a folder with a truncated image exited $rc, expected 3:"; cat "$out/damaged.log"; exit 1; }
grep -q "skipping .*2.jpg: a truncated JPEG" "$out/damaged.log" &&
  grep -q "1 of the 3 images could not be read" "$out/damaged.log" ||
  { echo "the truncated image was not reported:"; cat "$out/damaged.log"; exit 1; }
[ "$(awk -F, 'NR > 1 && $5 == 1' "$out/damaged.csv" | wc -l)" = 2 ] ||
  { echo "the two good images were not both tracked:"; cat "$out/damaged.csv"; exit 1; }
echo "ok"
