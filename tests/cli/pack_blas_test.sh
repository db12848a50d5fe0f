#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# pack_blas_test.sh MAKE_PACK OUTDIR: the built-in pack is the same whatever the system BLAS
# does. Its shape PCA once went through cv::PCA, whose products run on the system BLAS; with
# OpenBLAS's threaded build (what scripts/setup installs) their last bits, and so the pack,
# every built-in render and bank, followed OPENBLAS_NUM_THREADS. The pack must be identical
# on 1, 2 and 3 BLAS threads.
set -uo pipefail
make_pack=$1 out=$2
rm -rf "$out" && mkdir -p "$out"
for t in 1 2 3; do
  OPENBLAS_NUM_THREADS=$t "$make_pack" --out "$out/t$t" --skin-size 64 --iris-size 64 \
    >"$out/t$t.log" 2>&1 || { echo "make-pack on $t BLAS threads failed:"; cat "$out/t$t.log"; exit 1; }
done
for t in 2 3; do
  diff -r "$out/t1" "$out/t$t" >/dev/null ||
    { echo "the pack made on $t BLAS threads differs from the one made on 1:"; diff -rq "$out/t1" "$out/t$t"; exit 1; }
done
echo ok
