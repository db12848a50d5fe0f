#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# eval_defaults_test.sh GAZEBANK GAZEBANK_SYNTH BANK_STEM SHARED OUTDIR (#28, item 5): `eval gaze`
# with no flags measures what `track` runs: the k and the search that `track --help` lists as its
# defaults, and the bank's own descriptor; the paper's setting is there by flag. Exit 77 (skipped)
# when the test bank is missing.
set -uo pipefail
gazebank=$1 synth=$2 stem=$3 shared=$4 out=$5
bank=${stem}_$("$(dirname "${BASH_SOURCE[0]}")/../default_pack.sh" "$shared").bank
[ -f "$bank" ] || { echo "skipped: needs the test bank $bank"; exit 77; }
rm -rf "$out" && mkdir -p "$out"
"$synth" render --out "$out/held" --count 12 --seed 2 --scene webcam --preset fast \
  >"$out/render.log" 2>&1 || { echo "render failed:"; cat "$out/render.log"; exit 1; }
help=$("$gazebank" track --help)
k=$(printf '%s\n' "$help" | grep -oE -- '--k INT=[0-9]+' | grep -oE '[0-9]+$')
index=$(printf '%s\n' "$help" | grep -oE -- '--index TEXT:\{[^}]*\}=[a-z-]+' | grep -oE '[a-z-]+$')
[ -n "$k" ] && [ -n "$index" ] || { echo "track --help lists no --k or --index default"; exit 1; }
json=$("$gazebank" eval gaze --bank "$bank" --dataset "$out/held" --json 2>"$out/eval.log") ||
  { echo "eval gaze failed:"; cat "$out/eval.log"; exit 1; }
paper=$("$gazebank" eval gaze --bank "$bank" --dataset "$out/held" --k 1 --index exact --json \
  2>"$out/paper.log") || { echo "eval gaze --k 1 --index exact failed:"; cat "$out/paper.log"; exit 1; }
python3 - "$json" "$paper" "$k" "$index" <<'PY' || exit 1
import json, sys
j, paper, k, index = json.loads(sys.argv[1]), json.loads(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
assert j["k"] == k, (j["k"], k)
# The index describes itself as "hnswlib (...)", "faiss ivf (...)", "exact ...": the kind's words.
assert j["index"].startswith(index.replace("-", " ")), (j["index"], index)
assert j["n"] == 12, j
assert paper["k"] == 1 and paper["index"].startswith("exact"), paper
print(f"eval gaze defaults: k={j['k']}, {j['index']} (track: --k {k} --index {index})")
PY
echo ok
