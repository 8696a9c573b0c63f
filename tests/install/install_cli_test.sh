#!/usr/bin/env bash
# `cmake --install` into a temporary prefix, then, with no source tree in sight:
#   - the installed binpick runs `binpick trials --trials 2` from an empty folder, on the
#     scenario and models installed under PREFIX/share/binpick;
#   - examples/consumer (find_package(binpick), binpick::core) configures, builds and runs.
# $1 = build dir, $2 = source dir.
set -eu
build="$1"
src="$2"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
unset BINPICK_SOURCE_DIR BINPICK_MODELS_DIR

cmake --install "$build" --prefix "$tmp/prefix" >"$tmp/install.log" || { cat "$tmp/install.log"; fail "install"; }
p="$tmp/prefix"
for f in bin/binpick lib/libbinpick_core.a lib/libbinpick_io.a lib/libbinpick_sim.a lib/libbinpick_eval.a \
         include/binpick/core/planner/grasp.h include/binpick/sim/scene/scenario.h \
         lib/cmake/binpick/binpickConfig.cmake lib/cmake/binpick/binpickConfigVersion.cmake \
         share/binpick/scenarios/paper.json share/binpick/models/hex_nut.obj; do
  [ -e "$p/$f" ] || fail "not installed: $f"
done
[ -z "$(find "$p/include" -name '*.cc')" ] || fail "sources installed as headers"

# The installed executable finds its data beside itself, from any folder.
mkdir "$tmp/elsewhere"
(cd "$tmp/elsewhere" && "$p/bin/binpick" trials --trials 2 --seed 1 --threads 2 --out run >"$tmp/trials.log" 2>&1) ||
  { cat "$tmp/trials.log"; fail "installed binpick trials"; }
[ "$(wc -l <"$tmp/elsewhere/run/trials.jsonl")" -eq 2 ] || fail "expected 2 records"
/usr/bin/python3 - "$tmp/elsewhere/run/run.json" "$p/share/binpick/scenarios/paper.json" <<'PY' || fail "scenario not taken from the prefix"
import json, os, sys
run = json.load(open(sys.argv[1]))
assert os.path.realpath(run["scenario_file"]) == os.path.realpath(sys.argv[2]), run["scenario_file"]
PY

# A project of its own, against the prefix only.
cmake -S "$src/examples/consumer" -B "$tmp/consumer" -G Ninja -DCMAKE_PREFIX_PATH="$p" \
  -DCMAKE_BUILD_TYPE=Release >"$tmp/consumer.log" 2>&1 || { cat "$tmp/consumer.log"; fail "consumer configure"; }
cmake --build "$tmp/consumer" >>"$tmp/consumer.log" 2>&1 || { cat "$tmp/consumer.log"; fail "consumer build"; }
"$tmp/consumer/plan_grasps" >"$tmp/grasps.txt" || { cat "$tmp/grasps.txt"; fail "consumer run"; }
grep -q "stable grasps" "$tmp/grasps.txt" || fail "consumer printed: $(cat "$tmp/grasps.txt")"
# The same silhouette through the CLI gives the same number of grasps.
cat >"$tmp/l.json" <<'JSON'
{"contours": [{"points": [[0, 0], [0.12, 0], [0.12, 0.04], [0.04, 0.04], [0.04, 0.08], [0, 0.08]], "closed": true}]}
JSON
n_cli=$("$p/bin/binpick" grasps --silhouette "$tmp/l.json" | /usr/bin/python3 -c "import json,sys; print(len(json.load(sys.stdin)['grasps']))")
n_lib=$(head -1 "$tmp/grasps.txt" | cut -d' ' -f1)
[ "$n_cli" = "$n_lib" ] || fail "consumer found $n_lib grasps, the CLI $n_cli"
echo "install: prefix complete, installed trials ran, consumer found $n_lib grasps"
