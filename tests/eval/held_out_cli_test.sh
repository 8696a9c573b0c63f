#!/usr/bin/env bash
# The held-out shapes (bench/results/held_out/): make_shapes.py writes exactly the meshes
# kept beside the two scenarios, and each scenario loads, settles and runs a whole pick.
set -euo pipefail
binpick="$1"
source_dir="$2"
held="$source_dir/bench/results/held_out"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT

python3 "$held/make_shapes.py" "$out"
count=0
for obj in "$held"/*.obj; do
  cmp "$obj" "$out/$(basename "$obj")"
  count=$((count + 1))
done
[ "$count" -eq 10 ] || { echo "expected 10 held-out meshes, found $count"; exit 1; }

for set in a b; do
  "$binpick" pick --scenario "$held/held_out_$set.json" --seed 1 --index 0 >"$out/$set.json"
  python3 - "$out/$set.json" <<'PY'
import json, sys
record = json.load(open(sys.argv[1]))
assert record["outcome"] in {"success", "no_grasp", "wrong_part", "double_pick", "dropped_lift", "dropped_transport", "missed", "physics_failure", "no_workpiece", "approach_collision"}, record["outcome"]
assert record["points"] > 0, record
assert record["pile_status"] == "settled", record["pile_status"]
assert record["target_model"] in {
    "star", "bolt", "block", "z_bracket", "triangle",
    "thin_plate", "thin_washer", "long_rod", "big_ring", "hat"}, record["target_model"]
PY
done
echo ok
