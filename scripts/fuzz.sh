#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (build-fuzz/, or $BINPICK_FUZZ_BUILD) and runs
# each for SECONDS seconds (default 30) on its corpus in fuzz/corpus/<name>/, adding new
# inputs to it. Prints the executions each ran.
#   scripts/fuzz.sh [SECONDS] [TARGET...]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-30}
shift || true
build=${BINPICK_FUZZ_BUILD:-$root/build-fuzz}
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DBINPICK_FUZZ=ON -DBINPICK_BUILD_TESTS=OFF -DBINPICK_BUILD_BENCH=OFF \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$build" -j "$(nproc)"
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  for f in "$root"/fuzz/*_fuzz.cc; do targets+=("$(basename "$f" .cc)"); done
fi
for t in "${targets[@]}"; do
  name=${t%_fuzz}
  mkdir -p "$root/fuzz/corpus/$name"
  echo "== $t: ${seconds}s"
  log="$build/$t.log"
  rc=0
  "$build/fuzz/$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=4096 \
    -print_final_stats=1 "$root/fuzz/corpus/$name" >"$log" 2>&1 || rc=$?
  grep -E 'stat::number_of_executed_units|stat::new_units_added|ERROR|SUMMARY' "$log" || true
  if [ "$rc" -ne 0 ]; then
    tail -40 "$log"
    echo "$t found a failure (log: $log)"
    exit 1
  fi
done
