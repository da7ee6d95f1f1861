#!/bin/sh
# Repeated attempts from the command line: the keys are listed, configs/randomness.toml checks,
# probabilities.csv is the same bytes at 1 and 2 workers and has Wilson bounds, without noise a
# failed first attempt stays failed, and a [measured] file is compared (or refused with its line).
set -eu
sr="$1"; configs="$2"; examples="$3"; work="$4"
rm -rf "$work"; mkdir -p "$work"
fail() { echo "FAIL: $1"; exit 1; }
"$sr" check --ranges > "$work/ranges.txt"
grep -q '^attempts: list of "whole", "single_stroke", "repeated"' "$work/ranges.txt" || fail "no repeated attempt kind"
for key in attempts noise wing_period_noise_sd_s seed replicates; do
  sed -n '/^\[repeated\]/,/^$/p' "$work/ranges.txt" | grep -q "^$key:" || fail "no repeated.$key"
done
grep -q '^noise: "none", "normal", "uniform"' "$work/ranges.txt" || fail "noise kinds"
"$sr" check "$configs/randomness.toml" > /dev/null || fail "configs/randomness.toml does not check"

base="--quiet --set engines.run=[\"template\"] --set engines.variants=[] --set grid.leg_amplitude_deg=[30.0] --set grid.phase=[0.25]"
# 2 cells, normal noise, 10 replicates.
# shellcheck disable=SC2086
"$sr" run $base --set 'grid.wing_amplitude_deg=[66.0, 72.0]' --set 'engines.attempts=["repeated"]' \
  --set repeated.noise=normal --set repeated.wing_period_noise_sd_s=0.1 --set repeated.replicates=10 \
  --threads 1 --out "$work/t1" > /dev/null
# shellcheck disable=SC2086
"$sr" run $base --set 'grid.wing_amplitude_deg=[66.0, 72.0]' --set 'engines.attempts=["repeated"]' \
  --set repeated.noise=normal --set repeated.wing_period_noise_sd_s=0.1 --set repeated.replicates=10 \
  --threads 2 --out "$work/t2" > /dev/null
cmp "$work/t1/probabilities.csv" "$work/t2/probabilities.csv" || fail "probabilities.csv differs by workers"
cmp "$work/t1/results.csv" "$work/t2/results.csv" || fail "results.csv differs by workers"
head -1 "$work/t1/probabilities.csv" | grep -q ',P_righted,P_lo,P_hi,' || fail "no Wilson bounds"
test "$(tail -n +2 "$work/t1/probabilities.csv" | wc -l)" -eq 10 || fail "not 2 cells x 5 attempts"
test "$(grep -c ',repeated,' "$work/t1/results.csv")" -eq 20 || fail "not 20 replicate rows"
awk -F, 'NR > 1 && ($13 < 0 || $14 > 1 || $13 > $12 || $12 > $14) { exit 1 }' "$work/t1/probabilities.csv" \
  || fail "P outside its Wilson interval"
grep -q '^## Repeated attempts' "$work/t1/report.md" || fail "no report section"
grep -q 'attempts: repeated only' "$work/t1/report.md" || fail "the header does not say repeated only"
! grep -q '^## Paper analyses' "$work/t1/report.md" || fail "single-attempt analyses of repeated rows"

# No noise at the paper's periods: (66, 30, 0.25) fails its first attempt, and every one after.
# shellcheck disable=SC2086
"$sr" run $base --set 'grid.wing_amplitude_deg=[66.0]' --set 'engines.attempts=["whole", "repeated"]' \
  --out "$work/none" > /dev/null
grep -q '^0,template,whole,default,0,66,30,0.25,default,failure,' "$work/none/results.csv" || fail "the first attempt does not fail"
test "$(awk -F, 'NR > 1 && $11 != 0' "$work/none/probabilities.csv" | wc -l)" -eq 0 || fail "righted without noise"
test "$(tail -n +2 "$work/none/probabilities.csv" | wc -l)" -eq 5 || fail "not k = 1..5"

# Measured trials: accepted, compared with a Brier score; a malformed file refused with its line.
cp "$examples/trials.csv" "$work/trials.csv"
cat > "$work/measured.toml" <<TOML
[grid]
wing_amplitude_deg = [72.0, 76.0]
leg_amplitude_deg = [20.0, 40.0]
phase = [0.25]
[engines]
run = ["template"]
attempts = ["repeated"]
variants = []
[repeated]
noise = "uniform"
wing_period_noise_sd_s = 0.2309
replicates = 4
[measured]
file = "trials.csv"
TOML
"$sr" run "$work/measured.toml" --quiet --out "$work/m" > "$work/m.txt"
grep -q '^## Measured trials' "$work/m/report.md" || fail "no measured section"
grep -q '^| template | 4 | 20 | 0\.[0-9]* |' "$work/m/report.md" || fail "no Brier score for 4 cells and 20 trials"
grep -q 'measured trials: template Brier' "$work/m.txt" || fail "no Brier line on the terminal"
head -1 "$work/m/measured_comparison.csv" | grep -q '^source,' || fail "no measured_comparison.csv"
ls "$work/m/figures/measured_0.svg" > /dev/null || fail "no measured figure"
sed 's/^76,40,2,1,failure$/76,40,2,1,maybe/' "$examples/trials.csv" > "$work/trials.csv"
grep -q maybe "$work/trials.csv" || fail "the test's edit did not apply"
set +e
"$sr" check "$work/measured.toml" > "$work/bad.txt" 2>&1
rc=$?
set -e
test "$rc" -eq 2 || fail "a malformed measured file: exit $rc, not 2"
grep -q "trials.csv:[0-9]*:5: outcome = maybe: not an outcome" "$work/bad.txt" || { cat "$work/bad.txt"; fail "no line and column"; }
echo "repeated attempts: ok"
