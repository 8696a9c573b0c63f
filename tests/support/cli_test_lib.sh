# Sourced by command-line tests: `source "$(dirname "$0")/../support/cli_test_lib.sh" "$@"`.
# Sets binpick (the executable, $1) and tmp (a scratch folder removed at exit), and defines
#   fail MESSAGE                   prints FAIL: MESSAGE and exits 1;
#   expect CODE TEXT -- command... runs the command; its exit code must be CODE and its
#                                  stderr must contain TEXT (unless TEXT is empty);
#   json_get FILE EXPR             prints a Python expression on the parsed JSON `j`;
#   bad_input_why RC PATTERN DIR   after a run that wrote $tmp/stdout and $tmp/stderr and
#                                  exited RC: why it is not a clean bad-input failure
#                                  ("; "-separated), nothing when it is.
set -u
binpick="$1"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

expect() {
  local code="$1" text="$2"
  shift 3
  "$@" >"$tmp/out" 2>"$tmp/err"
  local got=$?
  [ "$got" -eq "$code" ] || fail "exit $got, expected $code: $* ($(cat "$tmp/err"))"
  [ -z "$text" ] || grep -qF -- "$text" "$tmp/err" || fail "no '$text' in stderr of $*: $(cat "$tmp/err")"
}

json_get() { /usr/bin/python3 -c "import json,sys; j=json.load(open('$1')); print($2)"; }

# A clean bad-input failure: exit 2, one stderr line `binpick: error: ...PATTERN...`,
# nothing on stdout, nothing written in DIR.
bad_input_why() {  # rc pattern dir
  local why=""
  [ "$1" -eq 2 ] || why="exit $1"
  [ "$(wc -l <"$tmp/stderr")" -eq 1 ] || why="$why; $(wc -l <"$tmp/stderr") lines on stderr"
  grep -Eq -- "^binpick: error: .*$2" "$tmp/stderr" || why="$why; message does not match /$2/"
  [ ! -s "$tmp/stdout" ] || why="$why; output on stdout"
  [ -z "$(ls -A "$3")" ] || why="$why; files written: $(ls -A "$3" | tr '\n' ' ')"
  echo "${why#; }"
}
