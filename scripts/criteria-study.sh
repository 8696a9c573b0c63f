#!/usr/bin/env bash
# The criteria study of docs/criteria.md: which ranking criterion predicts physical success.
# On each scenario, every criterion's K best grasps are executed from the same settled piles
# (`trials --evaluate-all K`), `rank` scores the criteria offline, `fit-criterion` fits and
# cross-validates (by pile) the learned criterion, and the model fitted on one scenario is
# scored on the other (transfer). Prints the docs' table.
#
#   scripts/criteria-study.sh [BINPICK] [N] [OUT] [THREADS] [K]
#     BINPICK  the binpick executable (default build/eval/binpick)
#     N        piles per scenario (default 300); OUT output folder (default build/criteria-N)
#     THREADS  threads per run (default 2); K candidates per criterion (default 3)
#   SCENARIOS="paper crowded_40" chooses the scenarios, by name in SCENARIO_DIR (default
#   scenarios/).
# An interrupted study is resumed where it stopped. Runs may also be made elsewhere (shards
# on a cluster, merged with `binpick merge`) and left as OUT/NAME/: they are used as found.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
binpick="${1:-$here/build/eval/binpick}"
n="${2:-300}"
out="${3:-$here/build/criteria-$n}"
threads="${4:-2}"
k="${5:-3}"
scenario_dir="${SCENARIO_DIR:-$here/scenarios}"
criteria=paper,tolerance,centroid,inertia,epsilon,volume,robust_epsilon,antipodal,com_distance
mkdir -p "$out"
names=(${SCENARIOS:-paper crowded_40})
for name in "${names[@]}"; do
  run="$out/$name"
  if [ ! -f "$run/summary.json" ] || ! grep -q '"complete": true' "$run/summary.json"; then
    "$binpick" trials --scenario "$scenario_dir/$name.json" --trials "$n" --seed 1 \
      --threads "$threads" --evaluate-all "$k" --criteria "$criteria" --out "$run" --resume
  fi
  "$binpick" rank "$run" --criteria "$criteria" --json "$out/${name}_rank.json" \
    >"$out/${name}_rank.txt"
  "$binpick" fit-criterion "$run" --out "$out/${name}_model.json" --folds 5 \
    >"$out/${name}_fit.json"
done
# Transfer: each scenario's model ranks the other scenario's candidates.
if [ "${#names[@]}" -eq 2 ]; then
  for pair in "${names[0]} ${names[1]}" "${names[1]} ${names[0]}"; do
    set -- $pair
    "$binpick" rank "$out/$2" --criteria "learned:$out/$1_model.json" \
      --json "$out/$1_model_on_$2_rank.json" >/dev/null
  done
fi
/usr/bin/python3 "$here/scripts/criteria-table.py" "$out" "${names[@]}"
