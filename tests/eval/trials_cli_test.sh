#!/usr/bin/env bash
# `binpick trials` and `binpick merge` from the command line.
# $1 = binpick executable, $2 = source dir. Exits non-zero on the first failure.
# binpick, tmp, fail and expect:
source "$(dirname "$0")/../support/cli_test_lib.sh" "$@"

# Bad options: exit 2 with one line naming the option and value, nothing created.
expect 2 "--shard: expected I/K with integers 0 <= I < K, got '3/2'" -- \
  "$binpick" trials --shard 3/2 --out "$tmp/a"
expect 2 "--set: expected PATH=V1,V2,..., got 'noise'" -- "$binpick" trials --set noise --out "$tmp/a"
expect 2 "--criteria: 'paper' appears twice" -- "$binpick" trials --criteria paper,paper --out "$tmp/a"
expect 2 "cannot read '$tmp/missing.json'" -- "$binpick" trials --scenario "$tmp/missing.json" --out "$tmp/a"
[ ! -e "$tmp/a" ] || fail "a rejected run created its output folder"

# Runs with the physical trial: tests/eval/trials_run_cli_test.sh.

# merge: two hand-written shards of a 3-trial run (the documented formats).
write_shard() {  # dir shard_index indices...
  local dir="$1" index="$2"
  shift 2
  mkdir -p "$dir"
  cat >"$dir/run.json" <<JSON
{"seed": 5, "trials": 3, "criteria": ["paper"], "shard": {"index": $index, "count": 2},
 "overrides": [], "scenario_file": "s.json", "scenario_hash": "00000000000000aa",
 "binpick_version": "0.1.0", "mujoco_version": "2.2.2", "scenario": {}}
JSON
  : >"$dir/trials.jsonl"
  for i in "$@"; do
    local outcome=success slip=0.5
    if [ "$i" -eq 1 ]; then outcome=missed slip=null; fi
    echo "{\"seed\":5,\"index\":$i,\"trial_seed\":$((100 + i)),\"criterion\":\"paper\",\"outcome\":\"$outcome\",\"slip_mm\":$slip,\"slip_deg\":$slip,\"points\":30,\"sensing_time_s\":0.03,\"planning_time_s\":0.01,\"simulated_time_s\":6.0,\"wall_time_s\":2.0,\"grasp_type\":\"trapezoid\",\"grasp_score\":0.7,\"binpick_version\":\"0.1.0\",\"mujoco_version\":\"2.2.2\",\"scenario_hash\":\"00000000000000aa\",\"error\":null}" >>"$dir/trials.jsonl"
  done
}
write_shard "$tmp/s0" 0 2 0   # shard 0/2: trials 0 and 2, out of order
write_shard "$tmp/s1" 1 1     # shard 1/2: trial 1

expect 2 "merge: trial 1 is missing (no input folder covers it" -- "$binpick" merge "$tmp/s0" --out "$tmp/m0"
[ ! -e "$tmp/m0" ] || fail "a refused merge created its output folder"
"$binpick" merge "$tmp/s0" "$tmp/s1" --out "$tmp/m" >"$tmp/out" 2>"$tmp/err" ||
  fail "merge failed: $(cat "$tmp/err")"
grep -q "paper" "$tmp/out" || fail "merge printed no table: $(cat "$tmp/out")"
python3 - "$tmp/m" <<'PY' || fail "merged files wrong"
import json, sys
d = sys.argv[1]
lines = [json.loads(l) for l in open(d + "/trials.jsonl")]
assert [l["index"] for l in lines] == [0, 1, 2], lines
s = json.load(open(d + "/summary.json"))
c = s["criteria"]["paper"]
assert c["trials"] == 3 and c["successes"] == 2, c
assert abs(c["success_rate"] - 2 / 3) < 1e-15
assert c["outcomes"]["missed"] == 1
assert c["slip_mm"]["n"] == 2 and c["slip_mm"]["max"] == 0.5
assert abs(c["picks_per_hour"] - 3600 * 2 / 18) < 1e-9
assert s["complete"] is True and s["run"]["shard"] == {"index": 0, "count": 1}
r = json.load(open(d + "/run.json"))
assert r["shard"] == {"index": 0, "count": 1} and r["seed"] == 5
assert "criteria,paper,,successes,2" in open(d + "/summary.csv").read()
PY
# Merging again into the same folder is refused; an existing run is never overwritten.
expect 2 "already holds a run" -- "$binpick" merge "$tmp/s0" "$tmp/s1" --out "$tmp/m"
echo "trials_cli_test: ok"
