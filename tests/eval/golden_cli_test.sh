#!/usr/bin/env bash
# Golden results: the grasps of fixed silhouettes and the canonical records (wall-clock keys
# stripped) of fixed trials, pinned byte for byte in tests/data/golden/. A change that alters
# planning or physics results fails here and is then updated on purpose:
#   BINPICK_GOLDEN_UPDATE=1 bash tests/eval/golden_cli_test.sh BINPICK SOURCE_DIR
# $1 = binpick executable, $2 = source dir.
set -eu
binpick="$1"
src="$2"
golden="$src/tests/data/golden"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/got"
export BINPICK_SOURCE_DIR="$src"
py=/usr/bin/python3

# Canonical form of JSON text or JSON lines: keys sorted, wall-clock keys removed, the
# source folder written as SRC.
canonical() {  # in out
  "$py" "$src/tests/support/canonical.py" "$1" "$2" "$src"
}

# 1. Grasps of every example silhouette, frictionless and with friction 0.3.
for f in "$src"/examples/silhouettes/*.json; do
  name=$(basename "$f" .json)
  "$binpick" grasps --silhouette "$f" >"$tmp/raw"
  canonical "$tmp/raw" "$tmp/got/grasps_$name.json"
  "$binpick" grasps --silhouette "$f" --friction 0.3 --criterion tolerance >"$tmp/raw"
  canonical "$tmp/raw" "$tmp/got/grasps_${name}_mu03.json"
done

# 2. Trials: four paired criteria and the dense baseline on the paper's bin.
"$binpick" trials --scenario "$src/scenarios/paper.json" --trials 3 --seed 3 --threads 2 \
  --criteria paper,tolerance --planner dense-antipodal --out "$tmp/run" >/dev/null 2>&1
canonical "$tmp/run/trials.jsonl" "$tmp/got/trials_paper.jsonl"
canonical "$tmp/run/summary.json" "$tmp/got/summary_paper.json"
# 3. Every candidate's own outcome, and the offline ranking of them.
"$binpick" trials --scenario "$src/scenarios/paper.json" --trials 2 --seed 4 --threads 2 \
  --evaluate-all 3 --out "$tmp/eval" >/dev/null 2>&1
canonical "$tmp/eval/trials.jsonl" "$tmp/got/trials_evaluate_all.jsonl"
sed "s#$tmp#TMP#g" "$tmp/eval/rank.json" >"$tmp/rank.json"
canonical "$tmp/rank.json" "$tmp/got/rank_evaluate_all.json"
# 4. One pick on the crowded bin.
"$binpick" pick --scenario "$src/scenarios/crowded_40.json" --seed 2 --index 1 >"$tmp/raw" 2>/dev/null
canonical "$tmp/raw" "$tmp/got/pick_crowded.json"

if [ "${BINPICK_GOLDEN_UPDATE:-0}" = 1 ]; then
  rm -f "$golden"/*
  cp "$tmp"/got/* "$golden"/
  (cd "$golden" && sha256sum -- *.json *.jsonl >SHA256SUMS)
  echo "golden results updated in $golden"
  exit 0
fi
(cd "$tmp/got" && sha256sum -c --quiet "$golden/SHA256SUMS") || {
  for f in "$tmp"/got/*; do
    cmp -s "$f" "$golden/$(basename "$f")" || {
      echo "FAIL: $(basename "$f") differs from tests/data/golden:" >&2
      diff <(tr ',' '\n' <"$golden/$(basename "$f")") <(tr ',' '\n' <"$f") | head -20 >&2
    }
  done
  exit 1
}
[ "$(ls "$tmp/got" | wc -l)" -eq "$(wc -l <"$golden/SHA256SUMS")" ] || { echo "FAIL: file count" >&2; exit 1; }
echo "golden: $(wc -l <"$golden/SHA256SUMS") files identical"
