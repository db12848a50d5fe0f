#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# default_bank_test.sh GAZEBANK GAZEBANK_SYNTH CLIP OUTDIR: `track` and `live` with no --bank
# use the default bank (core/default_bank.h) from the user's cache, rendering it on first use
# and resuming a render that was stopped; `bank-default --path` says where it is without
# rendering; with no --input they open the first camera or say there is none. The cache is a
# scratch XDG_CACHE_HOME and the recipe is shrunk to 700 samples (GAZEBANK_DEFAULT_BANK_COUNT,
# the file name says so), which keeps the test to seconds; everything else is the real recipe.
# Exit 77 (skipped) when the clip is missing.
set -uo pipefail
gazebank=$1 synth=$2 clip=$3 out=$4
[ -f "$clip" ] || { echo "skipped: needs $clip (scripts/fetch-recordings)"; exit 77; }
rm -rf "$out" && mkdir -p "$out"
export XDG_CACHE_HOME=$out/cache GAZEBANK_DEFAULT_BANK_COUNT=700
fail() { echo "FAIL: $1"; [ -n "${2:-}" ] && cat "$2"; exit 1; }

pack=$("$synth" pack --name-only) || fail "gazebank-synth pack"
want=$XDG_CACHE_HOME/gazebank/banks/webcam-paper-700-$pack.bank
path=$("$gazebank" bank-default --path) || fail "bank-default --path"
[ "$path" = "$want" ] || fail "bank-default --path says $path, expected $want"
[ ! -e "$path" ] || fail "--path rendered the bank"
# The cache folder follows the XDG rules: HOME when XDG_CACHE_HOME is unset or relative; neither:
# a clear refusal.
[ "$(XDG_CACHE_HOME=relative HOME=/h "$gazebank" bank-default --path)" = \
  "/h/.cache/gazebank/banks/webcam-paper-700-$pack.bank" ] || fail "relative XDG_CACHE_HOME not ignored"
env -u XDG_CACHE_HOME -u HOME "$gazebank" bank-default --path >"$out/nohome.log" 2>&1 &&
  fail "no HOME and no XDG_CACHE_HOME accepted" "$out/nohome.log"
grep -q "no cache folder" "$out/nohome.log" || fail "no clear message without a cache folder" "$out/nohome.log"

# No --input: the first camera; on a machine without one, a clear error before any rendering.
if ! ls /dev/video* >/dev/null 2>&1; then
  "$gazebank" track >"$out/nocam.log" 2>&1
  rc=$?
  [ "$rc" = 1 ] || fail "track with no camera exited $rc, expected 1" "$out/nocam.log"
  grep -q "no camera" "$out/nocam.log" && grep -q -- "--input" "$out/nocam.log" ||
    fail "no clear message without a camera" "$out/nocam.log"
  [ ! -e "$path" ] && [ ! -e "$path.parts" ] || fail "rendered a bank with no input to track"
fi

# A render stopped after its first chunk (500 samples; --max-chunks stands in for Ctrl-C at a
# chunk boundary) leaves its chunk and no bank, and says how long the rest takes.
"$synth" bank-default --max-chunks 1 >"$out/stopped.log" 2>&1
rc=$?
[ "$rc" = 3 ] || fail "a stopped render exited $rc, expected 3 (incomplete)" "$out/stopped.log"
grep -q "estimate: about" "$out/stopped.log" || fail "no time estimate" "$out/stopped.log"
[ ! -e "$path" ] && [ -d "$path.parts" ] || fail "a stopped render left no chunk, or a bank"

# track with no --bank continues it, then tracks with it, and keeps its index in the cache.
"$gazebank" track --input "$clip" --max-frames 30 --csv "$out/first.csv" --jsonl "$out/first.jsonl" \
  >"$out/first.log" 2>&1 || fail "track with the default bank failed" "$out/first.log"
for want_line in "continuing to render" "kept 500 from an earlier run" "saved it as $path."; do
  grep -qF "$want_line" "$out/first.log" || fail "no '$want_line' in the log" "$out/first.log"
done
[ -f "$path" ] && [ ! -e "$path.parts" ] || fail "the default bank is not complete"
head -n 1 "$out/first.jsonl" | grep -qF "\"path\":\"$path\"" ||
  fail "the JSONL header does not name the default bank" "$out/first.jsonl"
[ "$(wc -l <"$out/first.csv")" = 31 ] || fail "expected 30 frames in the CSV"

# The second run renders nothing, loads the saved index, and gives the same results.
"$gazebank" track --input "$clip" --max-frames 30 --csv "$out/second.csv" >"$out/second.log" 2>&1 ||
  fail "second track failed" "$out/second.log"
grep -qF "using the default bank $path" "$out/second.log" || fail "not reused" "$out/second.log"
grep -q "rendering\|rendered" "$out/second.log" && fail "rendered again" "$out/second.log"
grep -q "loaded hnswlib" "$out/second.log" || fail "the saved index was not loaded" "$out/second.log"
cmp -s "$out/first.csv" "$out/second.csv" || fail "the second run's results differ from the first"

# --assets is for the default bank only; with --bank it is refused.
"$gazebank" track --input "$clip" --bank "$path" --assets builtin >"$out/assets.log" 2>&1 &&
  fail "--assets with --bank accepted" "$out/assets.log"

# live: the same default bank, in a window under Xvfb; and no camera, no window.
if "$gazebank" live --help >/dev/null 2>&1 && command -v xvfb-run >/dev/null; then
  xvfb-run -a -s "-screen 0 1280x800x24" "$gazebank" live --input "$clip" \
    --screenshot "$out/live.png" --frames 5 >"$out/live.log" 2>&1 || fail "live failed" "$out/live.log"
  grep -qF "using the default bank $path" "$out/live.log" || fail "live: not the default bank" "$out/live.log"
  [ -s "$out/live.png" ] || fail "live: no screenshot"
  if ! ls /dev/video* >/dev/null 2>&1; then
    xvfb-run -a "$gazebank" live >"$out/live_nocam.log" 2>&1 && fail "live with no camera succeeded"
    grep -q "no camera" "$out/live_nocam.log" || fail "live: no clear message" "$out/live_nocam.log"
  fi
fi
echo "default bank $path: rendered on first use, resumed, reused"
