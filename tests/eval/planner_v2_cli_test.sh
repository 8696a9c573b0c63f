#!/usr/bin/env bash
# Planner protocol 2 through scripted planners (tests/data/planners/v2.py and friends):
# (1) pre_grasp_opening: used when valid, skipped with the reason when not; (2) the
# organised cloud and (3) the identity viewpoint, read by the planner itself; (4) the
# grazing limit in the request and camera.json; (5) the reply's info in the record, the
# stderr tail in DIR/planner_logs (--planner-log), an oversized info is planner_error;
# (6) NAME=exec:COMMAND names the criterion; (7) --planner-attempts K: the next grasps
# on the state the failure left, each attempt recorded, K = 1 the same first attempt;
# (8) planning_cpu_time_s beside planning_time_s; a v1 reply read by v1 rules; and
# `binpick planner-check`. $1 = binpick executable, $2 = source dir.
src="$2"
source "$src/tests/support/cli_test_lib.sh" "$@"
scenario="$src/tests/data/trials_tiny.json"
planners="$src/tests/data/planners"
py=/usr/bin/python3
v2="exec:$py $planners/v2.py"

# planner-check: verdicts per grasp; exit 0 for a good planner, 1 for a failing one.
"$binpick" planner-check --scenario "$scenario" --seed 11 --captures 2 \
  --planner "v2=$v2 openings" >"$tmp/check.out" 2>"$tmp/err" || fail "planner-check: $(cat "$tmp/err")"
[ "$(grep -c 'reply read as binpick-planner/2: 4 grasps, info kept' "$tmp/check.out")" = 2 ] ||
  fail "planner-check replies: $(cat "$tmp/check.out")"
grep -q 'grasp 1 (score 0.8): executable (part [0-9]*, opening 0.0500 m, pre-grasp 0.0900 m' "$tmp/check.out" ||
  fail "planner-check: a valid pre_grasp_opening: $(cat "$tmp/check.out")"
grep -q 'grasp 0 (score 0.9): executable .*pre-grasp 0.0700 m' "$tmp/check.out" ||
  fail "planner-check: the default pre-grasp opening (0.05 + 2 x 0.01): $(cat "$tmp/check.out")"
grep -q 'grasp 2 (score 0.7): skipped: pre_grasp_opening wider than max_opening' "$tmp/check.out" ||
  fail "planner-check: too wide: $(cat "$tmp/check.out")"
grep -q 'grasp 3 (score 0.6): skipped: pre_grasp_opening narrower than opening' "$tmp/check.out" ||
  fail "planner-check: too narrow: $(cat "$tmp/check.out")"
grep -q '^ok: 0 of 2 replies failed' "$tmp/check.out" || fail "planner-check summary: $(cat "$tmp/check.out")"
"$binpick" planner-check --scenario "$scenario" --seed 11 --captures 1 \
  --planner "exec:sh $planners/good.sh" >"$tmp/check1.out" 2>&1 || fail "planner-check of a v1 planner"
grep -q 'grasp 1 (score 0.5): skipped: not top-down' "$tmp/check1.out" || fail "v1 check: $(cat "$tmp/check1.out")"
"$binpick" planner-check --scenario "$scenario" --seed 11 --captures 1 \
  --planner "$v2 bad_info" >"$tmp/check2.out" 2>&1 && fail "an oversized info passed planner-check"
grep -q 'protocol failure: malformed reply: info: [0-9]* bytes serialised, at most 4096' "$tmp/check2.out" ||
  fail "oversized info: $(cat "$tmp/check2.out")"
"$binpick" planner-check --planner "exec:sh $planners/crash.sh" --scenario "$scenario" --captures 1 \
  >"$tmp/check3.out" 2>&1 && fail "a crashing planner passed planner-check"
grep -q '^FAIL: 1 of 1 replies failed' "$tmp/check3.out" || fail "crash check: $(cat "$tmp/check3.out")"
expect 2 "binpick: error: --planner: expected exec:COMMAND or NAME=exec:COMMAND, got 'dense-antipodal'" -- \
  "$binpick" planner-check --planner dense-antipodal --scenario "$scenario"

# A paired run: K = 1 and K = 3 from the same piles, named planners, logs.
for k in 1 3; do
  "$binpick" trials --scenario "$scenario" --seed 11 --trials 3 --threads 2 --criteria paper \
    --planner "v2=$v2 ranked" --planner "v1=exec:sh $planners/v1_reply.sh" \
    --planner "sleepy=exec:sh $planners/sleepy.sh" --planner "big=$v2 bad_info" \
    --planner-attempts $k --planner-log --out "$tmp/run$k" >/dev/null 2>"$tmp/err" ||
    fail "trials K=$k: $(cat "$tmp/err")"
done
"$py" - "$tmp/run1" "$tmp/run3" <<'PY' || fail "protocol 2 records wrong"
import json, os, sys
def load(d):
    return [json.loads(l) for l in open(d + "/trials.jsonl")]
one, three = load(sys.argv[1]), load(sys.argv[2])
names = ["paper", "v2", "v1", "sleepy", "big"]
assert [r["criterion"] for r in one] == names * 3, [r["criterion"] for r in one]
s = json.load(open(sys.argv[1] + "/summary.json"))
assert list(s["criteria"]) == names, list(s["criteria"])
by = lambda rs, c: [r for r in rs if r["criterion"] == c]
retried = 0
for a, b in zip(by(one, "v2"), by(three, "v2")):
    # (5) info kept; (8) CPU time beside wall time.
    assert a["details"]["planner_info"]["wrapper"] == "v2.py", a["details"]
    assert a["planning_cpu_time_s"] > 0.0 and a["planning_time_s"] > 0.0, a
    # (7) K = 1: no attempts list; K = 3: the first attempt is K = 1's pick.
    assert a["details"]["attempts"] == [], a["details"]["attempts"]
    att = b["details"]["attempts"]
    assert 1 <= len(att) <= 3 and att[0]["result"] == a["outcome"], (a["outcome"], att)
    assert att[0]["detail"].startswith("grasp 0: "), att
    assert b["outcome"] == att[-1]["result"], (b["outcome"], att)
    for x in att[:-1]:
        assert x["result"] in ("missed", "approach_collision", "dropped_lift"), att
    if len(att) > 1:
        retried += 1
assert retried >= 1, "no trial retried"
for r in by(one, "v1"):  # a v1 reply: its info and bad pre_grasp_opening ignored
    assert r["outcome"] != "planner_error", r
    assert "planner_info" not in r["details"], r["details"]
for r in by(one, "sleepy"):  # a sleeping planner: CPU time far below its wall time
    assert 0.0 <= r["planning_cpu_time_s"] < 0.5 * r["planning_time_s"], r
for r in by(one, "big"):
    assert r["outcome"] == "planner_error" and "info: " in r["details"]["detail"], r
for r in by(one, "paper"):
    assert "planning_cpu_time_s" not in r, r
# (5) the per-trial planner logs: one per trial and exec: planner, the stderr tail.
logs = sorted(os.listdir(sys.argv[1] + "/planner_logs"))
assert logs == sorted("%d_%s.log" % (i, n) for i in range(3) for n in names[1:]), logs
text = open(sys.argv[1] + "/planner_logs/0_v2.log").read()
assert text.startswith("v2 planner: top point"), text
assert open(sys.argv[1] + "/planner_logs/0_v1.log").read() == ""
PY

# Without --planner-log no logs; the named planner in `binpick pick`.
"$binpick" pick --scenario "$scenario" --seed 11 --planner "mine=$v2 ranked" >"$tmp/pick.json" 2>"$tmp/err" ||
  fail "pick NAME=exec: $(cat "$tmp/err")"
"$py" -c "
import json, sys
r = json.load(open('$tmp/pick.json'))
assert r['criterion'] == 'mine', r['criterion']
assert r['grasp']['pre_grasp_opening'] == 0.01, r['grasp']
assert r['planner_info']['mode'] == 'ranked', r
" || fail "pick record of a named planner"
# A protocol-1 planner that insists on "binpick-planner/1" keeps working unchanged: it
# refuses the /2 request (exit 3, no reply) and is asked again in protocol 1; its picks are
# those of the same grasps from a planner that accepts both.
"$binpick" planner-check --scenario "$scenario" --seed 11 --captures 1 \
  --planner "exec:sh $planners/v1_strict.sh" >"$tmp/check4.out" 2>&1 ||
  fail "planner-check of a strict v1 planner: $(cat "$tmp/check4.out")"
grep -q 'refused the binpick-planner/2 request; asked again as binpick-planner/1' "$tmp/check4.out" ||
  fail "strict v1 check: $(cat "$tmp/check4.out")"
"$binpick" trials --scenario "$scenario" --seed 11 --trials 2 --threads 1 --criteria paper \
  --planner "strict=exec:sh $planners/v1_strict.sh" --planner "both=exec:sh $planners/good.sh" \
  --out "$tmp/strict" >/dev/null 2>"$tmp/err" || fail "trials, strict v1: $(cat "$tmp/err")"
"$py" - "$tmp/strict" <<'PY' || fail "strict v1 planner records wrong"
import json, sys
rs = [json.loads(l) for l in open(sys.argv[1] + "/trials.jsonl")]
strict = [r for r in rs if r["criterion"] == "strict"]
both = [r for r in rs if r["criterion"] == "both"]
assert len(strict) == len(both) == 2, rs
for a, b in zip(strict, both):
    assert a["outcome"] != "planner_error", a
    assert a["details"]["planner_request_protocol"] == "binpick-planner/1", a["details"]
    assert "planner_request_protocol" not in b["details"], b["details"]
    assert (a["outcome"], a["grasp_type"], a["points"]) == (b["outcome"], b["grasp_type"], b["points"]), (a, b)
PY
echo "planner_v2_cli_test: ok"
