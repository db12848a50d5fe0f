#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# function_lengths.sh REPO_ROOT [MAX_LINES]: no function of core/, synth/, tracker/, app/ or python/ is
# longer than MAX_LINES (default 100) lines, as Debian's pmccabe counts them (first line of the
# signature to the closing brace). pmccabe does not parse C++17 nested namespace definitions
# (`namespace gazebank::tracker {`), so each file is read with those spelled as two namespaces;
# a file it still cannot parse fails the test rather than passing unread. Exit 77 (skipped)
# without pmccabe (scripts/setup installs it).
set -euo pipefail
root=$1 max=${2:-100}
command -v pmccabe >/dev/null || { echo "skipped: pmccabe is not installed (scripts/setup)"; exit 77; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$root"
status=0 files=0 functions=0
while IFS= read -r f; do
  mkdir -p "$tmp/$(dirname "$f")"
  perl -pe 's/^namespace ([a-z_:]+) \{/"namespace " . join(" { namespace ", split("::", $1)) . " {"/e;
            s/^\}  \/\/ namespace ([a-z_:]+)$/"}" x (1 + ($1 =~ tr#:##) \/ 2)/e' "$f" >"$tmp/$f"
  # A file with a function body at namespace scope ("...) {" or "...) const {" ending a line)
  # must give pmccabe's rows; none means it could not parse the file.
  if ! out=$(cd "$tmp" && pmccabe "$f" 2>&1) || { [ -z "$out" ] && grep -Eq '^[A-Za-z].*\)( const)? \{$' "$f"; }; then
    echo "$f: pmccabe could not read it"
    status=1
    continue
  fi
  files=$((files + 1))
  while IFS=$'\t' read -r _ _ _ _ lines where; do
    [ -n "$lines" ] || continue
    functions=$((functions + 1))
    if [ "$lines" -gt "$max" ]; then
      echo "$where: $lines lines (at most $max)"
      status=1
    fi
  done <<<"$out"
done < <(git ls-files 'core/*.cpp' 'synth/*.cpp' 'tracker/*.cpp' 'app/*.cpp' 'python/*.cpp' |
  grep -vx 'synth/shaders.cpp')  # GLSL source in raw strings, no C++ functions
echo "function_lengths: $functions functions in $files files, longest allowed $max lines"
exit $status
