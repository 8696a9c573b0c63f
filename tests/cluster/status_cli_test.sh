#!/usr/bin/env bash
# `binpick status` on hand-written shard folders of a 7-trial, 2-criterion run with K = 4.
# $1 = binpick executable, $2 = source dir. Exits non-zero on the first failure.
# binpick, tmp, fail and expect:
source "$(dirname "$0")/../support/cli_test_lib.sh" "$@"

write_run() {  # dir shard_index shard_count [seed]
  mkdir -p "$1"
  cat >"$1/run.json" <<JSON
{"seed": ${4:-5}, "trials": 7, "criteria": ["paper", "tolerance"],
 "shard": {"index": $2, "count": $3}, "overrides": [], "scenario_file": "s.json",
 "scenario_hash": "00000000000000aa", "binpick_version": "0.1.0", "mujoco_version": "2.2.2",
 "scenario": {}}
JSON
  : >"$1/trials.jsonl"
}
line() {  # index criterion: one record line
  echo "{\"seed\":5,\"index\":$1,\"trial_seed\":$((100 + $1)),\"criterion\":\"$2\",\"outcome\":\"success\",\"slip_mm\":0.5,\"slip_deg\":0.5,\"points\":30,\"sensing_time_s\":0.03,\"planning_time_s\":0.01,\"simulated_time_s\":6.0,\"wall_time_s\":2.0,\"grasp_type\":\"trapezoid\",\"grasp_score\":0.7,\"binpick_version\":\"0.1.0\",\"mujoco_version\":\"2.2.2\",\"scenario_hash\":\"00000000000000aa\",\"error\":null}"
}
# Shard 0/4 (trials 0, 4): finished, lines in completion order.
write_run "$tmp/s0" 0 4
{ line 4 tolerance; line 0 paper; line 4 paper; line 0 tolerance; } >>"$tmp/s0/trials.jsonl"
# Shard 1/4 (trials 1, 5): trial 1 whole, trial 5 with one criterion and a cut-off line,
# as a shard killed mid-write leaves it.
write_run "$tmp/s1" 1 4
{ line 1 paper; line 1 tolerance; line 5 paper; } >>"$tmp/s1/trials.jsonl"
line 5 tolerance | head -c 40 >>"$tmp/s1/trials.jsonl"
# Shard 2/4 (trials 2, 6): started, nothing written yet. Shard 3/4: no folder.
write_run "$tmp/s2" 2 4
rm "$tmp/s2/trials.jsonl"

"$binpick" status "$tmp/s0" "$tmp/s1" "$tmp/s2" >"$tmp/out" 2>"$tmp/err" ||
  fail "status: $(cat "$tmp/err")"
grep -Eq "^0/4 +2/2 +0  finished +$tmp/s0$" "$tmp/out" || fail "shard 0 row: $(cat "$tmp/out")"
grep -Eq "^1/4 +1/2 +1  unfinished +$tmp/s1$" "$tmp/out" || fail "shard 1 row: $(cat "$tmp/out")"
grep -Eq "^2/4 +0/2 +2  unfinished +$tmp/s2$" "$tmp/out" || fail "shard 2 row: $(cat "$tmp/out")"
grep -qx "no folder holds shards 3 (1 trials)" "$tmp/out" || fail "absent shard: $(cat "$tmp/out")"
grep -qx "resubmit array indices 1,2,3 (they resume)" "$tmp/out" || fail "resubmit: $(cat "$tmp/out")"

"$binpick" status --json "$tmp/s0" "$tmp/s1" "$tmp/s2" >"$tmp/status.json" 2>"$tmp/err" ||
  fail "status --json: $(cat "$tmp/err")"
python3 - "$tmp/status.json" "$tmp" <<'PY' || fail "status --json wrong: $(cat "$tmp/status.json")"
import json, sys
s = json.load(open(sys.argv[1]))
t = sys.argv[2]
assert s["trials"] == 7 and s["criteria"] == ["paper", "tolerance"] and s["seed"] == 5, s
rows = [(r["dir"], r["shard"]["index"], r["shard"]["count"], r["trials"], r["done"],
         r["missing"], r["finished"]) for r in s["shards"]]
assert rows == [(t + "/s0", 0, 4, 2, 2, 0, True), (t + "/s1", 1, 4, 2, 1, 1, False),
                (t + "/s2", 2, 4, 2, 0, 2, False)], rows
assert s["absent_shards"] == [3] and s["uncovered_trials"] == 1, s
assert s["resubmit"] == [1, 2, 3] and s["finished"] is False, s
PY

# Finished: every shard whole (shard 1 completed, shards 2 and 3 written).
head -n 3 "$tmp/s1/trials.jsonl" >"$tmp/s1/t" && mv "$tmp/s1/t" "$tmp/s1/trials.jsonl"
line 5 tolerance >>"$tmp/s1/trials.jsonl"
{ line 2 paper; line 2 tolerance; line 6 paper; line 6 tolerance; } >"$tmp/s2/trials.jsonl"
write_run "$tmp/s3" 3 4
{ line 3 paper; line 3 tolerance; } >>"$tmp/s3/trials.jsonl"
"$binpick" status "$tmp"/s? >"$tmp/out" 2>"$tmp/err" || fail "status: $(cat "$tmp/err")"
grep -qx "finished: all 7 trials done; merge the folders" "$tmp/out" || fail "finished: $(cat "$tmp/out")"
[ "$(grep -c ' finished ' "$tmp/out")" -eq 4 ] || fail "not 4 finished rows: $(cat "$tmp/out")"
"$binpick" merge "$tmp"/s? --out "$tmp/merged" >/dev/null 2>"$tmp/err" ||
  fail "merge of the finished shards: $(cat "$tmp/err")"

# Shards of different K: the uncovered trials are counted, no indices to resubmit.
write_run "$tmp/k2" 1 2
expect 0 "" -- "$binpick" status "$tmp/s0" "$tmp/k2"
grep -qx "no folder covers 2 trials" "$tmp/out" || fail "mixed K: $(cat "$tmp/out")"

# Errors: one line, exit 2, naming the folder or the difference.
expect 2 "binpick: error: status: '$tmp/none' holds no run.json" -- "$binpick" status "$tmp/none"
write_run "$tmp/other" 1 4 6
expect 2 "status: '$tmp/other' is a different run from '$tmp/s0' (seed 5 vs 6)" -- \
  "$binpick" status "$tmp/s0" "$tmp/other"
write_run "$tmp/stray" 1 4
line 2 paper >>"$tmp/stray/trials.jsonl"
expect 2 "status: '$tmp/stray' holds trial 2, outside its shard" -- "$binpick" status "$tmp/stray"
write_run "$tmp/bad" 0 4
echo '{"index": "x"}' >>"$tmp/bad/trials.jsonl"
expect 2 "$tmp/bad/trials.jsonl" -- "$binpick" status "$tmp/bad"
[ "$(wc -l <"$tmp/err")" -eq 1 ] || fail "more than one error line: $(cat "$tmp/err")"
[ ! -s "$tmp/out" ] || fail "an error printed output: $(cat "$tmp/out")"
expect 2 "dirs is required" -- "$binpick" status
echo "status_cli_test: ok"
