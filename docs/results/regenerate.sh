#!/bin/sh
# Reruns every paper-analysis experiment into results/paper_analyses/NAME (16 to 37 min on 2 cores) and
# renders the figures docs/results.md shows into docs/results/*.png. Usage, from the repository
# root after the quick start's build:  sh docs/results/regenerate.sh [path/to/selfright [NAME ...]]
# (NAMEs: rerun only those experiments, e.g. the ones that run an anchor; the others' folders
# must exist from an earlier run for the figures.)
set -eu
sr="${1:-build/release/selfright}"
[ $# -gt 0 ] && shift
names="${*:-phase_sweep phase_sweep_anchor barrier_map energy_landscape energy_contributions energy_budget control design}"
out=results/paper_analyses
mkdir -p "$out"
for name in $names; do
  rm -rf "$out/$name"
  echo "== $name"
  "$sr" run "configs/$name.toml" --out "$out/$name" --quiet | tail -n 3
done
# One figure per experiment (the SVGs are the results; the PNGs are for reading on a forge).
png() { rsvg-convert "$out/$1" -o "docs/results/$2.png"; }
png phase_sweep/figures/phase_leg_template.svg phase_sweep_template
png phase_sweep_anchor/figures/phase_leg_bullet.svg phase_sweep_anchor
png barrier_map/figures/barrier_map.svg barrier_map
for p in 0.52 0.7; do
  png "energy_landscape/figures/landscape_template_phase_$p.svg" "landscape_template_$p"
  png "energy_landscape/figures/landscape_bullet_phase_$p.svg" "landscape_bullet_$p"
  for t in W_wing W_leg E_collision W_start W_rotation W_stop; do
    png "energy_contributions/figures/energy/template_phase_${p}_$t.svg" "contrib_template_${p}_$t"
  done
  png "energy_budget/figures/single_stroke_phase_$p.svg" "budget_$p"
done
png control/figures/s0_phase_0.52.svg control_none_0.52
png control/figures/s1_phase_0.52.svg control_on_0.52
png design/figures/dEcum_dln_leg_length_m_phase_0.52.svg design_leg_length_0.52
echo "figures in docs/results/; numbers in $out/*/report.md"
