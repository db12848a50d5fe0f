#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# default_pack.sh SHARED_DIR: prints the pack the default run uses, as tests name it (the same
# rule as tests/test_paths.h DefaultPackName()): "unityeyes" when the pack is under SHARED_DIR
# and not hidden by GAZEBANK_HIDE_UNITYEYES, else "builtin".
if [ -f "$1/unityeyes/ShapePCA/mesh_mean.txt" ] &&
  { [ -z "${GAZEBANK_HIDE_UNITYEYES:-}" ] || [ "${GAZEBANK_HIDE_UNITYEYES}" = 0 ]; }; then
  echo unityeyes
else
  echo builtin
fi
