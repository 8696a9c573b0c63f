#!/usr/bin/env bash
# Configures and builds binpick into build/ (or build-asan/ with --sanitize).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
dir="$root/build" flags=()
if [ "${1:-}" = "--sanitize" ]; then
  dir="$root/build-asan" flags=(-DBINPICK_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBINPICK_BUILD_BENCH=OFF)
fi
cmake -S "$root" -B "$dir" -G Ninja "${flags[@]}" >/dev/null
cmake --build "$dir" -j "$(nproc)"
