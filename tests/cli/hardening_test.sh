#!/bin/sh
# The hardening cases, each as a user would meet it: the exit code (2 for input, 1 for the
# environment), a one-line message naming the file or key, no hang, and nothing left behind.
# Usage: hardening_test.sh SELFRIGHT RESUME_TOML TINY_TOML WORK
set -u
sr="$1"; cfg="$2"; tiny="$3"; work="$4"
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
fails=0
# expect CODE PATTERN -- COMMAND...: the command exits CODE within 60 s and its stderr, one line,
# matches PATTERN.
expect() {
  code="$1"; pattern="$2"; shift 3
  timeout 60 "$@" > out.txt 2> err.txt
  rc=$?
  lines=$(wc -l < err.txt)
  if [ "$rc" -ne "$code" ] || ! grep -q -- "$pattern" err.txt || [ "$lines" -ne 1 ]; then
    echo "FAIL: $* -> exit $rc (want $code), $lines stderr lines, want /$pattern/:"; head -c 600 err.txt; echo
    fails=$((fails + 1))
  fi
}
no_tmp() {  # no scratch file of ours anywhere under the work folder
  if find . -name '*.tmp-*' | grep -q .; then echo "FAIL: scratch left behind: $(find . -name '*.tmp-*')"; fails=$((fails + 1)); fi
}

# 1. A directory is not a config.
expect 2 "is a directory, not a config file" -- "$sr" check "$work"
expect 2 "is a directory, not a config file" -- "$sr" run "$work" --quiet
test ! -e results || { echo "FAIL: run SOMEDIR made results/"; fails=$((fails + 1)); }

# 1b. A FIFO (or any file that is not a regular file) is refused at once, not read forever.
mkfifo fifo.toml
expect 2 "fifo.toml: is not a regular file (a FIFO, device or socket" -- "$sr" check fifo.toml
expect 2 "fifo.toml: is not a regular file" -- "$sr" run fifo.toml --out fifo_out --quiet
test ! -e fifo_out || { echo "FAIL: a refused FIFO config made its folder"; fails=$((fails + 1)); }
expect 2 "/dev/zero: is not a regular file" -- "$sr" check /dev/zero

# 2a. Grid ranges are read strictly: a step longer than the range, a value within round-off of
# an open bound (it would run and be reported as 90 deg), and a tiny value kept as given, so
# the effective config reloads to the same grid.
expect 2 "grid.wing_amplitude_deg.step = 1e+300: is larger than stop - start = 14" -- \
  "$sr" check "$tiny" --set 'grid.wing_amplitude_deg={start=66, stop=80, step=1e300}'
expect 2 "within round-off of its bound: it reads back as 90" -- \
  "$sr" check "$tiny" --set 'grid.wing_amplitude_deg={start=66, stop=89.99999999999999, step=23.99999999999999}'
expect 2 "within round-off of its bound: it reads back as 90" -- \
  "$sr" check "$tiny" --set 'trial.wing_amplitude_deg=89.99999999999999'
"$sr" check "$tiny" --set 'grid.wing_amplitude_deg=[1e-300]' > eff.toml 2>&1
grep -q '^wing_amplitude_deg = \[1e-300\]$' eff.toml || { echo "FAIL: [1e-300] is not printed as given"; grep wing_amplitude eff.toml; fails=$((fails + 1)); }
"$sr" check eff.toml > eff2.toml 2>&1
cmp -s eff.toml eff2.toml || { echo "FAIL: the effective config does not reload to itself"; diff eff.toml eff2.toml | head -5; fails=$((fails + 1)); }

# 2. Extreme values are refused by range; the template's steps are capped.
printf '[robot]\nbody_mass_kg = 1e300\n' > big.toml
expect 2 "robot.body_mass_kg = 1e+300: outside the allowed range" -- "$sr" check big.toml
printf '[actuation]\nwing_opening_speed_deg_per_s = 1e15\n' > fast.toml
expect 2 "actuation.wing_opening_speed_deg_per_s" -- "$sr" check fast.toml
printf '[robot]\ngravity_m_per_s2 = 1e308\n' > g.toml
expect 2 "robot.gravity_m_per_s2" -- "$sr" check g.toml
timeout 60 "$sr" trial --set template.max_steps=1000 --set 'template.integrator="paper_euler"' > trial.txt 2>&1
grep -q "numerical_fault" trial.txt && grep -q "step cap: more than 1000 integrator steps" trial.txt ||
  { echo "FAIL: the step cap did not end the trial"; cat trial.txt; fails=$((fails + 1)); }

expect 2 "bullet.time_step_s) = 1e-06: a trial of 2.01 s would take 2010000 steps, more than anchor.max_steps" -- \
  "$sr" check "$tiny" --set bullet.time_step_s=1e-6

# 3. A cap on cells, checked before anything runs.
printf '[grid]\nwing_amplitude_deg = {start = 1.0, stop = 89.0, step = 0.001}\nleg_amplitude_deg = {start = 1.0, stop = 170.0, step = 0.001}\n' > cells.toml
expect 2 "grid.max_cells = 1000000: the grid has" -- "$sr" check cells.toml
expect 2 "grid.max_cells" -- "$sr" run cells.toml --out cells_out --quiet
test ! -e cells_out || { echo "FAIL: a refused run made its folder"; fails=$((fails + 1)); }

# 6, 7, 9. Multi-line values, a 20 MB key, a --set carrying a table: one line each, fast.
printf '[experiment]\nname = """a\nb"""\n' > ml.toml
expect 2 'experiment.name = "a\\nb"' -- "$sr" check ml.toml
awk 'BEGIN { printf "[robot]\n"; for (i = 0; i < 200000; i++) printf "kkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkkk"; printf " = 1\n" }' > long.toml
start=$(date +%s)
expect 2 "unknown key (no key is longer than 128 characters)" -- "$sr" check long.toml
test $(( $(date +%s) - start )) -lt 10 || { echo "FAIL: a 20 MB key took more than 10 s"; fails=$((fails + 1)); }
test "$(wc -c < err.txt)" -lt 400 || { echo "FAIL: the long key was echoed whole"; fails=$((fails + 1)); }
expect 2 "an override is one line" -- "$sr" check "$tiny" --set "$(printf 'robot.body_mass_kg=0.3\n[evil]\nx=1')"

# 8. experiment.name becomes a folder name: portable characters, at most 64.
printf '[experiment]\nname = "%s"\n' "$(printf '%0300d' 0)" > name.toml
expect 2 "experiment.name = .*not an allowed value (allowed: 1 to 64 of" -- "$sr" check name.toml
printf '[experiment]\nname = "a\\u001bb"\n' > esc.toml
expect 2 'experiment.name = "a\\x1bb"' -- "$sr" check esc.toml

# 11. A user's own files are never overwritten; merge wants a new folder.
mkdir -p own && echo mine > own/results.csv
expect 2 "holds files that are not a selfright run (results.csv" -- "$sr" run "$tiny" --out own --quiet
test "$(cat own/results.csv)" = mine || { echo "FAIL: run overwrote a user's results.csv"; fails=$((fails + 1)); }
"$sr" run "$tiny" --out tiny_run --quiet --shard 0/1 > /dev/null 2>&1
mkdir -p busy && echo x > busy/notes.txt
expect 2 "holds files that are not a selfright run" -- "$sr" merge tiny_run --out busy

# 12. --out a file, --out '', --out unwritable, --trajectory in a missing folder or a folder,
# an unknown subcommand, a damaged run.json.
touch afile
expect 2 "--out = afile: is a file, not a folder" -- "$sr" run "$tiny" --out afile --quiet
expect 2 "--out = '': empty" -- "$sr" run "$tiny" --out '' --quiet
test ! -e results || { echo "FAIL: --out '' fell back to results/"; fails=$((fails + 1)); }
expect 1 "cannot create the results folder afile/sub" -- "$sr" run "$tiny" --out afile/sub --quiet
expect 2 "--trajectory = nowhere/t.csv: is in a folder that does not exist" -- "$sr" trial --trajectory nowhere/t.csv
mkdir -p tdir
expect 2 "--trajectory = tdir: is a folder" -- "$sr" trial --trajectory tdir
expect 2 "subcommand = frob: unknown (allowed: check, trial, run" -- "$sr" frob
mkdir -p damaged && echo '{not json' > damaged/run.json
expect 2 "damaged/run.json: is damaged" -- "$sr" run "$tiny" --out damaged --resume --quiet
# --resume of a folder that is not there, or with no --out: refused, nothing made.
expect 2 "--out = gone: does not exist, so there is nothing to resume" -- "$sr" run "$tiny" --out gone --resume --quiet
test ! -e gone || { echo "FAIL: --resume made the missing folder"; fails=$((fails + 1)); }
expect 2 "--resume: needs --out DIR, the folder of the interrupted run" -- "$sr" run "$tiny" --resume --quiet
test ! -e results || { echo "FAIL: --resume without --out made results/"; fails=$((fails + 1)); }

# An interrupted run to resume: stopped (SIGSTOP, still holding its folder lock) once 3 trials'
# rows are on disk, then killed.
SELFRIGHT_STOP_AFTER_TRIALS=3:STOP "$sr" run "$cfg" --out cut --quiet --threads 1 > /dev/null 2>&1 &
pid=$!
i=0
until [ "$(ps -o stat= -p $pid | cut -c1)" = T ]; do
  i=$((i + 1)); [ $i -lt 1200 ] || { echo "FAIL: the run never stopped"; kill -9 $pid; exit 1; }
  sleep 0.05
done
# 13. One writer per folder: a second process is refused while the first runs.
expect 1 "is being written by another selfright process" -- "$sr" run "$cfg" --out cut --resume --quiet
kill -9 $pid; wait $pid 2> /dev/null
# A stop point that is not a number of trials is refused before anything runs.
expect 2 "SELFRIGHT_STOP_AFTER_TRIALS = soon: not a number of trials (allowed: N, N:KILL or N:STOP, N >= 1)" -- env SELFRIGHT_STOP_AFTER_TRIALS=soon "$sr" run "$cfg" --out stop_refused --quiet
test ! -e stop_refused || { echo "FAIL: a refused stop point made its folder"; fails=$((fails + 1)); }
"$sr" run "$cfg" --out full --quiet > /dev/null 2>&1

# 10. --resume checks every row of cells.partial.csv against the grid.
cp -r cut edited
awk -F, 'NR == 1 { $6 = 80 } { print }' OFS=, cut/cells.partial.csv > edited/cells.partial.csv
expect 2 "edited/cells.partial.csv:1: its row_sum is missing or does not match" -- "$sr" run "$cfg" --out edited --resume --quiet
cp -r cut short
echo "3,template" >> short/cells.partial.csv
expect 2 "short/cells.partial.csv:[0-9]*: its row_sum is missing" -- "$sr" run "$cfg" --out short --resume --quiet
# An outcome edited by hand no longer matches its row's checksum: not trusted.
cp -r cut outcome
sed '1{s/,success,true,/,SWAP,/;s/,failure,false,/,success,true,/;s/,SWAP,/,failure,false,/}' cut/cells.partial.csv > outcome/cells.partial.csv
cmp -s cut/cells.partial.csv outcome/cells.partial.csv && { echo "FAIL: the outcome edit changed nothing"; fails=$((fails + 1)); }
expect 2 "outcome/cells.partial.csv:1: its row_sum is missing or does not match the row (it was edited or damaged)" -- \
  "$sr" run "$cfg" --out outcome --resume --quiet

# 4. A full disk (here a file-size limit: EFBIG, and SIGXFSZ, which selfright ignores so that the
# write fails instead of the process dying with no message) stops the run at once with exit 1
# naming the file; the write that failed part-way is cut back, so the file ends on a whole row,
# and a resume once space is back loses nothing.
cp -r cut disk
limit=$(( $(wc -c < disk/cells.partial.csv) + 300 ))
expect 1 "cannot write disk/cells.partial.csv: File too large" -- prlimit --fsize=$limit:$limit "$sr" run "$cfg" --out disk --resume --quiet --threads 1
test -z "$(tail -c 1 disk/cells.partial.csv | tr -d '\n')" || { echo "FAIL: a torn last row after the full disk"; fails=$((fails + 1)); }
test "$(wc -c < disk/cells.partial.csv)" -le "$limit" || { echo "FAIL: the file grew past the limit"; fails=$((fails + 1)); }
test ! -e disk/manifest.json || { echo "FAIL: a stopped run wrote a manifest"; fails=$((fails + 1)); }

# 5. Scratch files of an interrupted process are removed when the folder is taken again.
touch disk/results.csv.tmp-99999
"$sr" run "$cfg" --out disk --resume --quiet > /dev/null 2>&1 || { echo "FAIL: resume after the full disk"; fails=$((fails + 1)); }
for f in results.csv agreement.json; do
  cmp -s full/$f disk/$f || { echo "FAIL: $f differs after the full disk and resume"; fails=$((fails + 1)); }
done
test ! -e disk/.selfright.lock || { echo "FAIL: a finished run left its lock"; fails=$((fails + 1)); }
no_tmp

test $fails -eq 0 || { echo "$fails hardening case(s) failed"; exit 1; }
echo "hardening: every case exits as it should, one line each, nothing left behind"
