#!/usr/bin/env bash
# Fault injection, physics: a pile whose simulation blows up is a `physics_failure` trial
# (not a crash, not an `error`), the run goes on to the next trial and the summary counts
# it. Two ways to break the physics of tests/data/trials_tiny.json: a 0.1 s explicit Euler
# step with one solver iteration and impratio 1e4 (the parts diverge to hundreds of m/s),
# and a one-contact buffer (MuJoCo drops contacts). $1 = binpick executable, $2 = source dir.
set -u
binpick="$1"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

make_scenario() {  # out.json physics-json
  python3 - "$2/tests/data/trials_tiny.json" "$1" "$3" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
s["physics"].update(json.loads(sys.argv[3]))
json.dump(s, open(sys.argv[2], "w"))
PY
}

check_run() {  # name physics-json detail-regex
  local name="$1" physics="$2" detail="$3"
  make_scenario "$tmp/$name.json" "$SRC" "$physics" || fail "$name: cannot write the scenario"
  "$binpick" trials --scenario "$tmp/$name.json" --trials 3 --seed 3 --threads 1 \
    --out "$tmp/$name" >"$tmp/$name.out" 2>"$tmp/$name.err" ||
    fail "$name: exit $? ($(tail -3 "$tmp/$name.err"))"
  grep -q "physics_failure 3" "$tmp/$name.out" || fail "$name: table: $(cat "$tmp/$name.out")"
  python3 - "$tmp/$name" "$detail" <<'PY' || fail "$name: files wrong"
import json, re, sys
d, detail = sys.argv[1], sys.argv[2]
lines = [json.loads(l) for l in open(d + "/trials.jsonl")]
assert [l["index"] for l in lines] == [0, 1, 2], lines
for l in lines:
    assert l["outcome"] == "physics_failure", l
    assert l["error"] is None, l
    assert l["details"]["pile_status"] == "exploded", l
    assert re.search(detail, l["details"]["detail"]), l["details"]["detail"]
s = json.load(open(d + "/summary.json"))
assert s["complete"] is True, s
c = s["criteria"]["paper"]
assert c["trials"] == 3 and c["outcomes"]["physics_failure"] == 3, c
assert c["outcomes"]["error"] == 0 and c["outcomes"]["success"] == 0, c
PY
}

SRC="$2"
check_run diverging \
  '{"timestep": 0.1, "integrator": "Euler", "iterations": 1, "impratio": 10000,
    "pick": {"timestep": 0.1, "iterations": 1, "impratio": 10000}}' \
  '(speed|velocity) .*[0-9]+'
check_run contact_buffer '{"nconmax": 1}' 'nconmax'
echo "physics_failure_cli_test: ok"
