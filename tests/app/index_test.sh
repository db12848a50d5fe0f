#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# index_test.sh GAZEBANK BANK_STEM SHARED CLIP OUTDIR: the approximate indexes on a real clip with
# the test bank. The same input, bank and flags give byte-identical outputs on every run and
# thread count (the default hnsw index, FAISS IVF and FLANN); `index-build` saves an index that `track`
# then loads, with the output of a fresh build; a saved index for another descriptor is refused;
# hub correction (--hub-k, a study option: `eval video` here) caches its local scales beside the bank, gives the same output from
# the cache and on one thread, and changes the matches. The index a seed gives does not follow a
# threaded OpenBLAS's own thread count (OPENBLAS_NUM_THREADS), which gazebank pins to one.
# Exit 77 (skipped) when the bank or the clip is missing.
set -uo pipefail
gazebank=$1 stem=$2 shared=$3 clip=$4 out=$5
bank=${stem}_$("$(dirname "${BASH_SOURCE[0]}")/../default_pack.sh" "$shared").bank
[ -f "$bank" ] || { echo "skipped: needs the test bank $bank"; exit 77; }
[ -f "$clip" ] || { echo "skipped: needs $clip (scripts/fetch-recordings)"; exit 77; }
rm -rf "$out" && mkdir -p "$out"
# A copy of the bank, so the saved index lands in the test's folder, not beside the shared bank.
cp "$bank" "$out/b.bank"
track() {  # NAME FLAGS...
  local name=$1
  shift
  "$gazebank" track --input "$clip" --bank "$out/b.bank" --max-frames 120 --csv "$out/$name.csv" \
    "$@" >"$out/$name.log" 2>&1 || { echo "track $* failed:"; cat "$out/$name.log"; exit 1; }
}
evalv() {  # NAME FLAGS...: `eval video`, which takes the study options (--descriptor, --hub-k)
  local name=$1
  shift
  "$gazebank" eval video --input "$clip" --bank "$out/b.bank" --max-frames 120 --csv "$out/$name.csv" \
    "$@" >"$out/$name.log" 2>&1 || { echo "eval video $* failed:"; cat "$out/$name.log"; exit 1; }
}
same() {  # A B WHAT
  cmp -s "$out/$1.csv" "$out/$2.csv" || { echo "$3: $1.csv and $2.csv differ"; exit 1; }
}
track ivf1
track ivf2
track ivf_t1 --threads 1
same ivf1 ivf2 "two runs of the default index"
same ivf1 ivf_t1 "the default index on 1 and on all threads"
grep -q "built hnswlib" "$out/ivf1.log" || { echo "not hnsw by default:"; cat "$out/ivf1.log"; exit 1; }
track faiss1 --index faiss-ivf
track faiss_t1 --index faiss-ivf --threads 1
same faiss1 faiss_t1 "faiss-ivf on 1 and on all threads"
track flann1 --index flann
track flann_t1 --index flann --threads 1
same flann1 flann_t1 "flann on 1 and on all threads"
# Saved: index-build writes BANK.faiss-ivf; track loads it and gives the fresh build's output.
"$gazebank" index-build --bank "$out/b.bank" --index faiss-ivf --quiet >"$out/build.log" 2>&1 ||
  { echo "index-build failed:"; cat "$out/build.log"; exit 1; }
[ -s "$out/b.bank.faiss-ivf" ] || { echo "no saved index"; cat "$out/build.log"; exit 1; }
grep -Eq "([0-9]+) of \1 bank rows find themselves" "$out/build.log" ||
  { echo "the saved index does not find the bank's own rows:"; cat "$out/build.log"; exit 1; }
# The payload's XXH3 (8 bytes after the header and the payload's length) names the index built.
payload_hash() {
  local hlen
  hlen=$(od -An -t u8 -j 8 -N 8 "$1" | tr -d ' ')
  od -An -t x8 -j $((8 + 8 + hlen + 8)) -N 8 "$1" | tr -d ' '
}
for t in 1 2; do
  OPENBLAS_NUM_THREADS=$t "$gazebank" index-build --bank "$out/b.bank" --index faiss-ivf --quiet \
    --out "$out/blas$t.faiss-ivf" >"$out/blas$t.log" 2>&1 || { echo "index-build failed:"; cat "$out/blas$t.log"; exit 1; }
done
[ "$(payload_hash "$out/blas1.faiss-ivf")" = "$(payload_hash "$out/blas2.faiss-ivf")" ] ||
  { echo "the index differs on 1 and 2 OpenBLAS threads"; exit 1; }
[ "$(payload_hash "$out/blas1.faiss-ivf")" = "$(payload_hash "$out/b.bank.faiss-ivf")" ] ||
  { echo "the index differs with OPENBLAS_NUM_THREADS=1 and unset"; exit 1; }
track ivf_saved --index faiss-ivf
grep -q "loaded faiss ivf" "$out/ivf_saved.log" || { echo "the saved index was not loaded:"; cat "$out/ivf_saved.log"; exit 1; }
same faiss1 ivf_saved "the saved index and a fresh build"
# Built for the bank's own descriptor: refused for raw matching (a fresh build instead), and an
# error when named explicitly.
evalv ivf_raw --index faiss-ivf --descriptor raw
grep -q "built for another bank" "$out/ivf_raw.log" || { echo "a mismatching index was not refused:"; cat "$out/ivf_raw.log"; exit 1; }
if "$gazebank" eval video --input "$clip" --bank "$out/b.bank" --max-frames 5 --csv "$out/x.csv" \
  --index faiss-ivf --descriptor raw --index-file "$out/b.bank.faiss-ivf" >"$out/explicit.log" 2>&1; then
  echo "an explicit mismatching --index-file was accepted"; exit 1
fi
grep -q "built for another bank" "$out/explicit.log" || { cat "$out/explicit.log"; exit 1; }
# Hub correction: the first run computes BANK.hubs-5, the second loads it.
evalv ivf_eval --index faiss-ivf
evalv hub1 --index faiss-ivf --hub-k 5
[ -s "$out/b.bank.hubs-5" ] || { echo "no cached local scales"; cat "$out/hub1.log"; exit 1; }
grep -q "computing each of" "$out/hub1.log" || { echo "scales not computed:"; cat "$out/hub1.log"; exit 1; }
evalv hub2 --index faiss-ivf --hub-k 5 --threads 1
grep -q "loaded from" "$out/hub2.log" || { echo "cached scales not loaded:"; cat "$out/hub2.log"; exit 1; }
same hub1 hub2 "hub correction computed and cached, on all threads and on 1"
cmp -s "$out/ivf_eval.csv" "$out/hub1.csv" && { echo "hub correction changed no match"; exit 1; }
# A damaged cache is refused and recomputed, not trusted.
printf 'x' | dd of="$out/b.bank.hubs-5" bs=1 seek=100 conv=notrunc status=none
evalv hub3 --index faiss-ivf --hub-k 5
grep -q "recomputing the local scales" "$out/hub3.log" || { echo "a damaged cache was used:"; cat "$out/hub3.log"; exit 1; }
same hub1 hub3 "hub correction after recomputing a damaged cache"
echo "ok"
