#!/usr/bin/env bash
# Merge a finepoint campaign's Slurm array outputs (slurm-campaign.sbatch)
# once every task has succeeded:
#
#   job=$(sbatch --parsable --array=0-3 configs/cluster/slurm-campaign.sbatch CAMPAIGN.toml OUT)
#   sbatch --dependency=afterok:${job%%;*} configs/cluster/slurm-merge.sbatch OUT
#
# Runs `finepoint campaign merge OUT/shard-0 … OUT/shard-(n-1) --out
# OUT/merged`, n from OUT/finepoint-shards (what the array recorded), so a
# missing shard is reported by name. FINEPOINT: the binary (default
# `finepoint` on PATH). Exit 0: merged, every trial passed; 1: merged with
# failed trials; 2: a shard missing, interrupted or not of this campaign.
#SBATCH --job-name=finepoint-merge
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --output=slurm-merge-%j.out
set -euo pipefail

if [ "$#" -ne 1 ]; then
    echo "usage: sbatch --dependency=afterok:ARRAY_JOB $0 OUT" >&2
    exit 2
fi
out=$1
exe=${FINEPOINT:-finepoint}
if [ ! -s "$out/finepoint-shards" ]; then
    echo "$out/finepoint-shards is missing: is $out the OUT of slurm-campaign.sbatch?" >&2
    exit 2
fi
shards=$(cat "$out/finepoint-shards")
dirs=()
for ((i = 0; i < shards; i++)); do
    dirs+=("$out/shard-$i")
done
exec "$exe" campaign merge "${dirs[@]}" --out "$out/merged"
