#!/bin/bash
# End-to-end for the learned criterion: an --evaluate-all run, `binpick fit-criterion` on
# it (model file, cross-validation by pile), the model used as `--criteria
# learned:MODEL` by `trials` and by `rank` on the same run, and bad inputs (a run without
# evaluation, a broken model file) refused with one error line, exit 2 and no model.
# $1 = binpick executable, $2 = source dir.
source "$(dirname "$0")/../support/cli_test_lib.sh" "$@"
SC="$2/tests/data/trials_tiny_slippery.json"

# The slippery pads make some candidates fail: both outcomes in every fold's training set.
"$binpick" trials --scenario "$SC" --trials 6 --seed 1 --threads 1 --evaluate-all 2 \
  --criteria paper,epsilon,com_distance --out "$tmp/ea" >/dev/null 2>"$tmp/err" ||
  fail "evaluate-all run: $(cat "$tmp/err")"
"$binpick" fit-criterion "$tmp/ea" --out "$tmp/model.json" --folds 3 >"$tmp/cv.json" \
  2>"$tmp/err" || fail "fit-criterion: $(cat "$tmp/err")"

/usr/bin/python3 - "$tmp" <<'PY' || fail "model or cross-validation wrong"
import json, math, sys
tmp = sys.argv[1]
model = json.load(open(f"{tmp}/model.json"))
cv = json.load(open(f"{tmp}/cv.json"))["cross_validation"]
assert model["model"] == "logistic", model["model"]
n = len(model["features"])
assert n > 5 and all(len(model[k]) == n for k in ("mean", "scale", "weights")), model
assert all(math.isfinite(v) for k in ("mean", "scale", "weights") for v in model[k])
assert model["cross_validation"] == cv, "printed and stored cross-validation differ"
# Samples: the executed, admissible candidates, each labelled by its own outcome.
samples = positives = 0
piles = set()
for line in open(f"{tmp}/ea/trials.jsonl"):
    r = json.loads(line)
    for c in r["details"].get("evaluate_all", {}).get("candidates", []):
        if c["admissible"] and c["outcome"] != "not_executed":
            samples += 1
            positives += c["outcome"] == "success"
            piles.add(r["index"])
assert model["training"]["samples"] == samples, (model["training"], samples)
# Piles with a candidate executed (at least 5 of the 6: a pile may have no admissible grasp).
assert cv["samples"] == samples and cv["piles"] == len(piles) >= 5, (cv, samples, piles)
assert cv["folds"] == 3 and cv["first_choice"]["piles"] == len(piles), cv
assert abs(cv["base_rate"] - positives / samples) < 1e-12, (cv["base_rate"], positives)
assert 0 <= cv["first_choice"]["successes"] <= len(piles) and 0 <= cv["accuracy"] <= 1, cv
PY

# The model as a criterion: paired with paper on new piles, and offline on the same run.
"$binpick" trials --scenario "$SC" --trials 2 --seed 5 --threads 1 \
  --criteria "paper,learned:$tmp/model.json" --out "$tmp/use" >/dev/null 2>"$tmp/err" ||
  fail "trials with learned: $(cat "$tmp/err")"
grep -q "\"criterion\":\"learned:$tmp/model.json\"" "$tmp/use/trials.jsonl" ||
  fail "no learned records in trials.jsonl"
"$binpick" rank "$tmp/ea" --criteria "paper,learned:$tmp/model.json" --json "$tmp/rank.json" \
  >/dev/null 2>"$tmp/err" || fail "rank with learned: $(cat "$tmp/err")"
/usr/bin/python3 - "$tmp/rank.json" <<'PY' || fail "rank.json lacks the learned criterion"
import json, sys
text = json.dumps(json.load(open(sys.argv[1])))
assert "learned:" in text, text[:300]
PY

# Bad inputs: a run made without --evaluate-all, and a model file that is not a model.
"$binpick" trials --scenario "$SC" --trials 1 --seed 5 --threads 1 --out "$tmp/plain" \
  >/dev/null 2>&1 || fail "plain run"
expect 2 "no candidate evaluation" -- "$binpick" fit-criterion "$tmp/plain" --out "$tmp/m2.json"
[ ! -e "$tmp/m2.json" ] || fail "a model was written from a run without evaluation"
echo '{"model": "logistic", "features": ["x"]}' >"$tmp/broken.json"
expect 2 "broken.json" -- "$binpick" trials --scenario "$SC" --trials 1 --out "$tmp/b" \
  --criteria "learned:$tmp/broken.json"
[ "$(wc -l <"$tmp/err")" -eq 1 ] || fail "more than one error line: $(cat "$tmp/err")"
[ ! -e "$tmp/b/trials.jsonl" ] || fail "trials.jsonl written with a broken model"
echo "fit-criterion: model, cross-validation, use and errors ok"
