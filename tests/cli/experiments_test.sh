#!/bin/sh
# Every experiment config in configs/ validates, and a reduced version of each (the same
# file with --set overrides shrinking its grid) runs to a finished results folder whose figures
# a real renderer (rsvg-convert) draws, and whose report holds the analysis it is for.
set -eu
sr="$1"; configs="$2"; work="$3"
rm -rf "$work"; mkdir -p "$work"
for f in "$configs"/*.toml; do "$sr" check "$f" > /dev/null || { echo "$f does not validate"; exit 1; }; done

run() {  # run NAME PATTERN MIN_FIGURES [--set ...]: reduced run of configs/NAME.toml
  name="$1"; pattern="$2"; min="$3"; shift 3
  out="$work/$name"
  "$sr" run "$configs/$name.toml" --out "$out" --quiet --set 'engines.variants=[]' "$@" > "$work/$name.log" || { echo "$name exited $?"; cat "$work/$name.log"; exit 1; }
  test -f "$out/manifest.json" || { echo "$name: no manifest"; exit 1; }
  grep -q "$pattern" "$out/report.md" || { echo "$name: report lacks '$pattern'"; exit 1; }
  n=0
  for svg in $(find "$out/figures" -name '*.svg'); do
    grep -q '<svg' "$svg" && rsvg-convert "$svg" -o "$svg.png" && test -s "$svg.png" || { echo "$svg does not render"; exit 1; }
    n=$((n + 1))
  done
  test "$n" -ge "$min" || { echo "$name: $n figures, expected at least $min"; exit 1; }
  echo "$name: $n figures"
}
run phase_sweep "Good and bad phases" 1 --set 'grid.leg_amplitude_deg=[30.0, 50.0]' --set 'grid.phase={ start = 0.0, stop = 0.9, step = 0.3 }'
test -f "$work/phase_sweep/figures/phase_leg_template.svg"
run phase_sweep_anchor "Good and bad phases" 2 --set 'grid.leg_amplitude_deg=[40.0]' --set 'grid.phase=[0.0, 0.25, 0.5]'
test -f "$work/phase_sweep_anchor/figures/phase_leg_bullet.svg"
run barrier_map "leg angle, away from 0" 1 --set 'analysis.barrier_wing_angle_deg={ start = 10.0, stop = 80.0, step = 10.0 }'
run energy_landscape "E at collision" 4 --set 'analysis.landscape_phases=[0.53, 0.71]'
grep -q "class='curve'" "$work/energy_landscape/figures/landscape_bullet_phase_0.71.svg"
run energy_contributions "Budget terms" 32 --set 'grid.wing_amplitude_deg=[70.0, 76.0]' --set 'grid.leg_amplitude_deg=[30.0, 50.0]' \
  --set 'grid.phase=[0.53, 0.71]'
test -f "$work/energy_contributions/figures/energy/bullet_phase_0.71_W_rotation.svg"
run energy_budget "Good phase" 2 --set 'grid.wing_amplitude_deg=[70.0, 76.0]' --set 'grid.leg_amplitude_deg=[30.0, 50.0]' \
  --set 'grid.phase=[0.53, 0.73]'
run control "control.strategy=leg_after_collision" 2 --set 'grid.wing_amplitude_deg=[70.0, 76.0]' --set 'grid.leg_amplitude_deg=[30.0, 50.0]' \
  --set 'grid.phase=[0.71]'
run design "Sensitivity of E_cum" 4 --set 'grid.wing_amplitude_deg=[70.0, 76.0]' --set 'grid.leg_amplitude_deg=[30.0, 50.0]' \
  --set 'grid.phase=[0.71]' --set analysis.design_samples=50
run validity "## Ranking" 14 --set 'grid.wing_amplitude_deg=[70.0, 76.0]' --set 'grid.leg_amplitude_deg=[30.0, 50.0]' \
  --set 'grid.phase=[0.5]' --set 'engines.attempts=["whole"]'
for key in anchor_motor_ramp_s anchor_wing_mass_kg anchor_leg_link_mass_kg anchor_body_shape anchor_wing_spring_stiffness_n_m_per_rad \
  anchor_contact_model robot_friction_coefficient; do
  test -f "$work/validity/$key/manifest.json" || { echo "validity: no finished sweep for $key"; exit 1; }
  grep -q "^## \`$(echo "$key" | sed 's/^anchor_/anchor./; s/^robot_/robot./')\`" "$work/validity/report.md" || { echo "validity: no section for $key"; exit 1; }
done
grep -q "Left out: mujoco: MuJoCo cannot build" "$work/validity/report.md" || { echo "validity: MuJoCo not left out of the compliant contact"; exit 1; }
echo "every experiment config validates; each reduced experiment ran and its figures render"
