#!/bin/sh
# Shards: `run --shard K/3` for K = 0, 1, 2 merged by `selfright merge` give tables, report and
# figures byte-identical to a single-machine run; merge refuses (exit 2, naming the shard folder
# and cells) a gap, a duplicate and a shard of another config, and writes nothing then.
set -eu
sr="$1"; cfg="$2"; work="$3"
rm -rf "$work"; mkdir -p "$work"; cd "$work"
"$sr" run "$cfg" --out full --quiet --threads 2 > /dev/null
for k in 0 1 2; do "$sr" run "$cfg" --shard "$k/3" --out "s$k" --quiet --threads 1 > /dev/null; done
# A shard holds only its cells (c % 3 == K) and no report.
test ! -f s1/report.md || { echo "a shard wrote a report"; exit 1; }
cells=$(tail -n +2 s1/results.csv | cut -d, -f1 | sort -un | tr '\n' ' ')
test "$cells" = "1 4 " || { echo "shard 1/3 holds cells $cells"; exit 1; }
"$sr" merge s2 s0 s1 --out merged > /dev/null
for f in results.csv agreement.json report.md energy_comparison.csv; do
  cmp "full/$f" "merged/$f" || { echo "merged $f differs from the single run"; exit 1; }
done
diff -r full/figures merged/figures || { echo "merged figures differ"; exit 1; }
grep -q '"merged_from"' merged/manifest.json

refuse() {  # refuse WHAT PATTERN ARGS...: merge must exit 2, print PATTERN, and write no folder
  what="$1"; pattern="$2"; shift 2
  set +e
  "$sr" merge "$@" --out "refused_$what" 2> "err_$what.txt"
  rc=$?
  set -e
  test $rc -eq 2 || { echo "merge with $what exited $rc"; exit 1; }
  grep -q "$pattern" "err_$what.txt" || { echo "merge with $what said:"; cat "err_$what.txt"; exit 1; }
  test ! -e "refused_$what" || { echo "merge with $what wrote a folder"; exit 1; }
}
refuse gap "cells missing from every shard.*: 2, 5 of 6" s0 s1
refuse duplicate "shard folder = s1: duplicates cells already in s1: 1, 4" s0 s1 s1 s2
sed 's/^name = .*/name = "other"/' "$cfg" > other.toml
"$sr" run other.toml --shard 2/3 --out other2 --quiet > /dev/null
refuse config "shard folder = other2: was run with another config" s0 s1 other2
refuse unfinished "shard folder = nowhere: holds no finished shard" s0 s1 nowhere
echo "shards merged equal the single run; gap, duplicate, config mismatch refused"
