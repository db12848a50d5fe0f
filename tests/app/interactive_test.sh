#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# interactive_test.sh SYNTH GAZEBANK SHARED OUTDIR: runs `gazebank-synth interactive` in a real
# window under Xvfb, presses R (new scene) and S (save) through --keys, screenshots the window,
# and checks: the window shows a rendered eye on the paper's grey background, the saved PNG is
# what the window showed, and the saved JSON reads back. Exit 77 (skipped) without Xvfb. It uses
# the default pack (UnityEyes when present and not hidden, else the built-in one).
set -uo pipefail
synth=$1 gazebank=$2 shared=$3 out=$4
for need in xvfb-run convert compare; do
  command -v "$need" >/dev/null || { echo "skipped: needs $need"; exit 77; }
done
rm -rf "$out"
mkdir -p "$out"
xvfb-run -a -s "-screen 0 1024x768x24" "$synth" interactive \
  --size 640x480 --preset fast --keys RS --screenshot "$out/window.png" --frames 2 \
  --out "$out/saved" || { echo "interactive failed"; exit 1; }
[ -f "$out/window.png" ] && [ -f "$out/saved/1.png" ] && [ -f "$out/saved/1.json" ] ||
  { echo "missing screenshot or saved files"; ls -R "$out"; exit 1; }
[ "$(identify -format %wx%h "$out/window.png")" = 640x480 ] || { echo "wrong window size"; exit 1; }
corner=$(convert "$out/window.png" -crop 20x20+0+0 -colorspace gray -format "%[fx:mean]" info:)
centre_sd=$(convert "$out/window.png" -crop 200x120+220+180 -colorspace gray \
  -format "%[fx:standard_deviation]" info:)
ncc=$(compare -metric NCC "$out/window.png" "$out/saved/1.png" null: 2>&1)
echo "corner grey $corner, centre sd $centre_sd, window vs saved NCC $ncc"
awk -v c="$corner" 'BEGIN { exit !(c > 0.45 && c < 0.55) }' || { echo "no grey background"; exit 1; }
awk -v s="$centre_sd" 'BEGIN { exit !(s > 0.05) }' || { echo "no eye in the centre"; exit 1; }
awk -v n="$ncc" 'BEGIN { exit !(n > 0.99) }' || { echo "saved image differs from the window"; exit 1; }
"$gazebank" inspect "$out/saved/1.json" || { echo "saved JSON does not read back"; exit 1; }
echo ok
