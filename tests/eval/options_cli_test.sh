#!/bin/bash
# The option layer of every command (eval/cli/options.h): an unknown option, a malformed
# number, a negative count, a fractional count, a value out of range, a missing required
# option and an extra argument each end with exit 2, exactly one `binpick: error:` line
# naming the option, nothing on stdout and no file written; `--help` still exits 0.
# Every command `binpick --help` lists must be covered.
# $1 = binpick executable, $2 = source dir.
# binpick, tmp, fail, expect, json_get and bad_input_why:
source "$(dirname "$0")/../support/cli_test_lib.sh" "$@"
binpick=$(cd "$(dirname "$binpick")" && pwd)/$(basename "$binpick")  # absolute: the runs cd
SRC=$2
export BINPICK_SOURCE_DIR=$SRC
HM=$SRC/examples/heightmaps/box.json
SIL=$SRC/examples/silhouettes/l_bracket.json
SC=$SRC/tests/data/trials_tiny.json
mkdir "$tmp/in"  # an empty folder for commands that read one
failures=0 count=0
declare -A covered

# bad KIND PATTERN COMMAND ARGS...: run in an empty folder W, outputs named {w}/...
bad() {
  local kind=$1 pattern=$2 command=$3
  shift 3
  count=$((count + 1))
  covered["$command:$kind"]=1
  local w="$tmp/w$count"
  mkdir "$w"
  local args=("${@//\{w\}/$w}")
  [ -z "$command" ] || args=("$command" "${args[@]}")
  (cd "$w" && "$binpick" "${args[@]}" >"$tmp/stdout" 2>"$tmp/stderr")
  local rc=$? why
  why=$(bad_input_why "$rc" "$pattern" "$w")
  if [ -n "$why" ]; then
    echo "FAIL $kind: binpick $command $* : $why"
    sed 's/^/    /' "$tmp/stderr" | head -3
    failures=$((failures + 1))
  fi
}

bad unknown "not expected: --bogus" capture --out {w}/c --bogus
bad number "option --seed: expected a non-negative integer, got 'abc'" capture --out {w}/c --seed abc
bad negative "option --index: expected a trial index .*got '-1'" capture --out {w}/c --index -1
bad fractional "option --index: .*got '1.5'" capture --out {w}/c --index 1.5
bad required "--out is required" capture --scenario "$SC"
bad empty "option --out: expected a folder" capture --out ""

bad unknown "not expected: --bogus" criteria --bogus
bad extra "not expected: extra" criteria extra

bad unknown "not expected: --bogus" grasps --silhouette "$SIL" --svg {w}/g.svg --bogus
bad number "option --finger-length: expected a finite number, got '3cm'" grasps --silhouette "$SIL" --svg {w}/g.svg --finger-length 3cm
bad range "option --friction: expected a number >= 0, got '-0.1'" grasps --silhouette "$SIL" --svg {w}/g.svg --friction -0.1
bad negative "option --top: expected an integer >= 1, got '-2'" grasps --silhouette "$SIL" --svg {w}/g.svg --top -2
bad fractional "option --top: .*got '2.5'" grasps --silhouette "$SIL" --svg {w}/g.svg --top 2.5
bad required "--silhouette is required" grasps --svg {w}/g.svg

bad unknown "not expected: --bogus" merge "$tmp/in" --out {w}/m --bogus
bad required "inputs is required" merge --out {w}/m
bad required "--out is required" merge "$tmp/in"

bad unknown "not expected: --bogus" pick --scenario "$SC" --json {w}/p.json --bogus
bad number "option --seed: .*got 'abc'" pick --scenario "$SC" --json {w}/p.json --seed abc
bad number "option --seed: .*got '0x10'" pick --scenario "$SC" --json {w}/p.json --seed 0x10
bad number "option --index: .*got '010'" pick --scenario "$SC" --json {w}/p.json --index 010
bad negative "option --seed: .*got '-1'" pick --scenario "$SC" --json {w}/p.json --seed -1
bad negative "option --index: .*got '-3'" pick --scenario "$SC" --json {w}/p.json --index -3
bad fractional "option --index: .*got '0.5'" pick --scenario "$SC" --json {w}/p.json --index 0.5
bad range "option --index: expected a trial index in \[0, 2147483647\], got '3000000000'" pick --scenario "$SC" --json {w}/p.json --index 3000000000
bad range "option --planner-timeout: expected seconds > 0, got '-1'" pick --scenario "$SC" --json {w}/p.json --planner-timeout -1
bad range "option --planner-timeout: expected a finite number, got 'inf'" pick --scenario "$SC" --json {w}/p.json --planner-timeout inf
bad extra "not expected: extra" pick --scenario "$SC" --json {w}/p.json extra

bad unknown "not expected: --bogus" rank "$tmp/in" --json {w}/r.json --bogus
bad extra "not expected: extra" rank "$tmp/in" extra --json {w}/r.json
bad required "dir is required" rank --json {w}/r.json

bad unknown "not expected: --bogus" render --scenario "$SC" --out {w}/r --bogus
bad number "option --width: .*got 'wide'" render --scenario "$SC" --out {w}/r --width wide
bad negative "option --height: expected an integer in \[1, 4096\], got '-5'" render --scenario "$SC" --out {w}/r --height -5
bad fractional "option --width: .*got '640.5'" render --scenario "$SC" --out {w}/r --width 640.5
bad range "option --width: .*got '5000'" render --scenario "$SC" --out {w}/r --width 5000
bad required "--out is required" render --scenario "$SC"

bad unknown "not expected: --bogus" report "$tmp/in" --bogus
bad number "option --failures: .*got 'many'" report "$tmp/in" --failures many
bad negative "option --failures: expected an integer >= 0, got '-1'" report "$tmp/in" --failures -1
bad fractional "option --failures: .*got '1.5'" report "$tmp/in" --failures 1.5
bad required "dir is required" report --failures 3

bad unknown "not expected: --bogus" scene --scenario "$SC" --out {w}/s.xml --bogus
bad number "option --seed: .*got '1e3'" scene --scenario "$SC" --out {w}/s.xml --seed 1e3
bad negative "option --trial: .*got '-1'" scene --scenario "$SC" --out {w}/s.xml --trial -1
bad fractional "option --trial: .*got '1.5'" scene --scenario "$SC" --out {w}/s.xml --trial 1.5
bad required "--out is required" scene --scenario "$SC"

bad unknown "not expected: --bogus" sensor-precision --ply {w}/p.ply --bogus
bad number "option --grid: .*got '3x'" sensor-precision --ply {w}/p.ply --grid 3x
bad negative "option --grid: expected an integer in \[1, 1000\], got '-1'" sensor-precision --ply {w}/p.ply --grid -1
bad fractional "option --grid: .*got '2.5'" sensor-precision --ply {w}/p.ply --grid 2.5
bad range "option --grid: .*got '1001'" sensor-precision --ply {w}/p.ply --grid 1001

bad unknown "not expected: --bogus" silhouette --heightmap "$HM" --svg {w}/f.svg --bogus
bad number "option --noise-mm: expected a finite number, got 'abc'" silhouette --heightmap "$HM" --svg {w}/f.svg --noise-mm abc
bad number "option --noise-mm: expected a finite number, got ''" silhouette --heightmap "$HM" --svg {w}/f.svg --noise-mm ""
bad range "option --dropout: expected a probability in \[0, 1\), got '1'" silhouette --heightmap "$HM" --svg {w}/f.svg --dropout 1
bad negative "option --index: .*got '-1'" silhouette --scenario "$SC" --svg {w}/f.svg --index -1
bad fractional "option --index: .*got '1.5'" silhouette --scenario "$SC" --svg {w}/f.svg --trial 1.5
bad negative "option --seed: .*got '-4'" silhouette --heightmap "$HM" --svg {w}/f.svg --seed -4

bad unknown "not expected: --bogus" trials --scenario "$SC" --out {w}/run --bogus
bad extra "not expected: extra" trials --scenario "$SC" --out {w}/run extra
bad number "option --seed: .*got 'abc'" trials --scenario "$SC" --out {w}/run --seed abc
bad number "option --planner-timeout: expected a finite number, got 'nan'" trials --scenario "$SC" --out {w}/run --planner-timeout nan
bad negative "option --trials: expected an integer >= 0, got '-3'" trials --scenario "$SC" --out {w}/run --trials -3
bad negative "option --threads: .*got '-1'" trials --scenario "$SC" --out {w}/run --threads -1
bad negative "option --evaluate-all: .*got '-2'" trials --scenario "$SC" --out {w}/run --evaluate-all -2
bad negative "option --clear: expected an integer >= 0, got '-1'" trials --scenario "$SC" --out {w}/run --clear=-1
bad fractional "option --trials: .*got '2.5'" trials --scenario "$SC" --out {w}/run --trials 2.5
bad fractional "option --snapshots: .*got '1.5'" trials --scenario "$SC" --out {w}/run --snapshots 1.5
bad fractional "option --clear: .*got '1.5'" trials --scenario "$SC" --out {w}/run --clear=1.5
bad range "option --trials: .*got '99999999999999999999' \(at most 9223372036854775807\)" trials --scenario "$SC" --out {w}/run --trials 99999999999999999999
bad empty "option --out: expected a folder" trials --scenario "$SC" --out ""
bad negative "option --planner-attempts: expected an integer >= 1, got '0'" trials --scenario "$SC" --out {w}/run --planner-attempts 0
bad fractional "option --planner-attempts: .*got '1.5'" trials --scenario "$SC" --out {w}/run --planner-attempts 1.5
bad range "--planner: expected dense-antipodal, exec:COMMAND or NAME=exec:COMMAND, got 'a b=exec:true'" trials --scenario "$SC" --out {w}/run --planner "a b=exec:true"
bad range "--planner: 'paper' is already among the criteria" trials --scenario "$SC" --out {w}/run --planner "paper=exec:true"
bad range "--planner-attempts and --planner-log: plain trials only" trials --scenario "$SC" --out {w}/run --planner-log --clear

bad unknown "not expected: --bogus" planner-check --planner exec:true --bogus
bad required "--planner is required" planner-check --scenario "$SC"
bad number "option --seed: .*got 'abc'" planner-check --planner exec:true --seed abc
bad negative "option --captures: .*got '0'" planner-check --planner exec:true --captures 0
bad fractional "option --captures: .*got '1.5'" planner-check --planner exec:true --captures 1.5
bad range "option --planner-timeout: expected seconds > 0, got '0'" planner-check --planner exec:true --planner-timeout 0
bad extra "not expected: extra" planner-check --planner exec:true extra

bad unknown "not expected: --bogus" fit-criterion "$tmp/in" --out {w}/m.json --bogus
bad number "option --l2: .*got 'abc'" fit-criterion "$tmp/in" --out {w}/m.json --l2 abc
bad negative "option --folds: .*got '-1'" fit-criterion "$tmp/in" --out {w}/m.json --folds -1
bad fractional "option --folds: .*got '2.5'" fit-criterion "$tmp/in" --out {w}/m.json --folds 2.5
bad range "option --l2: .*got '-0.5'" fit-criterion "$tmp/in" --out {w}/m.json --l2 -0.5

bad unknown "not expected: --bogus" status "$tmp/in" --bogus

bad unknown "not expected: --bogus" version --bogus
bad extra "not expected: extra" version extra

# --help: exit 0, the usage on stdout, nothing on stderr; for the program and each command.
commands=$("$binpick" --help | sed -n '/^Subcommands:/,$p' | awk 'NR > 1 && NF {print $1}')
[ "$(wc -w <<<"$commands")" -ge 13 ] || { echo "FAIL: commands from --help: $commands"; exit 1; }
for command in "" $commands; do
  # shellcheck disable=SC2086
  "$binpick" $command --help >"$tmp/stdout" 2>"$tmp/stderr"
  rc=$?
  if [ "$rc" -ne 0 ] || ! grep -q "^Usage:" "$tmp/stdout" || [ -s "$tmp/stderr" ]; then
    echo "FAIL help: binpick $command --help: exit $rc"
    failures=$((failures + 1))
  fi
done
bad required "a subcommand is required" ""

# Every command has each kind of case; the ones without numeric options only the first.
no_numbers=" criteria merge rank status version "
for command in $commands; do
  kinds="unknown"
  [[ "$no_numbers" == *" $command "* ]] || kinds="unknown number negative fractional"
  for kind in $kinds; do
    [ -n "${covered["$command:$kind"]:-}" ] || {
      echo "FAIL: no '$kind' case for binpick $command"
      failures=$((failures + 1))
    }
  done
done
[ "$failures" -eq 0 ] || { echo "$failures option cases failed"; exit 1; }
echo "options: $count bad command lines, each exit 2 with one error line and no output; --help exits 0"
