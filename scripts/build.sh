#!/usr/bin/env bash
# Configures and builds binpick into build/ (or build-asan/ with --sanitize).
# BINPICK_WARNINGS_AS_ERRORS=ON (the test script sets it) makes warnings errors.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
dir="$root/build" flags=()
if [ "${1:-}" = "--sanitize" ]; then
  # -O1 with line tables: what the sanitizers' documentation recommends, file:line in every
  # report, and a cold build of 12 minutes on 2 cores instead of 21 at -O2 -g.
  dir="$root/build-asan" flags=(-DBINPICK_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBINPICK_BUILD_BENCH=OFF
    "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG")
fi
flags+=(-DBINPICK_WARNINGS_AS_ERRORS="${BINPICK_WARNINGS_AS_ERRORS:-OFF}")
if command -v ccache >/dev/null; then flags+=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
cmake -S "$root" -B "$dir" -G Ninja "${flags[@]}" >/dev/null
cmake --build "$dir" -j "$(nproc)"
