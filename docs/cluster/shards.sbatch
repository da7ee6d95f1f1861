#!/bin/bash
# One shard of a selfright sweep per Slurm array task. Submit with docs/cluster/submit.sh, or:
#   sbatch --array=0-31 shards.sbatch CONFIG RESULTS_DIR
#SBATCH --job-name=selfright-shard
#SBATCH --cpus-per-task=8
#SBATCH --mem=2G
#SBATCH --time=04:00:00
#SBATCH --requeue
#SBATCH --output=selfright-shard-%A_%a.log
set -euo pipefail
config="$1"; results="$2"
selfright="${SELFRIGHT:-selfright}"
k="${SLURM_ARRAY_TASK_ID:?run under sbatch --array}"
n="${SLURM_ARRAY_TASK_COUNT:?run under sbatch --array}"
out="$results/shard_$k"
# A requeued or preempted task picks up where it stopped: finished cells are kept.
resume=()
if [ -f "$out/run.json" ]; then resume=(--resume); fi
exec "$selfright" run "$config" --shard "$k/$n" --out "$out" --threads "${SLURM_CPUS_PER_TASK:-1}" --quiet "${resume[@]}"
