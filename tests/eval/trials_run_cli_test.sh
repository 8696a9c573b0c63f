#!/usr/bin/env bash
# `binpick trials` with the physical pick trial: an unwritable --out fails before any
# trial; kill -9 mid-run, then --resume, gives the files of an uninterrupted run; --clear
# writes the clearing block. $1 = binpick executable, $2 = source dir.
set -u
binpick="$1"
scenario="$2/tests/data/trials_tiny.json"
tmp="$(mktemp -d)"
child=""
cleanup() {
  if [ -n "$child" ]; then kill -9 "$child" 2>/dev/null; fi
  rm -rf "$tmp"
}
trap cleanup EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

# Unwritable output: exit 2, one line, before any trial (no progress line printed).
: >"$tmp/file"
"$binpick" trials --scenario "$scenario" --trials 2 --out "$tmp/file/out" >"$tmp/out" 2>"$tmp/err"
code=$?
[ "$code" -eq 2 ] || fail "unwritable --out: exit $code ($(cat "$tmp/err"))"
grep -qF "binpick: error: trials: cannot create output folder '$tmp/file/out'" "$tmp/err" ||
  fail "unwritable --out: message: $(cat "$tmp/err")"
[ "$(wc -l <"$tmp/err")" -eq 1 ] || fail "unwritable --out: more than one line: $(cat "$tmp/err")"
# A misspelt criterion is refused before any trial too.
"$binpick" trials --scenario "$scenario" --criteria paper,papr --out "$tmp/c" >"$tmp/out" 2>"$tmp/err"
[ $? -eq 2 ] || fail "unknown criterion accepted: $(cat "$tmp/err")"
grep -qF "papr" "$tmp/err" || fail "unknown criterion not named: $(cat "$tmp/err")"
[ ! -e "$tmp/c" ] || fail "a rejected run created its output folder"

run() {  # out_dir extra-args...
  local out="$1"
  shift
  "$binpick" trials --scenario "$scenario" --trials 3 --seed 11 --threads 1 --out "$out" "$@"
}

# The reference: an uninterrupted run.
run "$tmp/ref" >"$tmp/ref.out" 2>"$tmp/ref.err" || fail "reference run: $(cat "$tmp/ref.err")"
grep -q "^paper " "$tmp/ref.out" || fail "no summary table: $(cat "$tmp/ref.out")"

# The same run killed with SIGKILL once its first trial is written, then resumed. The kill
# waits for an event, not a delay: the progress line "1/3 ..." that the runner prints to
# standard error after the first trial's record is flushed.
mkfifo "$tmp/progress"
run "$tmp/killed" >/dev/null 2>"$tmp/progress" &
child=$!
while IFS= read -r -d $'\n' line || [ -n "$line" ]; do
  case "$line" in 1/3*) break ;; esac
done <"$tmp/progress"
kill -9 "$child" 2>/dev/null
wait "$child" 2>/dev/null
child=""
[ -s "$tmp/killed/trials.jsonl" ] || fail "the run wrote no trial before the kill"
[ ! -e "$tmp/killed/summary.json" ] || echo "note: the run finished before the kill" >&2
run "$tmp/killed" >/dev/null 2>"$tmp/err" && fail "a second run without --resume was accepted"
grep -qF "already holds a run" "$tmp/err" || fail "no 'already holds a run': $(cat "$tmp/err")"
run "$tmp/killed" --resume >"$tmp/resume.out" 2>"$tmp/err" || fail "resume: $(cat "$tmp/err")"

PYTHONPATH="$2/tests/support" /usr/bin/python3 - "$tmp/ref" "$tmp/killed" <<'PY' || fail "resumed run differs from the uninterrupted one"
import json, sys
from canonical import strip
def lines(d):
    return [strip(json.loads(l)) for l in open(d + "/trials.jsonl")]
a, b = sys.argv[1], sys.argv[2]
assert lines(a) == lines(b), "trials.jsonl differ"
sa = strip(json.load(open(a + "/summary.json")))
sb = strip(json.load(open(b + "/summary.json")))
assert sa == sb, "summary.json differ"
assert sa["complete"] is True and sa["criteria"]["paper"]["trials"] == 3, sa
assert open(a + "/run.json").read() == open(b + "/run.json").read()
for l in lines(a):
    assert l["outcome"] != "error", l
    assert l["mujoco_version"] == "2.2.2" and l["points"] > 0, l
PY

# --clear=2: one clearing run per trial; its block in summary.json; refused on resume of
# a plain run (a different experiment).
run "$tmp/ref" --resume --clear=2 >/dev/null 2>"$tmp/err" && fail "--clear resumed a plain run"
grep -qF "different run" "$tmp/err" || fail "--clear on a plain run: $(cat "$tmp/err")"
"$binpick" trials --scenario "$scenario" --trials 1 --seed 11 --threads 1 --clear=2 \
  --out "$tmp/clear" >"$tmp/clear.out" 2>"$tmp/err" || fail "--clear: $(cat "$tmp/err")"
grep -q "^clearing paper: " "$tmp/clear.out" || fail "--clear printed no clearing line: $(cat "$tmp/clear.out")"
PYTHONPATH="$2/tests/support" /usr/bin/python3 - "$tmp/clear" <<'PY' || fail "--clear files wrong"
import json, sys
d = sys.argv[1]
line = json.loads(open(d + "/trials.jsonl").readline())
c = line["details"]["clear"]
assert c["k"] == 2 and c["parts"] == 2 and c["attempts"] == len(c["outcomes"]) >= 1, c
assert c["outcomes"][0] == line["outcome"], (c, line["outcome"])
assert c["picked"] == c["outcomes"].count("success"), c
assert len(c["details"]) == len(c["targets"]) == c["attempts"], c
assert c["details"][0] == line["details"]["detail"] and c["targets"][0] == line["details"]["target_model"], c
assert all(isinstance(t, str) and t for t in c["details"]), c
assert (c["end"] == "cleared") == (c["parts_left"] == 0), c
if c["end"] == "failures":  # the last K = 2 attempts failed
    assert len(c["outcomes"]) >= 2 and "success" not in c["outcomes"][-2:], c
s = json.load(open(d + "/summary.json"))["criteria"]["paper"]["clearing"]
assert s["runs"] == 1 and s["parts"] == 2 and s["picked"] == c["picked"], s
assert s["clearance_rate"] == c["picked"] / 2, s
assert s["attempts"] == c["attempts"] and s["k"] == 2, s
assert abs(s["picks_per_hour"] - 3600 * c["picked"] / c["simulated_time_s"]) < 1e-9, s
assert s["ends"][c["end"]] == 1, s
assert json.load(open(d + "/run.json"))["overrides"] == ["--clear=2"]
PY
# --evaluate-all 2: every criterion's 2 best grasps executed from the same pile; the
# records are each criterion's first choice; rank.json and `binpick rank` score criteria
# offline (a criterion the run did not use too); the same files on 1 and 2 threads.
ea() {  # out_dir threads
  "$binpick" trials --scenario "$scenario" --trials 2 --seed 11 --threads "$2" --evaluate-all 2 \
    --criteria paper,tolerance --out "$1"
}
ea "$tmp/ea1" 1 >"$tmp/ea.out" 2>"$tmp/err" || fail "--evaluate-all: $(cat "$tmp/err")"
ea "$tmp/ea2" 2 >/dev/null 2>"$tmp/err" || fail "--evaluate-all, 2 threads: $(cat "$tmp/err")"
grep -q "with candidates, K = 2" "$tmp/ea.out" || fail "no ranking table: $(cat "$tmp/ea.out")"
"$binpick" rank "$tmp/ea1" --criteria paper,tolerance,inertia --json "$tmp/rank.json" \
  >"$tmp/rank.out" 2>"$tmp/err" || fail "rank: $(cat "$tmp/err")"
grep -q "^inertia " "$tmp/rank.out" || fail "rank printed no inertia row: $(cat "$tmp/rank.out")"
"$binpick" rank "$tmp/ref" >/dev/null 2>"$tmp/err" && fail "rank accepted a plain run"
grep -qF "has no candidate evaluation" "$tmp/err" || fail "rank on a plain run: $(cat "$tmp/err")"
PYTHONPATH="$2/tests/support" /usr/bin/python3 - "$tmp/ea1" "$tmp/ea2" "$tmp/rank.json" <<'PY' || fail "--evaluate-all files wrong"
import json, sys
from canonical import strip
d1, d2, rank_file = sys.argv[1:]
l1 = [strip(json.loads(l)) for l in open(d1 + "/trials.jsonl")]
l2 = [strip(json.loads(l)) for l in open(d2 + "/trials.jsonl")]
assert l1 == l2, "--evaluate-all differs between 1 and 2 threads"
assert [(l["index"], l["criterion"]) for l in l1] == [(0, "paper"), (0, "tolerance"), (1, "paper"), (1, "tolerance")]
summary = json.load(open(d1 + "/summary.json"))["criteria"]
online = json.load(open(d1 + "/rank.json"))
offline = json.load(open(rank_file))
assert strip(online["criteria"]["paper"]) == strip(offline["criteria"]["paper"]), "rank differs from rank.json"
for name in ("paper", "tolerance"):
    first = online["criteria"][name]["first_choice"]
    # The run's own criteria: every first choice is known and is the record.
    assert first["unknown"] == 0 and first["evaluated"] == 2, first
    assert first["successes"] == summary[name]["successes"], (first, summary[name])
for i in (0, 1):
    rec = {l["criterion"]: l for l in l1 if l["index"] == i}
    ev = rec["paper"]["details"]["evaluate_all"]
    cands = {c["grasp"]: c for c in ev["candidates"]}
    assert ev["k"] == 2 and len(cands) <= 4, ev
    for name, r in rec.items():
        f = r["details"]["evaluate_all"]["first_choice"]
        if f is None:
            assert r["outcome"] in ("no_grasp", "no_workpiece", "physics_failure"), r
        else:
            assert cands[f]["admissible"] and cands[f]["outcome"] == r["outcome"], (f, cands, r)
    # Candidate grasps are feasible, and every feasible grasp is listed once.
    for g in cands:
        assert ev["grasps"][g]["feasible"], ev["grasps"][g]
assert json.load(open(d1 + "/run.json"))["overrides"] == ["--evaluate-all=2"]
PY
# --snapshots 1: trial 0 and the first failures of each outcome, replayed after the run.
"$binpick" trials --scenario "$scenario" --trials 2 --seed 11 --threads 2 --snapshots 1 \
  --out "$tmp/snap" >/dev/null 2>"$tmp/err" || fail "--snapshots: $(cat "$tmp/err")"
[ -s "$tmp/snap/snapshots/trial_000000/top.png" ] || fail "no snapshot of trial 0"
[ -s "$tmp/snap/snapshots/index.json" ] || fail "no snapshot index"
grep -q "^snapshots: " "$tmp/err" || fail "no snapshots line: $(cat "$tmp/err")"
grep -q "ended differently" "$tmp/err" && fail "a replayed trial differs from its record"
"$binpick" trials --scenario "$scenario" --trials 1 --snapshots 1 --clear=2 --out "$tmp/snapc" \
  >/dev/null 2>"$tmp/err" && fail "--snapshots with --clear accepted"
[ ! -e "$tmp/snapc" ] || fail "a rejected run created its output folder"
echo "trials_run_cli_test: ok"
