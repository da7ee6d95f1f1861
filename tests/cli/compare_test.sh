#!/bin/sh
# `selfright compare` on any two folders: a folder against itself gives offset 0 on every row
# for every attempt (the boundaries are the run's own report's: the margin's zero contour for
# the Eq. 22 prediction); two folders with different phases and wing grids compare on the
# maps and cells they share and say which; --phase filters; a bad value is refused with the
# allowed ones and nothing is printed before the error.
set -eu
sr="$1"; work="$2"
rm -rf "$work"; mkdir -p "$work"
a="$work/a"; b="$work/b"
"$sr" run --out "$a" --quiet --set 'engines.run=["template"]' --set 'engines.variants=[]' \
  --set 'grid.wing_amplitude_deg=[70.0, 74.0, 78.0]' --set 'grid.leg_amplitude_deg=[30.0, 50.0]' > /dev/null
"$sr" run --out "$b" --quiet --set 'engines.run=["template"]' --set 'engines.variants=[]' \
  --set 'grid.wing_amplitude_deg=[74.0, 78.0, 80.0]' --set 'grid.leg_amplitude_deg=[30.0, 50.0]' \
  --set 'grid.phase=[0.5]' > /dev/null
fail() { echo "$1"; cat "$work/out.txt"; exit 1; }
for att in whole single_stroke prediction; do
  "$sr" compare "$a" "$a" --engine-b template --attempt "$att" --attempt-b "$att" > "$work/out.txt"
  # Every map line: agreement 1, nothing only in A or B, offset 0.00 (or n/a without crossings).
  test "$(grep -c '^0\.\(25\|5\) ' "$work/out.txt")" -eq 2 || fail "$att: not two map lines"
  grep '^0\.\(25\|5\) ' "$work/out.txt" | awk '$3 != "1.000" || $5 != 0 || $6 != 0 || ($7 != "0.00" && $7 != "n/a") { exit 1 }' \
    || fail "$att: a folder differs from itself"
  # Every shift row: +0.00 or n/a, nothing gained or lost.
  grep '^ *[0-9][0-9]* ' "$work/out.txt" | awk '($4 != "+0.00" && $4 != "n/a") || $5 != 0 || $6 != 0 { exit 1 }' \
    || fail "$att: a shift row is not zero"
  # The prediction's boundary is interpolated between grid values: zero only when both sides
  # take it from the margin.
  if [ "$att" = prediction ]; then grep -q '^ *50 *75\.[0-9]* *75\.[0-9]* *+0\.00 ' "$work/out.txt" || fail "no interpolated crossing"; fi
done
# Different phases and wing grids: phase 0.5 on the 4 shared cells, phase 0.25 named as only in A.
"$sr" compare "$a" "$b" --engine-b template > "$work/out.txt"
grep -q '^only in A, not compared: phase 0.25$' "$work/out.txt" || fail "phase 0.25 not named as only in A"
grep -q '^phase 0.5: compared on the 4 cells both grids have (A 6, B 6): wing 74 to 78 deg (2 values), leg 30 to 50 deg (2 values)$' "$work/out.txt" \
  || fail "the shared cells are not named"
test "$(grep -c '^0\.5 *4 ' "$work/out.txt")" -eq 1 || fail "phase 0.5 not compared on 4 cells"
# --phase keeps one map of A.
"$sr" compare "$a" "$a" --engine-b template --phase 0.25 > "$work/out.txt"
test "$(grep -c '^0\.\(25\|5\) ' "$work/out.txt")" -eq 1 && grep -q '^0\.25 ' "$work/out.txt" || fail "--phase 0.25 did not keep one map"
# Bad values: exit 2, the allowed values named, nothing on stdout.
check_refused() {
  want="$1"; shift
  set +e; "$sr" compare "$@" > "$work/out.txt" 2> "$work/err.txt"; rc=$?; set -e
  test "$rc" -eq 2 || { echo "compare $*: exit $rc, not 2"; cat "$work/err.txt"; exit 1; }
  test ! -s "$work/out.txt" || fail "compare $*: printed before its error"
  grep -q "$want" "$work/err.txt" || { echo "compare $*: no '$want' in"; cat "$work/err.txt"; exit 1; }
}
check_refused "attempt-b = whatever: unknown attempt (allowed: whole, single_stroke, prediction)" "$a" "$a" --attempt-b whatever
check_refused "phase = 0.3: not a phase of DIR_A (allowed: 0.25, 0.5)" "$a" "$a" --engine-b template --phase 0.3
check_refused "shares no map and cell with DIR_A" "$a" "$b" --engine-b template --phase 0.25
"$sr" compare --help | grep -q 'attempt-b.*whole | single_stroke | prediction' || { echo "--help does not list prediction for --attempt-b"; exit 1; }
echo ok
