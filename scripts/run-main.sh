#!/usr/bin/env bash
# Sets everything up on a fresh Debian 12 machine, builds, and runs the main job: a short
# Monte-Carlo run of complete picks on the default scenario (scenarios/paper.json), which
# prints the summary table and leaves its files in build/main-run/.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/scripts/setup.sh"
bash "$root/scripts/build.sh"
out="$root/build/main-run"
rm -rf "$out"
"$root/build/eval/binpick" trials --scenario "$root/scenarios/paper.json" --trials 6 --seed 1 \
  --threads 2 --out "$out"
