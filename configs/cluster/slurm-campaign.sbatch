#!/usr/bin/env bash
# A finepoint campaign as a Slurm job array: each array task runs one shard.
#
#   job=$(sbatch --parsable --array=0-3 --cpus-per-task=4 --time=02:00:00 \
#         configs/cluster/slurm-campaign.sbatch CAMPAIGN.toml OUT)
#   sbatch --dependency=afterok:${job%%;*} configs/cluster/slurm-merge.sbatch OUT
#
# Task i of n runs `finepoint campaign CAMPAIGN.toml --shard i/n` (trial
# index mod n = i) into OUT/shard-i; the merge job (slurm-merge.sbatch, after
# every task succeeded) runs `finepoint campaign merge OUT/shard-* --out
# OUT/merged`.
#
# Variables (environment of sbatch, which passes it to the tasks):
#   FINEPOINT         the finepoint binary (default: `finepoint` on PATH).
#   FINEPOINT_ARGS    extra options for every shard, e.g. "--trials 1000"
#                     or "--set controller.horizon=30" (split on spaces).
#   FINEPOINT_SHARDS  the campaign's number of shards n. Not needed for the
#                     first submission of the whole array (0-(n-1): n is
#                     the array's task count, and it is recorded in
#                     OUT/finepoint-shards); a resubmission of some tasks
#                     (`sbatch --array=3 ...` after task 3 of 0-3 failed)
#                     reads n from that file, or from FINEPOINT_SHARDS —
#                     never from the resubmitted array, whose task count is 1.
#
# Each task runs `--jobs` = its --cpus-per-task (SLURM_CPUS_PER_TASK): ask
# for as many CPUs per task as trials should run at once on a node.
#
# Time limit (--time): a shard runs about trials/(n · jobs) trials one after
# the other. Measure one trial first — `finepoint campaign CAMPAIGN.toml
# --trial 0` prints its ticks per second — and give each task that trial
# time × trials/(n · jobs), with a margin (×1.5). A task that hits the limit
# is killed (SIGTERM: its finished trials are written, and campaign merge
# refuses the interrupted shard): resubmit that task alone.
#
# A failed task: `sbatch --array=i configs/cluster/slurm-campaign.sbatch
# CAMPAIGN.toml OUT` reruns shard i/n; then submit the merge job again with
# `--dependency=afterok:` the resubmitted job (the first merge job's
# dependency can no longer be met: scancel it).
#SBATCH --job-name=finepoint-campaign
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail

if [ "$#" -ne 2 ]; then
    echo "usage: sbatch --array=0-(n-1) $0 CAMPAIGN.toml OUT" >&2
    exit 2
fi
campaign=$1
out=$2
: "${SLURM_ARRAY_TASK_ID:?run this script as a job array: sbatch --array=0-3 ...}"
: "${SLURM_ARRAY_TASK_COUNT:?run this script as a job array: sbatch --array=0-3 ...}"
exe=${FINEPOINT:-finepoint}
jobs=${SLURM_CPUS_PER_TASK:-1}
mkdir -p "$out"

# The campaign's shard count: FINEPOINT_SHARDS, else what the first
# submission recorded, else the array itself when it is the whole 0-(n-1).
recorded=""
if [ -s "$out/finepoint-shards" ]; then
    recorded=$(cat "$out/finepoint-shards")
fi
whole_array=""
if [ "${SLURM_ARRAY_TASK_MIN:-0}" = 0 ] && [ "${SLURM_ARRAY_TASK_MAX:-}" = $((SLURM_ARRAY_TASK_COUNT - 1)) ]; then
    whole_array=$SLURM_ARRAY_TASK_COUNT
fi
shards=${FINEPOINT_SHARDS:-${recorded:-$whole_array}}
if [ -z "$shards" ]; then
    echo "task $SLURM_ARRAY_TASK_ID: this array ($SLURM_ARRAY_TASK_COUNT tasks, ${SLURM_ARRAY_TASK_MIN:-?}-${SLURM_ARRAY_TASK_MAX:-?}) is not a whole 0-(n-1) array and $out/finepoint-shards is missing: set FINEPOINT_SHARDS=n, the campaign's number of shards" >&2
    exit 2
fi
if [ -n "$recorded" ] && [ "$recorded" != "$shards" ]; then
    echo "task $SLURM_ARRAY_TASK_ID: $out/finepoint-shards says the campaign has $recorded shards, FINEPOINT_SHARDS says $shards: use another OUT, or remove that file" >&2
    exit 2
fi
if [ -z "$recorded" ]; then
    # Every task of the first submission writes the same number; rename is atomic.
    echo "$shards" > "$out/finepoint-shards.$SLURM_ARRAY_TASK_ID"
    mv "$out/finepoint-shards.$SLURM_ARRAY_TASK_ID" "$out/finepoint-shards"
fi

# shellcheck disable=SC2086 # FINEPOINT_ARGS is a list of options
exec "$exe" campaign "$campaign" ${FINEPOINT_ARGS:-} \
    --shard "$SLURM_ARRAY_TASK_ID/$shards" \
    --jobs "$jobs" \
    --out "$out/shard-$SLURM_ARRAY_TASK_ID"
