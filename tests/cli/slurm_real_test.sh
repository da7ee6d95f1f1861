#!/bin/bash
# docs/cluster's scripts under a real Slurm: a one-node cluster (munged, slurmctld, slurmd) in a
# scratch folder, docs/cluster/submit.sh's shard array and dependent merge, one shard task
# requeued while it runs (scontrol requeue: Slurm kills it and runs it again, and the script
# resumes it), then the merged folder checked byte for byte against a one-process run.
# Exits 77 (ctest: skipped) with a message where Slurm or munge is not installed or the test
# is not root (slurmd must be).
# Usage: slurm_real_test.sh SELFRIGHT CONFIG WORK DOCS_CLUSTER
set -euo pipefail
sr="$1"; cfg="$2"; work="$3"; docs="$4"
for tool in munged mungekey slurmctld slurmd sbatch squeue scontrol sinfo; do
  command -v "$tool" > /dev/null || { echo "skipped: $tool is not installed (Debian: slurm-wlm, munge)"; exit 77; }
done
[ "$(id -u)" -eq 0 ] || { echo "skipped: slurmd runs jobs as root here; run the test as root"; exit 77; }
rm -rf "$work"; mkdir -p "$work"/{state,spool,log,munge}; cd "$work"
work="$(pwd)"
host="$(hostname -s)"
port=$(( 20000 + $$ % 20000 ))
export SLURM_CONF="$work/slurm.conf" SELFRIGHT="$sr"
cleanup() {
  scontrol shutdown > /dev/null 2>&1 || true
  sleep 1
  for f in slurmd.pid slurmctld.pid munge/munged.pid; do
    [ -f "$f" ] && kill "$(cat "$f")" 2> /dev/null || true
  done
}
trap cleanup EXIT
chmod 700 munge
mungekey -c -k munge/munge.key -b 1024
munged -f --socket="$work/munge/sock" --key-file="$work/munge/munge.key" \
  --log-file="$work/log/munged.log" --pid-file="$work/munge/munged.pid" --seed-file="$work/munge/seed"
# The node claims 32 CPUs and 64 GiB (config_overrides) so the scripts' own #SBATCH requests
# (8 CPUs and 2 GiB per shard) fit as a site would have them; the work itself runs on what the
# machine has.
cat > slurm.conf <<CONF
ClusterName=selfright-test
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$work/munge/sock
CredType=cred/munge
SlurmctldPort=$port
SlurmdPort=$((port + 1))
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
SlurmdParameters=config_overrides
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
MpiDefault=none
ReturnToService=2
MinJobAge=600
NodeName=$host NodeAddr=127.0.0.1 CPUs=32 RealMemory=65536 State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
slurmctld
slurmd
wait_for() {  # wait_for SECONDS WHAT COMMAND...: until COMMAND succeeds
  local limit="$1" what="$2"; shift 2
  local i=0
  until "$@" > /dev/null 2>&1; do
    i=$((i + 1))
    [ $i -lt $((limit * 10)) ] || { echo "FAIL: $what (after $limit s)"; tail -5 log/slurmctld.log log/slurmd.log; exit 1; }
    sleep 0.1
  done
}
wait_for 60 "the node never became idle" sh -c 'sinfo -h -o %T | grep -q idle'

# The one-process run to compare against.
"$sr" run "$cfg" --out single --quiet > /dev/null

# The documented submission: three shard tasks, the merge after them.
submitted=$(bash "$docs/submit.sh" "$cfg" "$work/results" 3)
jid=$(echo "$submitted" | sed -n 's/^shards: job \([0-9]*\) .*/\1/p')
[ -n "$jid" ] || { echo "FAIL: submit.sh printed no job id: $submitted"; exit 1; }
# Requeue task 1 once it has appended a row: Slurm kills it and runs it again; run.json makes
# the script resume the folder.
wait_for 120 "task 1 never appended a row" test -s "$work/results/shard_1/cells.partial.csv"
# scontrol requeues a finished task too: the test is of a task killed while it runs, so it must
# still be running (its rows appended so far are what the resume keeps).
state=$(squeue -h -j "${jid}_1" -o %T)
[ "$state" = RUNNING ] || { echo "FAIL: task 1 is '$state', not RUNNING, when it is to be requeued"; exit 1; }
scontrol requeue "${jid}_1"
# A requeued job waits a while before it may start again (its begin time is moved on); let it
# start now, as a site's idle queue would.
wait_for 30 "task 1 did not return to the queue" sh -c "squeue -h -j ${jid}_1 -o %T | grep -q PENDING"
scontrol update JobId="${jid}_1" StartTime=now
# Everything done: the queue empties (the merge runs last).
wait_for 300 "the jobs did not finish" sh -c '[ -z "$(squeue -h)" ]'
restarts=$(scontrol show job "${jid}_1" | sed -n 's/.*Restarts=\([0-9]*\).*/\1/p')
[ "${restarts:-0}" -ge 1 ] || { echo "FAIL: task 1 was not requeued (Restarts=${restarts:-?})"; exit 1; }
for k in 0 1 2; do
  state=$(scontrol show job "${jid}_$k" | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p')
  [ "$state" = COMPLETED ] || { echo "FAIL: task $k ended $state"; cat selfright-shard-*_"$k".log; exit 1; }
done
test -f results/merged/manifest.json || { echo "FAIL: the merge wrote no manifest"; cat selfright-merge-*.log; exit 1; }
for f in results.csv agreement.json report.md energy_comparison.csv; do
  cmp "single/$f" "results/merged/$f" || { echo "FAIL: merged $f differs from the one-process run"; exit 1; }
done
echo "real Slurm: 3 shard tasks (task 1 requeued while running, Restarts=$restarts) and the merge equal the one-process run"
