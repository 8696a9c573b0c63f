#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (build-fuzz/, or $BINPICK_FUZZ_BUILD; ASan + UBSan,
# or UBSan only with BINPICK_FUZZ_ASAN=OFF) and runs each in turn, on one core under
# `nice -n 19` (or $BINPICK_FUZZ_NICE), for SECONDS seconds (default 30) or, with
# BINPICK_FUZZ_RUNS=N, for N executions. A run starts from the committed corpus
# fuzz/corpus/<name>/ and works in $build/fuzz-work/<name>/; at the end only the inputs that
# add coverage are merged back into fuzz/corpus/<name>/ (libFuzzer -merge=1 -use_counters=0:
# new edges, not new hit counts), so the corpus stays small. Prints the executions,
# executions per second and new inputs of each run; stops at the first finding (crash, hang,
# sanitizer report; the input is left as $build/fuzz-work/<kind>-<sha1>).
#   scripts/fuzz.sh [SECONDS] [TARGET...]      e.g. scripts/fuzz.sh 600 mesh_fuzz
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-30}
shift || true
build=${BINPICK_FUZZ_BUILD:-$root/build-fuzz}
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  for f in "$root"/fuzz/*_fuzz.cc; do targets+=("$(basename "$f" .cc)"); done
fi
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DBINPICK_FUZZ=ON -DBINPICK_FUZZ_ASAN="${BINPICK_FUZZ_ASAN:-ON}" -DBINPICK_BUILD_TESTS=OFF \
  -DBINPICK_BUILD_BENCH=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$build" -j 2 --target "${targets[@]}"
export BINPICK_SOURCE_DIR="$root"
export LSAN_OPTIONS="suppressions=$root/fuzz/lsan.supp${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
# Shallower allocation stacks and no fill of new blocks: faster, same errors caught.
export ASAN_OPTIONS="${ASAN_OPTIONS:-malloc_context_size=5:max_malloc_fill_size=0}"
nice=${BINPICK_FUZZ_NICE:-19}
limit=(-max_total_time="$seconds")
[ -z "${BINPICK_FUZZ_RUNS:-}" ] || limit=(-runs="$BINPICK_FUZZ_RUNS")
for t in "${targets[@]}"; do
  name=${t%_fuzz}
  corpus="$root/fuzz/corpus/$name"
  work="$build/fuzz-work/$name"
  mkdir -p "$corpus" "$work"
  extra=()
  [ "$t" != breakpoint_fuzz ] || extra=(-max_len=300)  # 2 + 2..17 x 2..17 nodes + 7 bytes
  echo "== $t: ${limit[*]}"
  log="$build/$t.log"
  rc=0
  nice -n "$nice" "$build/fuzz/$t" "${limit[@]}" -timeout=10 -rss_limit_mb=4096 -print_final_stats=1 \
    -artifact_prefix="$build/fuzz-work/" "${extra[@]}" "$work" "$corpus" >"$log" 2>&1 || rc=$?
  grep -E 'stat::number_of_executed_units|stat::average_exec_per_sec|stat::new_units_added|ERROR|SUMMARY' \
    "$log" || true
  if [ "$rc" -ne 0 ]; then
    tail -40 "$log"
    echo "$t found a failure (log: $log)"
    exit 1
  fi
  before=$(find "$corpus" -type f | wc -l)
  nice -n "$nice" "$build/fuzz/$t" -merge=1 -use_counters=0 "${extra[@]}" "$corpus" "$work" >"$build/$t.merge.log" 2>&1
  echo "corpus fuzz/corpus/$name: $before -> $(find "$corpus" -type f | wc -l) inputs"
done
