#!/bin/bash
# One shard of a `binpick trials` run, as one task of a Slurm job array: array task I of
# K runs the trials with index % K == I into OUT/shard-I, resuming whatever an earlier
# attempt of the same task left there (a requeue after preemption, a resubmission).
#
#   sbatch --array=0-$((K - 1)) --cpus-per-task=C --time=T \
#     scripts/slurm/binpick-array.sbatch K OUT [binpick trials options: --scenario F ...]
#
# $BINPICK names the binpick executable (default: binpick on PATH). Slurm runs a copy of
# this file, so it finds nothing relative to itself; relative paths are relative to the
# folder sbatch was called from. scripts/slurm/binpick-slurm submits it and the merge.
#SBATCH --job-name=binpick-trials
#SBATCH --cpus-per-task=1
#SBATCH --requeue
#SBATCH --open-mode=append
set -euo pipefail
if [ $# -lt 2 ] || [ -z "${SLURM_ARRAY_TASK_ID:-}" ]; then
  echo "binpick-array.sbatch: submit as a job array: sbatch --array=0-\$((K-1)) $0 K OUT [options]" >&2
  exit 2
fi
shards="$1"
out="$2"
shift 2
echo "binpick-array: task $SLURM_ARRAY_TASK_ID/$shards of job ${SLURM_ARRAY_JOB_ID:-?}" \
  "on $(hostname), restart ${SLURM_RESTART_COUNT:-0}"
# SIGTERM (scancel, preemption, the time limit) ends the running trials and writes valid
# files (exit 143); the next attempt's --resume goes on from there.
exec "${BINPICK:-binpick}" trials "$@" \
  --shard "$SLURM_ARRAY_TASK_ID/$shards" --resume --threads "${SLURM_CPUS_PER_TASK:-1}" \
  --out "$out/shard-$SLURM_ARRAY_TASK_ID"
