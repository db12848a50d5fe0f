#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# make_test_bank.sh SYNTH_EXE SHARED_DIR STEM: renders the bank the replay and eval tests share
# once per build tree and pack: the default bank's recipe (core/default_bank.h: webcam scene and
# capture model, paper crop, fast preset, seed 1, the default match descriptor) with 3000
# samples instead of 20000. A CTest fixture runs it before them. The pack is the one tests/test_paths.h TestBankPath() expects: UnityEyes
# when it is beside the project and not hidden (GAZEBANK_HIDE_UNITYEYES), else the built-in one.
set -euo pipefail
synth=$1 shared=$2 stem=$3
pack=$("$(dirname "${BASH_SOURCE[0]}")/default_pack.sh" "$shared")
assets=builtin
[ "$pack" = unityeyes ] && assets=$shared/unityeyes
out=${stem}_$pack.bank
mkdir -p "$(dirname "$out")"
exec "$synth" bank-default --out "$out" --count 3000 --assets "$assets"
