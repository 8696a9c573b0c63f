#!/usr/bin/env bash
# Sets everything up on a fresh Debian 12 machine, builds, and runs the main job.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/scripts/setup.sh"
bash "$root/scripts/build.sh"
"$root/build/eval/binpick" grasps --silhouette "$root/examples/silhouettes/l_bracket.json" --top 5
