#!/usr/bin/env bash
# binpick scene: writes a standalone MJCF with its meshes, prints the pile as JSON, and
# rejects bad scenarios with one error line and exit status 2.
set -euo pipefail
binpick="$1"
source_dir="$2"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT

"$binpick" scene --scenario "$source_dir/scenarios/single_part.json" --seed 3 --out "$out/one.xml" >"$out/report.json"
grep -q '"status":"settled"' "$out/report.json"
grep -q '<mujoco model="binpick">' "$out/one.xml"
grep -q 'meshdir="one_meshes"' "$out/one.xml"
ls "$out/one_meshes/"*.stl >/dev/null

# Same seed, same scene file.
"$binpick" scene --scenario "$source_dir/scenarios/single_part.json" --seed 3 --out "$out/two.xml" >/dev/null
diff <(sed 's/one_meshes/X/' "$out/one.xml") <(sed 's/two_meshes/X/' "$out/two.xml")

# A bad value: exit 2, one line naming the file, the path and the value; nothing written.
printf '{"workpieces": [{"model": "flange", "density": -5}]}' >"$out/bad.json"
set +e
"$binpick" scene --scenario "$out/bad.json" --out "$out/bad.xml" 2>"$out/err.txt"
status=$?
set -e
[ "$status" -eq 2 ] || { echo "expected exit 2, got $status"; exit 1; }
grep -q 'bad.json: workpieces\[0\].density: .*-5' "$out/err.txt" || { cat "$out/err.txt"; exit 1; }
[ "$(wc -l <"$out/err.txt")" -eq 1 ]
[ ! -e "$out/bad.xml" ]
echo ok
