#!/bin/sh
# Resume: a run killed part-way and resumed gives result files identical to an uninterrupted run;
# a resume with another config is refused with exit 2.
set -eu
sr="$1"; cfg="$2"; work="$3"
rm -rf "$work"; mkdir -p "$work"
"$sr" run "$cfg" --out "$work/full" --quiet --threads 2 > /dev/null
# Killed without warning once 4 trials' rows are on disk (SELFRIGHT_STOP_AFTER_TRIALS: the run
# kills itself with SIGKILL there); its worker processes die with it (PR_SET_PDEATHSIG), so the
# folder lock they share is free at once.
rc=0
SELFRIGHT_STOP_AFTER_TRIALS=4 "$sr" run "$cfg" --out "$work/cut" --quiet --threads 2 > /dev/null 2>&1 || rc=$?
[ "$rc" -eq 137 ] || { echo "the run was to be killed after 4 trials (exit $rc, not 137)"; exit 1; }
test ! -f "$work/cut/manifest.json" || { echo "killed run left a manifest"; exit 1; }
test ! -f "$work/cut/results.csv" || { echo "killed run left a results table"; exit 1; }
before=$(wc -l < "$work/cut/cells.partial.csv")
# A different config is refused.
sed 's/^name = .*/name = "other"/' "$cfg" > "$work/other.toml"
set +e
"$sr" run "$work/other.toml" --out "$work/cut" --resume --quiet 2> "$work/err.txt"
rc=$?
set -e
test $rc -eq 2 || { echo "resume with another config exited $rc"; exit 1; }
grep -q "another config" "$work/err.txt"
"$sr" run "$cfg" --out "$work/cut" --resume --quiet --threads 2 > /dev/null
for f in results.csv agreement.json report.md energy_comparison.csv; do
  cmp "$work/full/$f" "$work/cut/$f" || { echo "$f differs after resume"; exit 1; }
done
echo "resume: $before rows kept from the killed run; results identical"
