#!/bin/sh
# docs/cluster's Slurm scripts, run as Slurm would run them (the #SBATCH lines are comments to
# bash; the array variables are set by hand): three shard tasks, one of them killed and requeued,
# then the merge job. The merged folder equals a single run's.
set -eu
sr="$1"; cfg="$2"; work="$3"; docs="$4"
rm -rf "$work"; mkdir -p "$work"; cd "$work"
export SELFRIGHT="$sr" SLURM_ARRAY_TASK_COUNT=3 SLURM_CPUS_PER_TASK=1
"$sr" run "$cfg" --out single --quiet > /dev/null
# Task 1 is preempted part-way (killed once its first trial is on disk), then requeued.
rc=0
SELFRIGHT_STOP_AFTER_TRIALS=1 SLURM_ARRAY_TASK_ID=1 bash "$docs/shards.sbatch" "$cfg" results > /dev/null 2>&1 || rc=$?
[ "$rc" -eq 137 ] || { echo "task 1 was to be killed after its first trial (exit $rc, not 137)"; exit 1; }
test -s results/shard_1/cells.partial.csv || { echo "task 1 left no rows to resume"; exit 1; }
for k in 0 1 2; do SLURM_ARRAY_TASK_ID=$k bash "$docs/shards.sbatch" "$cfg" results > /dev/null; done
bash "$docs/merge.sbatch" results > /dev/null
for f in results.csv agreement.json report.md energy_comparison.csv; do
  cmp "single/$f" "results/merged/$f" || { echo "Slurm-script $f differs from the single run"; exit 1; }
done
echo "Slurm scripts: 3 shards (one requeued) merged equal the single run"
