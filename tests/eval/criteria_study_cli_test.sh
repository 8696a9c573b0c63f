#!/bin/bash
# scripts/criteria-study.sh end to end on two tiny scenarios: the --evaluate-all runs, the
# rankings, the learned criterion's fit and its transfer between the scenarios, and the
# printed tables (one row per criterion, the learned rows, figures equal to rank.json's).
# $1 = binpick executable, $2 = source dir.
source "$(dirname "$0")/../support/cli_test_lib.sh" "$@"
mkdir -p "$tmp/scenarios"
cp "$2/tests/data/trials_tiny_slippery.json" "$tmp/scenarios/a.json"
sed 's/"seed": 11/"seed": 12/' "$2/tests/data/trials_tiny_slippery.json" >"$tmp/scenarios/b.json"
SCENARIO_DIR="$tmp/scenarios" SCENARIOS="a b" bash "$2/scripts/criteria-study.sh" "$binpick" 6 \
  "$tmp/out" 1 2 >"$tmp/table.md" 2>"$tmp/err" || fail "study: $(tail -5 "$tmp/err")"
for f in a_rank.json b_rank.json a_fit.json b_model.json a_model_on_b_rank.json \
  b_model_on_a_rank.json; do
  [ -s "$tmp/out/$f" ] || fail "no $f"
done
/usr/bin/python3 - "$tmp" <<'PY' || fail "tables wrong: $(cat "$tmp/table.md")"
import json, sys
tmp = sys.argv[1]
lines = open(f"{tmp}/table.md").read().splitlines()
for name in ("a", "b"):
    rank = json.load(open(f"{tmp}/out/{name}_rank.json"))
    head = [i for i, l in enumerate(lines) if l.startswith(f"### `scenarios/{name}.json`")]
    assert len(head) == 1, name
    rows = {}
    for l in lines[head[0] + 3:]:
        if not l.startswith("|"):
            break
        cells = [c.strip() for c in l.strip("|").split("|")]
        rows[cells[0]] = cells
    assert set(rank["criteria"]) <= set(rows), (rows.keys(), rank["criteria"].keys())
    for crit, e in rank["criteria"].items():
        want = "%.1f%%" % (100 * e["first_choice"]["success_rate"])
        assert rows[crit][1] == want, (crit, rows[crit], want)
    assert "learned (5-fold CV by pile)" in rows
    other = "b" if name == "a" else "a"
    assert f"learned on {other} (transfer)" in rows, rows.keys()
PY
echo "criteria study: runs, rankings, fits, transfer and tables ok"
