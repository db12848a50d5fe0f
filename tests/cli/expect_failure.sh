#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# expect_failure.sh REGEX CODE COMMAND...: passes when COMMAND exits with CODE (one of the named
# exit codes in core/exit_code.h and the README, or "any" for any non-zero code; never a signal)
# and its combined output matches REGEX (grep -E), i.e. bad input got a clear message.
set -u
regex=$1 code=$2
shift 2
out=$("$@" 2>&1)
rc=$?
if [ "$rc" -eq 0 ]; then
  echo "expected a failure, got exit 0; output:"; echo "$out"; exit 1
fi
if [ "$rc" -ge 128 ]; then
  echo "died by signal $((rc - 128)); output:"; echo "$out"; exit 1
fi
if [ "$code" != any ] && [ "$rc" -ne "$code" ]; then
  echo "expected exit $code, got $rc; output:"; echo "$out"; exit 1
fi
if ! grep -qE -- "$regex" <<<"$out"; then
  echo "exit $rc but the output does not match /$regex/:"; echo "$out"; exit 1
fi
echo "exit $rc with: $(grep -E -- "$regex" <<<"$out" | head -1)"
