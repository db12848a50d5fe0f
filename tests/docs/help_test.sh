#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# help_test.sh GAZEBANK MAX: `track`, `live` and `calibrate` list at most MAX options each (--help
# included), none twice, grouped under CLI11 option-group headings (#28). A command that this
# build lacks (live and calibrate need a window library) fails the test rather than passing
# unchecked.
set -uo pipefail
gazebank=$1 max=$2
status=0
for cmd in track live calibrate; do
  help=$("$gazebank" "$cmd" --help 2>&1) || { echo "$cmd --help failed: $help"; status=1; continue; }
  # Option lines: two spaces, then -x, --name or both.
  names=$(printf '%s\n' "$help" | grep -oE '^  +(-[a-zA-Z], ?)?--[a-z0-9][a-z0-9-]*' |
    grep -oE -- '--[a-z0-9-]+')
  n=$(printf '%s\n' "$names" | grep -c .)
  dup=$(printf '%s\n' "$names" | sort | uniq -d)
  if [ -n "$dup" ]; then
    echo "$cmd: listed twice: $dup"
    status=1
  fi
  if [ "$n" -gt "$max" ]; then
    echo "$cmd: $n options (at most $max):"
    printf '%s\n' "$names" | tr '\n' ' '
    echo
    status=1
  fi
  for group in "Input" "Bank and search" "Camera and screen"; do
    printf '%s\n' "$help" | grep -q "^$group:" || { echo "$cmd: no '$group:' heading"; status=1; }
  done
  echo "$cmd: $n options"
done
exit $status
