#!/usr/bin/env bash
# The comparison of issue #10: the paper's sparse method against the dense baseline, in ONE
# paired run (both pick from the same settled pile of every trial, with the same gripper,
# outcomes and statistics), and the figures of the README's table.
#
#   scripts/compare-dense.sh [BINPICK] [N] [SEED] [OUT]
#     BINPICK  the binpick executable (default build/eval/binpick)
#     N        trials (default 40); SEED master seed (default 1)
#     OUT      output folder (default build/compare-dense-N-SEED; an existing run there is
#              resumed, so an interrupted comparison can be finished)
#
# Prints, per method: success rate with its Wilson 95% interval, points sensed and sensor
# time per pick, planning time per pick (wall clock), the outcome counts, and the paired
# difference with McNemar's exact p-value.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
binpick="${1:-$here/build/eval/binpick}"
n="${2:-40}"
seed="${3:-1}"
out="${4:-$here/build/compare-dense-$n-$seed}"
export BINPICK_SOURCE_DIR="${BINPICK_SOURCE_DIR:-$here}"
"$binpick" trials --scenario "${SCENARIO:-$here/scenarios/paper.json}" --criteria paper \
  --planner dense-antipodal --trials "$n" --seed "$seed" --threads 2 --out "$out" --resume
python3 - "$out" <<'PY'
import json, sys
out = sys.argv[1]
summary = json.load(open(out + "/summary.json"))
records = [json.loads(line) for line in open(out + "/trials.jsonl") if line.strip()]
def mean(values):
    values = [v for v in values if isinstance(v, (int, float))]
    return sum(values) / len(values) if values else float("nan")
print()
print("%-16s %8s %18s %12s %12s %12s  %s" % ("method", "success", "Wilson 95%", "points/pick",
      "sensing s", "planning s", "outcomes"))
for name, c in summary["criteria"].items():
    mine = [r for r in records if r.get("criterion") == name]
    w = c.get("wilson95") or [float("nan"), float("nan")]
    outcomes = ", ".join("%s %d" % (k, v) for k, v in c["outcomes"].items() if v)
    print("%-16s %7.1f%% %8.1f-%5.1f%% %12.0f %12.3f %12.3f  %s" % (
        name, 100 * (c.get("success_rate") or 0), 100 * w[0], 100 * w[1],
        mean([r.get("points") for r in mine]), mean([r.get("sensing_time_s") for r in mine]),
        mean([r.get("planning_time_s") for r in mine]), outcomes))
for c in summary.get("comparisons", []):
    print("paired: %s - %s = %s points of success rate, McNemar exact p = %s" % (
        c.get("a"), c.get("b"),
        "%.1f" % (100 * c["difference"]) if isinstance(c.get("difference"), (int, float)) else "n/a",
        c.get("mcnemar_exact_p")))
PY
