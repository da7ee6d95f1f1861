#!/bin/sh
# Reports that say what was run. For each subset of engines, every figure's title and
# legend name only engines that ran and the report's table has rows; a two-setting sweep prints
# and writes the signed per-row boundary shift, and `compare A B` prints the same table; progress
# reaches a log; `trial --set` works; figures come as PNG and PDF too.
set -eu
sr="$1"; cfg="$2"; work="$3"
rm -rf "$work"; mkdir -p "$work"
for engines in template bullet mujoco template,bullet,mujoco; do
  list=$(echo "$engines" | sed 's/\([a-z]*\)/"\1"/g')
  out="$work/run_$engines"
  "$sr" run "$cfg" --out "$out" --quiet --set "engines.run=[$list]" > "$out.txt"
  for svg in "$out"/figures/*.svg; do
    for e in template bullet mujoco; do
      case ",$engines," in *",$e,"*) continue ;; esac
      if grep -o "<text class='\(title\|legend\)'[^<]*<" "$svg" | grep -q "$e"; then
        echo "$svg names $e, which did not run"; exit 1
      fi
    done
    test -s "${svg%.svg}.png" && test -s "${svg%.svg}.pdf" || { echo "no PNG or PDF beside $svg"; exit 1; }
  done
  # The summary table has a row per pairing (or per engine map when one engine ran).
  test "$(grep -c '^whole_attempt\|^single_stroke\|^prediction' "$out.txt")" -ge 1 || { echo "$engines: empty summary"; cat "$out.txt"; exit 1; }
  test "$(grep -c '^| template\|^| bullet\|^| mujoco' "$out/report.md")" -ge 1 || { echo "$engines: empty report table"; exit 1; }
done
# A friction sweep: the report and agreement.json hold the signed per-row shifts.
out="$work/friction"
"$sr" run "$cfg" --out "$out" --quiet --set 'engines.run=["template"]' --set 'grid.sweep."robot.friction_coefficient"=[0.6, 1.0]' > "$out.txt"
grep -q "robot.friction_coefficient=1 against robot.friction_coefficient=0.6" "$out/report.md" || { echo "no settings table"; exit 1; }
grep -q '"shift_deg"' "$out/agreement.json" || { echo "no shift_deg in agreement.json"; exit 1; }
grep -q "^robot.friction_coefficient,\|,robot.friction_coefficient," "$out/results.csv" || head -1 "$out/results.csv" | grep -q 'robot.friction_coefficient' || { echo "no swept column"; exit 1; }
"$sr" run "$cfg" --out "$work/mu06" --quiet --set 'engines.run=["template"]' --set robot.friction_coefficient=0.6 > /dev/null
"$sr" compare "$work/mu06" "$work/run_template" --engine-a template --engine-b template > "$work/compare.txt"
grep -q "shift_deg" "$work/compare.txt" && grep -q "gained" "$work/compare.txt" || { echo "compare prints no shift table"; cat "$work/compare.txt"; exit 1; }
# Progress in a log: a start line and a last line, stderr not a terminal.
"$sr" run "$cfg" --out "$work/logged" --set 'engines.run=["template","bullet"]' > /dev/null 2> "$work/log"
grep -q "^selfright run: .* trials to run, .* workers, into " "$work/log" || { echo "no start line in the log"; cat "$work/log"; exit 1; }
grep -q "trials in .* s$" "$work/log" || { echo "no end line in the log"; cat "$work/log"; exit 1; }
# trial --set, and --trajectory - on stdout.
"$sr" trial --set robot.friction_coefficient=0.6 --json | grep -q '"outcome"' || { echo "trial --set failed"; exit 1; }
"$sr" trial --trajectory - | head -1 | grep -q '^t_s,' || { echo "trial --trajectory - wrote no CSV to stdout"; exit 1; }
echo "reports name what ran; settings shifts, compare, progress in logs, trial --set: ok"
