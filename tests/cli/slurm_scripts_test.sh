#!/bin/sh
# docs/cluster's Slurm scripts, run as Slurm would run them (the #SBATCH lines are comments to
# bash; the array variables are set by hand): three shard tasks, one of them killed and requeued,
# then the merge job. The merged folder equals a single run's.
set -eu
sr="$1"; cfg="$2"; work="$3"; docs="$4"
rm -rf "$work"; mkdir -p "$work"; cd "$work"
export SELFRIGHT="$sr" SLURM_ARRAY_TASK_COUNT=3 SLURM_CPUS_PER_TASK=1
"$sr" run "$cfg" --out single --quiet > /dev/null
# Task 1 is preempted part-way (killed once it appended a cell), then requeued.
SLURM_ARRAY_TASK_ID=1 bash "$docs/shards.sbatch" "$cfg" results > /dev/null &
pid=$!
i=0
while [ "$(cat results/shard_1/cells.partial.csv 2>/dev/null | wc -l)" -lt 1 ]; do
  i=$((i + 1)); [ $i -lt 600 ] || { echo "task 1 never appended"; kill -9 $pid; exit 1; }
  sleep 0.02
done
kill -9 $pid; wait $pid 2>/dev/null || true
for k in 0 1 2; do SLURM_ARRAY_TASK_ID=$k bash "$docs/shards.sbatch" "$cfg" results > /dev/null; done
bash "$docs/merge.sbatch" results > /dev/null
for f in results.csv agreement.json report.md energy_comparison.csv; do
  cmp "single/$f" "results/merged/$f" || { echo "Slurm-script $f differs from the single run"; exit 1; }
done
echo "Slurm scripts: 3 shards (one requeued) merged equal the single run"
