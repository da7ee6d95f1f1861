#!/bin/sh
# MPI: `mpirun -np 3 selfright run` (rank 0 hands cells to ranks 1 and 2) writes one results folder
# whose tables and report equal a single-process run's; a bad folder still exits 2 without a hang.
set -eu
sr="$1"; cfg="$2"; work="$3"
rm -rf "$work"; mkdir -p "$work"; cd "$work"
# Root in CI containers: OpenMPI refuses root without both the flag and these variables.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
mpi="mpirun --allow-run-as-root --oversubscribe -np 3"
"$sr" run "$cfg" --out single --quiet --threads 1 > /dev/null
timeout 300 $mpi "$sr" run "$cfg" --out mpi --quiet > /dev/null
for f in results.csv agreement.json report.md energy_comparison.csv; do
  cmp "single/$f" "mpi/$f" || { echo "mpirun $f differs from the single run"; exit 1; }
done
diff -r single/figures mpi/figures
grep -q '"mpi_ranks": 3' mpi/manifest.json
set +e
timeout 120 $mpi "$sr" run "$cfg" --out mpi --quiet > /dev/null 2> err.txt
rc=$?
set -e
test $rc -eq 2 || { echo "mpirun into a finished folder exited $rc"; cat err.txt; exit 1; }
grep -q "already holds a finished run" err.txt
echo "mpirun -np 3 equals the single run"
