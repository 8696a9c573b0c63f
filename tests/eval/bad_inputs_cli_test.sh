#!/bin/bash
# The bad-input corpus (tests/data/bad_inputs/, listed in cases.tsv): each file through the
# subcommand that reads it ends with exit 2, exactly one `binpick: error:` line that names
# the file, the field and the value (the case's regex), nothing on stdout, and no file
# in the output folder it was given.
# $1 = binpick executable, $2 = source dir.
# binpick, tmp, fail, expect, json_get and bad_input_why:
source "$(dirname "$0")/../support/cli_test_lib.sh" "$@"
binpick=$(cd "$(dirname "$binpick")" && pwd)/$(basename "$binpick")  # absolute: the runs cd
SRC=$2
DIR=$SRC/tests/data/bad_inputs
failures=0 count=0
while IFS=$'\t' read -r file args pattern; do
  case "$file" in '#'* | '') continue ;; esac
  count=$((count + 1))
  out="$tmp/out$count"
  mkdir "$out"
  [ -e "$DIR/$file" ] || { echo "FAIL $file: not in the corpus"; failures=$((failures + 1)); continue; }
  args=${args//\{in\}/$file}
  args=${args//\{out\}/$out}
  # Run from the corpus folder so that messages name the file as given.
  # shellcheck disable=SC2086
  (cd "$DIR" && "$binpick" $args >"$tmp/stdout" 2>"$tmp/stderr")
  why=$(bad_input_why $? "$pattern" "$out")
  if [ -n "$why" ]; then
    echo "FAIL $file ($args): $why"
    sed 's/^/    /' "$tmp/stderr" | head -5
    failures=$((failures + 1))
  fi
done <"$DIR/cases.tsv"
[ "$count" -ge 25 ] || { echo "FAIL: only $count cases read"; exit 1; }
[ "$failures" -eq 0 ] || { echo "$failures of $count bad inputs failed"; exit 1; }
echo "bad inputs: $count cases, each exit 2 with one error line and no output"
