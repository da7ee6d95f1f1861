#!/bin/bash
# Submits N shard tasks and a merge that runs after all of them succeeded.
#   docs/cluster/submit.sh CONFIG RESULTS_DIR N
set -euo pipefail
config="$1"; results="$2"; n="$3"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
mkdir -p "$results"
jid=$(sbatch --parsable --array=0-$((n - 1)) "$here/shards.sbatch" "$config" "$results")
sbatch --dependency=afterok:"$jid" "$here/merge.sbatch" "$results"
echo "shards: job $jid (array 0-$((n - 1))); merge after it"
