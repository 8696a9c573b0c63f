#!/bin/bash
# End-to-end: `binpick silhouette` on the example height maps.
# $1 = binpick executable, $2 = source dir.
# binpick, tmp, fail, expect and json_get:
source "$(dirname "$0")/../support/cli_test_lib.sh" "$@"
SRC=$2
EX=$SRC/examples/heightmaps

# 1. A box: ok, one closed contour, a few hundred measurements, the four keys only.
"$binpick" silhouette --heightmap "$EX/box.json" --seed 4 > "$tmp/box.json" || fail "box run"
[ "$(json_get "$tmp/box.json" "j['status']")" = ok ] || fail "box status"
[ "$(json_get "$tmp/box.json" "len(j['contours'])")" = 1 ] || fail "box contour count"
[ "$(json_get "$tmp/box.json" "j['contours'][0]['closed']")" = True ] || fail "box closed"
n=$(json_get "$tmp/box.json" "j['measurements']")
[ "$n" -gt 50 ] && [ "$n" -le 400 ] || fail "box measurements $n"
[ "$(json_get "$tmp/box.json" "sorted(j.keys())")" = "['contours', 'measurements', 'origin', 'status']" ] \
  || fail "box keys"
[ "$(json_get "$tmp/box.json" "abs(j['origin'][2] - 0.04) < 1e-9")" = True ] || fail "origin on the box"
# Counter-clockwise outer contour (the part on the left).
[ "$(json_get "$tmp/box.json" "(lambda p: sum(p[i][0]*p[(i+1)%len(p)][1]-p[(i+1)%len(p)][0]*p[i][1] for i in range(len(p))) > 0)(j['contours'][0]['points'])")" = True ] \
  || fail "box orientation"

# 2. Deterministic: same seed, same bytes; another seed, another run.
"$binpick" silhouette --heightmap "$EX/box.json" --seed 4 > "$tmp/box2.json" || fail "box rerun"
cmp -s "$tmp/box.json" "$tmp/box2.json" || fail "not deterministic"
"$binpick" silhouette --heightmap "$EX/box.json" --seed 5 > "$tmp/box3.json" || fail "seed 5"
cmp -s "$tmp/box.json" "$tmp/box3.json" && fail "seed has no effect"

# 3. Pipes into `binpick grasps`.
"$binpick" silhouette --heightmap "$EX/box.json" --seed 4 --noise-mm 3 \
  | "$binpick" grasps --silhouette /dev/stdin > "$tmp/grasps.json" || fail "pipe to grasps"
[ "$(json_get "$tmp/grasps.json" "len(j['grasps']) > 0")" = True ] || fail "no grasps"

# 4. The ring: outer and hole when the marches look past the outer contour; the paper's
#    rule (the default) ends at the first closed contour round the origin, for fewer points.
"$binpick" silhouette --heightmap "$EX/ring.json" --seed 2 --set min_directions=8 > "$tmp/ring.json" \
  || fail "ring run"
[ "$(json_get "$tmp/ring.json" "len(j['contours'])")" = 2 ] || fail "ring has no hole"
"$binpick" silhouette --heightmap "$EX/ring.json" --seed 2 > "$tmp/ring1.json" || fail "ring paper rule"
[ "$(json_get "$tmp/ring1.json" "j['status']")" = ok ] || fail "ring paper rule status"
[ "$(json_get "$tmp/ring1.json" "j['measurements'] < $(json_get "$tmp/ring.json" "j['measurements']")")" = True ] \
  || fail "the paper's rule took no fewer points"

# 5. Empty floor: no workpiece is a result (exit 0), with a note on stderr.
"$binpick" silhouette --heightmap "$EX/empty.json" > "$tmp/empty.json" 2> "$tmp/empty.err" \
  || fail "empty run"
[ "$(json_get "$tmp/empty.json" "j['status']")" = no_workpiece ] || fail "empty status"
[ "$(json_get "$tmp/empty.json" "j['contours']")" = "[]" ] || fail "empty contours"
grep -q "no workpiece" "$tmp/empty.err" || fail "empty note"

# 6. The PNG depth image of the same box gives the same answer.
"$binpick" silhouette --depth-png "$EX/box_depth.png" --depth-scale 0.0001 --cell 0.0025 \
  --origin -0.125,-0.125 --sensor-height 1 --seed 4 > "$tmp/png.json" || fail "png run"
# (the origin's z differs in the last bits: 1 - 9600 * 0.0001 is not exactly 0.04)
[ "$(python3 -c "import json; a=json.load(open('$tmp/box.json')); b=json.load(open('$tmp/png.json')); print(a['contours'] == b['contours'] and a['measurements'] == b['measurements'] and abs(a['origin'][2] - b['origin'][2]) < 1e-9)")" = True ] \
  || fail "png differs from json"

# 7. SVG: well-formed, with the measured points and the silhouette.
"$binpick" silhouette --heightmap "$EX/overlap.json" --seed 1 --svg "$tmp/fig.svg" > /dev/null \
  || fail "svg run"
python3 -c "import xml.dom.minidom as m; d=m.parse('$tmp/fig.svg'); assert len(d.getElementsByTagName('circle')) > 50" \
  || fail "svg content"

# 8. Parameters by name.
"$binpick" silhouette --heightmap "$EX/box.json" --seed 4 --set follow_step=0.03 > "$tmp/s.json" \
  || fail "--set"
n3=$(json_get "$tmp/s.json" "j['measurements']")
[ "$n3" -lt "$n" ] || fail "a longer follow step should use fewer measurements ($n3 vs $n)"

# 9. Errors: exit 2, one line naming the problem; no SVG left behind.
expect_error() {  # expect_error PATTERN ARGS...
  local pattern=$1
  shift
  "$binpick" silhouette "$@" > "$tmp/out" 2> "$tmp/err"
  local rc=$?
  [ $rc -eq 2 ] || fail "exit $rc for $*"
  grep -q "binpick: error: .*$pattern" "$tmp/err" || fail "message for $*: $(cat "$tmp/err")"
  [ ! -s "$tmp/out" ] || fail "output on error for $*"
}
expect_error "missing.json" --heightmap "$tmp/missing.json"
echo '{"cell": 0.01, "origin": [0, 0], "cols": 2, "rows": 1, "z": [0, "x"]}' > "$tmp/bad.json"
expect_error "bad.json: z\[1\]" --heightmap "$tmp/bad.json" --svg "$tmp/bad.svg"
[ ! -e "$tmp/bad.svg" ] || fail "svg written on error"
expect_error "dz" --heightmap "$EX/box.json" --set dz=-1
expect_error "unknown parameter 'colour'" --heightmap "$EX/box.json" --set colour=1
expect_error "exactly one" --heightmap "$EX/box.json" --depth-png "$EX/box_depth.png"
expect_error "exactly one"
expect_error "--noise-mm" --heightmap "$EX/box.json" --noise-mm -3
expect_error "--seed" --heightmap "$EX/box.json" --seed x
expect_error "--depth-scale" --depth-png "$EX/box_depth.png" --cell 0.0025 --sensor-height 1
echo "silhouette CLI: all checks passed"
