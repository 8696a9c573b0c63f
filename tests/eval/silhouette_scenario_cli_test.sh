#!/bin/bash
# End-to-end: `binpick silhouette --scenario` on a settled pile: the laser sensor, the
# score against the ground truth, the same silhouette as `binpick pick`, PLY and SVG
# output, and bad input (exit 2, one error line, no output file).
# $1 = binpick executable, $2 = source dir.
# binpick, tmp, fail, expect and json_get:
source "$(dirname "$0")/../support/cli_test_lib.sh" "$@"
SRC=$2

# One flange in the bin. With the paper's dz = 20 mm a flange lying flat (12 mm) is not
# told from the floor, so this scenario asks for dz = 8 mm (> 5 sigma of the difference
# of two readings at 0.7 mm), more random points (the flange covers 2% of the bin) and
# the marches that look for its bore past the outer contour (min_directions 8).
cat > "$tmp/flange.json" <<'JSON'
{"description": "one flange, dz below its thickness",
 "workpieces": [{"model": "flange", "count": 1}],
 "planner": {"silhouette": {"dz": 0.008, "num_random_points": 200, "min_directions": 8}}}
JSON

# 1. Seed 1: the flange's outline, scored against the truth. Thresholds from measured
#    runs (seeds 1-3: IoU 0.957-0.962, Hausdorff 3.1-3.7 mm, coverage 1.0).
"$binpick" silhouette --scenario "$tmp/flange.json" --seed 1 --ply "$tmp/p.ply" --ply-format ascii \
  --svg "$tmp/fig.svg" > "$tmp/s1.json" || fail "seed 1 run"
[ "$(json_get "$tmp/s1.json" "j['status']")" = ok ] || fail "status"
[ "$(json_get "$tmp/s1.json" "j['pile_status']")" = settled ] || fail "pile status"
[ "$(json_get "$tmp/s1.json" "j['truth']['topmost_model']")" = flange ] || fail "truth model"
[ "$(json_get "$tmp/s1.json" "j['truth']['origin_on_topmost']")" = True ] || fail "origin part"
[ "$(json_get "$tmp/s1.json" "j['score']['iou'] > 0.9")" = True ] || fail "IoU $(json_get "$tmp/s1.json" "j['score']")"
[ "$(json_get "$tmp/s1.json" "j['score']['hausdorff_mm'] < 6")" = True ] || fail "Hausdorff"
[ "$(json_get "$tmp/s1.json" "j['score']['coverage'] > 0.95")" = True ] || fail "coverage"
[ "$(json_get "$tmp/s1.json" "j['score'] == j['score_origin_part']")" = True ] || fail "one part, one score"
# Every request is a sensor point costing at least 1 ms.
[ "$(json_get "$tmp/s1.json" "j['points'] == j['measurements'] > 100")" = True ] || fail "points"
[ "$(json_get "$tmp/s1.json" "j['sensor_time_s'] >= 1e-3 * j['points']")" = True ] || fail "sensor time"
# PLY: one vertex per returned point.
n=$(json_get "$tmp/s1.json" "j['returns']")
grep -aq "^element vertex $n\$" "$tmp/p.ply" || fail "PLY vertex count (returns $n)"
grep -aq "^format ascii 1.0" "$tmp/p.ply" || fail "PLY format"
[ "$(grep -ac '^comment' "$tmp/p.ply")" -ge 3 ] || fail "PLY comments"
python3 -c "import xml.dom.minidom as m; d=m.parse('$tmp/fig.svg'); assert len(d.getElementsByTagName('circle')) > 100" \
  || fail "svg content"

# 2. Deterministic; the trial index picks another pile.
"$binpick" silhouette --scenario "$tmp/flange.json" --seed 1 > "$tmp/s1b.json" || fail "rerun"
python3 -c "import json; a=json.load(open('$tmp/s1.json')); b=json.load(open('$tmp/s1b.json')); a.pop('ply'); assert a == b" \
  || fail "not deterministic"
"$binpick" silhouette --scenario "$tmp/flange.json" --seed 1 --index 1 > "$tmp/i1.json" || fail "index 1"
[ "$(json_get "$tmp/i1.json" "j['index']")" = 1 ] || fail "index field"
cmp -s <(json_get "$tmp/s1b.json" "j['origin']") <(json_get "$tmp/i1.json" "j['origin']") \
  && fail "index has no effect"

# 3. The silhouette trial 0 of `binpick pick` sees: same origin, and pick's points are the
#    silhouette's plus its landing-zone checks.
"$binpick" pick --scenario "$tmp/flange.json" --seed 1 > "$tmp/pick.json" || fail "pick run"
python3 - "$tmp/s1.json" "$tmp/pick.json" <<'PY' || fail "pick saw another silhouette"
import json, sys
s, p = (json.load(open(f)) for f in sys.argv[1:])
if "origin" in p:
    assert p["origin"] == s["origin"], (p["origin"], s["origin"])
assert p["points"] >= s["points"], (p["points"], s["points"])
assert p["sensor_time_s"] >= s["sensor_time_s"]
assert p["pile_status"] == s["pile_status"]
PY

# 4. Pipes into `binpick grasps`.
"$binpick" grasps --silhouette "$tmp/s1.json" > "$tmp/g.json" || fail "grasps on the output"
[ "$(json_get "$tmp/g.json" "len(j['grasps']) > 0")" = True ] || fail "no grasps"

# 5. The paper's pile runs too (scores present; the topmost part need not be the one
#    followed: both scores are given).
"$binpick" silhouette --scenario "$SRC/scenarios/paper.json" --seed 2 > "$tmp/paper.json" \
  || fail "paper run"
[ "$(json_get "$tmp/paper.json" "j['score'] is not None and 0 <= j['score']['iou'] <= 1")" = True ] \
  || fail "paper score"
[ "$(json_get "$tmp/paper.json" "j['truth']['topmost_part'] >= 0")" = True ] || fail "paper truth"

# 6. Errors: exit 2, exactly one `binpick: error:` line naming the problem, no output.
expect_error() {  # expect_error PATTERN ARGS...
  local pattern=$1
  shift
  rm -f "$tmp/out.ply" "$tmp/out.svg"
  "$binpick" silhouette "$@" --ply "$tmp/out.ply" --svg "$tmp/out.svg" > "$tmp/out" 2> "$tmp/err"
  local rc=$?
  [ $rc -eq 2 ] || fail "exit $rc for $*"
  [ "$(grep -c '^binpick: error:' "$tmp/err")" -eq 1 ] || fail "error lines for $*: $(cat "$tmp/err")"
  grep -q "binpick: error: .*$pattern" "$tmp/err" || fail "message for $*: $(cat "$tmp/err")"
  [ ! -s "$tmp/out" ] || fail "output on error for $*"
  [ ! -e "$tmp/out.ply" ] && [ ! -e "$tmp/out.svg" ] || fail "file written on error for $*"
}
expect_error "missing.json" --scenario "$tmp/missing.json"
echo '{"sensor": {"spot_diameter": "wide"}}' > "$tmp/type.json"
expect_error "type.json: sensor.spot_diameter.*wide" --scenario "$tmp/type.json"
echo '{"workpieces": [{"model": "flange", "count": -3}]}' > "$tmp/neg.json"
expect_error "neg.json: workpieces\[0\].count.*-3" --scenario "$tmp/neg.json"
echo '{"sensor": {"spot_diameter": 0.0007}, "colour": 1}' > "$tmp/key.json"
expect_error "key.json: colour" --scenario "$tmp/key.json"
printf '{"workpieces": [{"model": "flan' > "$tmp/cut.json"
expect_error "cut.json" --scenario "$tmp/cut.json"
expect_error "--noise-mm" --scenario "$tmp/flange.json" --noise-mm 1
expect_error "--index" --scenario "$tmp/flange.json" --index -1
expect_error "--index" --heightmap "$SRC/examples/heightmaps/box.json" --index 2
expect_error "exactly one" --scenario "$tmp/flange.json" --heightmap "$SRC/examples/heightmaps/box.json"
expect_error "dz" --scenario "$tmp/flange.json" --set dz=0
expect_error "PLY format.*text" --scenario "$tmp/flange.json" --ply-format text
echo "silhouette --scenario CLI: all checks passed"
