#!/bin/bash
# The merge of a sharded run, submitted to start when the array has succeeded:
#
#   sbatch --dependency=afterok:<array job id> scripts/slurm/binpick-merge.sbatch OUT
#
# prints `binpick status` of OUT/shard-* (what is missing, if anything), then merges
# them into OUT/merged (trials.jsonl, summary.json, summary.csv, run.json). merge
# refuses, writing nothing, while a trial is missing. $BINPICK as in binpick-array.sbatch.
#SBATCH --job-name=binpick-merge
#SBATCH --cpus-per-task=1
#SBATCH --time=00:30:00
set -euo pipefail
if [ $# -ne 1 ]; then
  echo "binpick-merge.sbatch: usage: sbatch $0 OUT" >&2
  exit 2
fi
out="$1"
binpick="${BINPICK:-binpick}"
"$binpick" status "$out"/shard-*
exec "$binpick" merge "$out"/shard-* --out "$out/merged"
