#!/bin/bash
# The bad-input corpus (tests/data/bad_inputs/, listed in cases.tsv): each file through the
# subcommand that reads it ends with exit 2, exactly one `binpick: error:` line that names
# the file, the field and the value (the case's regex), nothing on stdout, and no file
# in the output folder it was given.
# $1 = binpick executable, $2 = source dir.
set -u
BIN=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")  # absolute: the runs cd
SRC=$2
DIR=$SRC/tests/data/bad_inputs
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
failures=0 count=0
while IFS=$'\t' read -r file args pattern; do
  case "$file" in '#'* | '') continue ;; esac
  count=$((count + 1))
  out="$TMP/out$count"
  mkdir "$out"
  [ -e "$DIR/$file" ] || { echo "FAIL $file: not in the corpus"; failures=$((failures + 1)); continue; }
  args=${args//\{in\}/$file}
  args=${args//\{out\}/$out}
  # Run from the corpus folder so that messages name the file as given.
  # shellcheck disable=SC2086
  (cd "$DIR" && "$BIN" $args >"$TMP/stdout" 2>"$TMP/stderr")
  rc=$?
  why=""
  [ "$rc" -eq 2 ] || why="exit $rc"
  lines=$(grep -c '^binpick: error:' "$TMP/stderr")
  [ "$lines" -eq 1 ] || why="$why; $lines error lines"
  grep -Eq "^binpick: error: .*$pattern" "$TMP/stderr" || why="$why; message does not match /$pattern/"
  [ ! -s "$TMP/stdout" ] || why="$why; output on stdout"
  [ -z "$(ls -A "$out")" ] || why="$why; files written: $(ls -A "$out" | tr '\n' ' ')"
  if [ -n "$why" ]; then
    echo "FAIL $file ($args): ${why#; }"
    sed 's/^/    /' "$TMP/stderr" | head -5
    failures=$((failures + 1))
  fi
done <"$DIR/cases.tsv"
[ "$count" -ge 25 ] || { echo "FAIL: only $count cases read"; exit 1; }
[ "$failures" -eq 0 ] || { echo "$failures of $count bad inputs failed"; exit 1; }
echo "bad inputs: $count cases, each exit 2 with one error line and no output"
