#!/usr/bin/env bash
# External planners and the dense baseline in `binpick pick` and `binpick trials`: a good
# scripted planner's grasps are executed; one that hangs, one that crashes and one that
# prints garbage each give planner_error and the run goes on; dense-antipodal picks from
# the same piles as the paper's criterion. $1 = binpick executable, $2 = source dir.
set -u
binpick="$1"
src="$2"
scenario="$src/tests/data/trials_tiny.json"
planners="$src/tests/data/planners"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

# Bad options: one line, exit 2, nothing run.
"$binpick" pick --scenario "$scenario" --planner "nonsense" >"$tmp/out" 2>"$tmp/err" &&
  fail "a bad --planner was accepted"
grep -qF "expected dense-antipodal or exec:COMMAND, got 'nonsense'" "$tmp/err" ||
  fail "bad --planner: $(cat "$tmp/err")"
"$binpick" trials --scenario "$scenario" --planner "exec:" --out "$tmp/x" >/dev/null 2>"$tmp/err" &&
  fail "an empty exec: command was accepted"
[ ! -e "$tmp/x" ] || fail "a rejected run created its output folder"
"$binpick" trials --scenario "$scenario" --planner-timeout 0 --out "$tmp/x" >/dev/null 2>"$tmp/err" &&
  fail "--planner-timeout 0 was accepted"
grep -qF -- "--planner-timeout: expected seconds > 0" "$tmp/err" || fail "timeout 0: $(cat "$tmp/err")"

# One pick with the good planner: its first grasp is executed (the second approaches at
# 45 degrees: not executable).
"$binpick" pick --scenario "$scenario" --seed 11 --planner "exec:sh $planners/good.sh" \
  >"$tmp/pick.json" 2>"$tmp/err" || fail "pick with the good planner: $(cat "$tmp/err")"
python3 - "$tmp/pick.json" <<'PY' || fail "pick record of the good planner wrong"
import json, sys
r = json.load(open(sys.argv[1]))
assert r["criterion"].startswith("exec:"), r["criterion"]
assert r["outcome"] != "planner_error", r
assert r["grasps_found"] == 2, r
assert r["points"] == 640 * 480, r["points"]
if r["grasp"] is not None:
    assert r["grasp"]["type"] == "planned" and r["grasp"]["opening"] == 0.04, r["grasp"]
PY

# A paired run: paper, dense-antipodal, the good planner and three broken ones.
"$binpick" trials --scenario "$scenario" --trials 2 --seed 11 --threads 2 --criteria paper \
  --planner dense-antipodal --planner "exec:sh $planners/good.sh" \
  --planner "exec:sh $planners/hang.sh" --planner "exec:sh $planners/crash.sh" \
  --planner "exec:sh $planners/garbage.sh" --planner-timeout 1 --out "$tmp/run" \
  >"$tmp/run.out" 2>"$tmp/err" || fail "paired run with planners: $(cat "$tmp/err")"
python3 - "$tmp/run" "$planners" <<'PY' || fail "paired run with planners wrong"
import json, sys
d, planners = sys.argv[1], sys.argv[2]
lines = [json.loads(l) for l in open(d + "/trials.jsonl")]
names = ["paper", "dense-antipodal"] + ["exec:sh %s/%s.sh" % (planners, n) for n in ("good", "hang", "crash", "garbage")]
assert [l["criterion"] for l in lines] == names * 2, [l["criterion"] for l in lines]
by = {}
for l in lines:
    by.setdefault(l["criterion"], []).append(l)
for l in by[names[0]] + by[names[1]] + by[names[2]]:
    assert l["outcome"] not in ("planner_error", "error"), l
for l in by[names[1]]:
    assert l["points"] == 640 * 480, l
for name, word in ((names[3], "timed out"), (names[4], "signal"), (names[5], "")):
    for l in by[name]:
        assert l["outcome"] == "planner_error", l
        assert word in l["details"]["detail"], (word, l["details"]["detail"])
s = json.load(open(d + "/summary.json"))
assert set(s["criteria"]) == set(names), list(s["criteria"])
assert s["criteria"][names[3]]["outcomes"]["planner_error"] == 2, s["criteria"][names[3]]["outcomes"]
PY
[ ! -e "$tmp/run/planner_logs" ] || fail "planner logs written without --planner-log"
echo "planner_cli_test: ok"
