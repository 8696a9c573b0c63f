# Sourced by command-line tests: `source "$(dirname "$0")/../support/cli_test_lib.sh" "$@"`.
# Sets binpick (the executable, $1) and tmp (a scratch folder removed at exit), and defines
#   fail MESSAGE                   prints FAIL: MESSAGE and exits 1;
#   expect CODE TEXT -- command... runs the command; its exit code must be CODE and its
#                                  stderr must contain TEXT (unless TEXT is empty).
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
