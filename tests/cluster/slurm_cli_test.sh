#!/usr/bin/env bash
# The Slurm batch scripts on a real one-node cluster (scripts/slurm/local-cluster.sh):
# scripts/slurm/binpick-slurm submits 4 array tasks of scenarios/paper.json (12 trials,
# criteria paper,tolerance) and the merge; the merged files must equal one machine's run
# of the same trials, wall-clock keys aside. Then the same with array task 2 cancelled
# mid-run and resubmitted (it resumes). Exit 77 (ctest: skipped) when the daemons
# cannot start here, with the reason.
# $1 = binpick executable, $2 = source dir. Exits non-zero on the first failure.
set -u
binpick="$1"
src="$2"
cluster_script="$src/scripts/slurm/local-cluster.sh"
submit="$src/scripts/slurm/binpick-slurm"
scenario="$src/scenarios/paper.json"
tmp="$(mktemp -d /tmp/binpick-slurm-test.XXXXXX)"
chmod 755 "$tmp"  # munged, as the munge user, reaches its socket in it
cleanup() {
  bash "$cluster_script" stop "$tmp/cluster" >/dev/null 2>&1
  rm -rf "$tmp"
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*" >&2
  for f in "$tmp"/run*/slurm/*.out "$tmp"/cluster/log/slurm*.log; do
    [ -f "$f" ] && { echo "--- $f" >&2; tail -n 15 "$f" >&2; }
  done
  exit 1
}
start_time=$SECONDS

# The cluster; a cluster that cannot start here is a skip, a broken script a failure.
bash "$cluster_script" start "$tmp/cluster" >"$tmp/start.out" 2>"$tmp/start.err"
rc=$?
if [ "$rc" -eq 3 ]; then
  echo "SKIP: the local Slurm cluster cannot start here: $(cat "$tmp/start.err")"
  exit 77
fi
[ "$rc" -eq 0 ] || fail "local-cluster.sh start: exit $rc: $(cat "$tmp/start.err")"
eval "$(cat "$tmp/start.out")"
[ "$SLURM_CONF" = "$tmp/cluster/slurm.conf" ] || fail "SLURM_CONF not exported: $(cat "$tmp/start.out")"
bash "$cluster_script" status "$tmp/cluster" | grep -q "slurmd: running" || fail "status: no slurmd"

# The single-machine reference, run while the cluster works on the first case.
"$binpick" trials --scenario "$scenario" --trials 12 --seed 1 --criteria paper,tolerance \
  --threads 2 --out "$tmp/single" >"$tmp/single.out" 2>"$tmp/single.err" &
single=$!

submit_run() {  # out_dir extra-options...: prints the array and merge job ids
  local out="$1"
  shift
  bash "$submit" submit --scenario "$scenario" --trials 12 --shards 4 --out "$out" \
    --criteria paper,tolerance --seed 1 --cpus-per-task 1 --time 00:10:00 \
    --binpick "$binpick" "$@" >"$out.ids" 2>"$out.err" || fail "submit: $(cat "$out.err")"
  grep -Eq '^array [0-9]+$' "$out.ids" && grep -Eq '^merge [0-9]+$' "$out.ids" ||
    fail "submit printed no job ids: $(cat "$out.ids")"
}
job_id() { awk -v k="$2" '$1 == k { print $2 }' "$1.ids"; }
# The state of a job (of every task of an array: one line each).
job_state() { scontrol show job "$1" 2>/dev/null | grep -o 'JobState=[A-Z_]*' | cut -d= -f2; }

# Waits (at most $2 s) until job $1 is COMPLETED; fails on any other end.
wait_completed() {
  local deadline=$((SECONDS + $2)) state
  while [ "$SECONDS" -lt "$deadline" ]; do
    state="$(job_state "$1" | sort -u | tr '\n' ' ')"
    case "$state" in
      "COMPLETED ") return 0 ;;
      *FAILED*|*CANCELLED*|*TIMEOUT*|*NODE_FAIL*|*OUT_OF_MEMORY*) fail "job $1 ended $state" ;;
    esac
    sleep 1
  done
  fail "job $1 not completed within $2 s (state $(job_state "$1" | tr '\n' ' '))"
}

# Merged files vs the single run: trials.jsonl and summary.json with the wall-clock keys
# removed (key order kept), summary.csv without their rows, run.json byte for byte.
same_as_single() {
  PYTHONPATH="$src/tests/support" /usr/bin/python3 - "$tmp/single" "$1" <<'PY'
import json, sys
from canonical import canon_file as canon
a, b = sys.argv[1], sys.argv[2]
for name in ("trials.jsonl", "summary.json", "summary.csv"):
    ca, cb = canon(a + "/" + name), canon(b + "/" + name)
    assert ca == cb, name + " differ"
    assert len(ca) > 10, name + " nearly empty"
assert open(a + "/run.json").read() == open(b + "/run.json").read(), "run.json differ"
lines = [json.loads(l) for l in open(b + "/trials.jsonl")]
assert [(l["index"], l["criterion"]) for l in lines] == \
    [(i, c) for i in range(12) for c in ("paper", "tolerance")], "not every trial"
PY
}

# Case 1: the array and its merge.
submit_run "$tmp/run1"
wait_completed "$(job_id "$tmp/run1" merge)" 600
grep -q "finished: all 12 trials done" "$tmp"/run1/slurm/merge-*.out ||
  fail "the merge job's status: $(cat "$tmp"/run1/slurm/merge-*.out)"
wait "$single" || fail "single-machine run: $(cat "$tmp/single.err")"
same_as_single "$tmp/run1/merged" || fail "case 1: the merged run differs from the single run"
echo "case 1: merged array equals the single run ($((SECONDS - start_time)) s)"

# Case 2: array task 2 cancelled once it has written a trial, then resubmitted.
submit_run "$tmp/run2"
array="$(job_id "$tmp/run2" array)"
merge="$(job_id "$tmp/run2" merge)"
deadline=$((SECONDS + 600))
until [ -s "$tmp/run2/shard-2/trials.jsonl" ]; do
  [ "$SECONDS" -lt "$deadline" ] || fail "array task 2 wrote no trial within 600 s"
  sleep 0.5
done
scancel "${array}_2" || fail "scancel ${array}_2"
for _ in $(seq 1 60); do
  [ "$(job_state "${array}_2")" = CANCELLED ] && break
  sleep 1
done
[ "$(job_state "${array}_2")" = CANCELLED ] || fail "task 2 not cancelled: $(job_state "${array}_2")"
# The first merge never runs: cancelled (--kill-on-invalid-dep) or pending on an
# unsatisfiable dependency.
case "$(job_state "$merge")" in
  CANCELLED|PENDING) ;;
  *) fail "the merge ran without task 2: $(job_state "$merge")" ;;
esac
[ ! -e "$tmp/run2/merged" ] || fail "a merge ran without shard 2"
"$binpick" status "$tmp"/run2/shard-* >"$tmp/status.out" 2>&1 || fail "status: $(cat "$tmp/status.out")"
grep -Eq "^2/4 +[0-2]/3 +[1-3]  unfinished " "$tmp/status.out" ||
  fail "status does not show shard 2 unfinished: $(cat "$tmp/status.out")"
grep -q "resubmit array indices .*2" "$tmp/status.out" || fail "no index 2 to resubmit: $(cat "$tmp/status.out")"
"$binpick" status --json "$tmp/run2/shard-2" >"$tmp/status-2.json" || fail "status --json"
mv "$tmp/run2.ids" "$tmp/run2.first.ids"
submit_run "$tmp/run2" --array 2 --after "$array"
wait_completed "$(job_id "$tmp/run2" merge)" 600
# The resubmitted task resumed: it ran only the trials the cancelled one had not finished.
/usr/bin/python3 - "$tmp/run2/shard-2/summary.json" "$tmp/status-2.json" <<'PY' ||
import json, sys
ran = json.load(open(sys.argv[1]))["timing"]["trials_run"]
before = json.load(open(sys.argv[2]))["shards"][0]["done"]
assert before >= 1 and ran == 3 - before, (before, ran)
PY
  fail "the resubmitted task did not resume shard 2"
same_as_single "$tmp/run2/merged" || fail "case 2: the merge after a resubmission differs"
"$binpick" status --json "$tmp"/run2/shard-* | /usr/bin/python3 -c '
import json, sys
s = json.load(sys.stdin)
assert s["finished"] and s["resubmit"] == [] and [r["done"] for r in s["shards"]] == [3] * 4, s
' || fail "status --json after the merge"
echo "case 2: cancelled, resubmitted task 2; merge equals the single run"

bash "$cluster_script" stop "$tmp/cluster" >/dev/null || fail "stop"
for name in munged slurmctld slurmd; do
  [ ! -e "$tmp/cluster/$name.started" ] || fail "$name still recorded after stop"
done
echo "slurm_cli_test: ok ($((SECONDS - start_time)) s)"
