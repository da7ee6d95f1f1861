#!/bin/sh
# convergence.shift_without_sensitive: `selfright convergence --refine` reports each map's bisected
# boundary shift on every cell and with its sensitive flips left out of both maps. On the row of
# sensitive_shift.toml the dt / 4 shift on every cell is a whole coin-flip cell's (> 2 deg, the
# verdict "not converged"), and without that cell it is within the 0.5 deg bar.
# Usage: sensitive_shift_test.sh SELFRIGHT WORKDIR CONFIG
set -u
sr="$1"; work="$2"; config="$3"
rm -rf "$work"
"$sr" convergence "$config" --quiet --refine 3 --out "$work" > "$work.txt"
rc=$?
[ "$rc" -eq 1 ] || { echo "expected exit 1 (dt / 4 not converged on every cell), got $rc"; cat "$work.txt"; exit 1; }
grep -q '^  uncertain (sensitive): bullet whole (wing 78, leg 30 deg, phase 0.25)$' "$work.txt" ||
  { echo "expected (78, 30, 0.25) listed as uncertain"; cat "$work.txt"; exit 1; }
# convergence.json's objects list their keys in order: both shifts come before "variant".
awk '
  /"refined_mean_abs_boundary_shift_deg":/ { gsub(/[ ,]/, "", $2); all = $2 }
  /"refined_mean_abs_boundary_shift_deg_without_sensitive_flips":/ { gsub(/[ ,]/, "", $2); without = $2 }
  /"sensitive_flips":/ { gsub(/[ ,]/, "", $2); sens = $2 }
  /"variant": "time_step\/4"/ { found = 1; a = all; w = without; s = sens }
  END {
    if (!found) { print "no time_step/4 map in convergence.json"; exit 1 }
    printf "dt/4: refined shift %s deg on every cell, %s without %s sensitive flip(s)\n", a, w, s
    if (s != 1) { print "expected exactly one sensitive flip"; exit 1 }
    if (!(a + 0 > 2.0)) { print "expected the shift on every cell above 2 deg"; exit 1 }
    if (!(w + 0 <= 0.5)) { print "expected the shift without the sensitive flip within 0.5 deg"; exit 1 }
  }' "$work/convergence.json"
