#!/bin/bash
# Joins the shards once every array task has finished (submitted with --dependency=afterok).
#SBATCH --job-name=selfright-merge
#SBATCH --cpus-per-task=1
#SBATCH --mem=2G
#SBATCH --time=00:30:00
#SBATCH --output=selfright-merge-%j.log
set -euo pipefail
results="$1"
selfright="${SELFRIGHT:-selfright}"
# merge checks that the folders hold every cell exactly once, from one config; the glob order
# does not matter.
exec "$selfright" merge "$results"/shard_* --out "$results/merged"
