#!/usr/bin/env bash
# binpick sensor-precision end to end: JSON fields, the paper scenario, PLY export, errors.
set -euo pipefail
bin="$1" src="$2"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

"$bin" sensor-precision --grid 5 --ply "$tmp/points.ply" >"$tmp/out.json"
python3 - "$tmp/out.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
for key in ("sigma_z_mm", "sigma_xy_mm", "points", "expected", "by_height", "sensor_time_s"):
    assert key in d, key
assert d["points"] > 60, d["points"]
assert 0.2 < d["sigma_z_mm"] < 1.5, d["sigma_z_mm"]
assert 0.0 < d["sigma_xy_mm"] < d["sigma_z_mm"], d
assert abs(d["sigma_z_mm"] / d["expected"]["sigma_z_mm"] - 1) < 0.4, d
PY
head -c 200 "$tmp/points.ply" | grep -q "format binary_little_endian 1.0"
grep -aq "element vertex 75" "$tmp/points.ply"

# The paper scenario gives the same geometry.
"$bin" sensor-precision --grid 3 --scenario "$src/scenarios/paper.json" >"$tmp/paper.json"
grep -q '"sigma_z_mm"' "$tmp/paper.json"

# Same seed, same output; bad input exits 2 with one line naming file, path and value.
"$bin" sensor-precision --grid 3 --seed 9 >"$tmp/a.json"
"$bin" sensor-precision --grid 3 --seed 9 >"$tmp/b.json"
cmp -s "$tmp/a.json" "$tmp/b.json"
echo '{"sensor": {"spot_diameter": -1}}' >"$tmp/bad.json"
set +e
"$bin" sensor-precision --scenario "$tmp/bad.json" 2>"$tmp/err.txt"
rc=$?
set -e
[ "$rc" -eq 2 ]
grep -q "bad.json: sensor.spot_diameter" "$tmp/err.txt"
# The scenario is loaded as every command loads it: every section is validated.
bad_scenario() {  # bad_scenario JSON PATTERN
  echo "$1" >"$tmp/bad2.json"
  set +e
  "$bin" sensor-precision --grid 3 --scenario "$tmp/bad2.json" --ply "$tmp/bad.ply" \
    >"$tmp/out.txt" 2>"$tmp/err.txt"
  rc=$?
  set -e
  [ "$rc" -eq 2 ] || { echo "exit $rc for $1"; exit 1; }
  [ "$(grep -c '^binpick: error:' "$tmp/err.txt")" -eq 1 ] || { cat "$tmp/err.txt"; exit 1; }
  grep -q "binpick: error: .*$2" "$tmp/err.txt" || { cat "$tmp/err.txt"; exit 1; }
  [ ! -s "$tmp/out.txt" ] && [ ! -e "$tmp/bad.ply" ]
}
bad_scenario '{"sensor": {"spot_diameter": 0.0007}, "colour": 1}' "bad2.json: colour"
bad_scenario '{"workpieces": [{"model": "flange", "density": -1}]}' "bad2.json: workpieces\[0\].density"
bad_scenario '{"bin": {"inner_size": [0.75]}}' "bad2.json: bin.inner_size"
bad_scenario '{"bin": {"height": "tall"}}' "bad2.json: bin.height.*tall"
# The bin of the scenario sets the plates: a lower bin, a lower top plate.
echo '{"bin": {"inner_size": [0.5, 0.4], "height": 0.3}}' >"$tmp/small.json"
"$bin" sensor-precision --grid 3 --scenario "$tmp/small.json" >"$tmp/small_out.json"
python3 - "$tmp/small_out.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
assert [l["height_m"] for l in d["by_height"]] == [0.0, 0.15, 0.3], d["by_height"]
PY
set +e
"$bin" sensor-precision --grid 0 2>/dev/null
rc=$?
set -e
[ "$rc" -eq 2 ]
echo ok
