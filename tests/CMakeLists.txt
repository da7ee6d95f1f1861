# Tests: GoogleTest suites mirroring the module tree, and CLI smoke tests.
include(GoogleTest)

# selfright_test(NAME LIBRARY... SOURCES file...): a GoogleTest executable linking only the
# libraries it tests (and what they bring), so a test cannot reach past its layer either.
function(selfright_test name)
  cmake_parse_arguments(PARSE_ARGV 1 T "" "" "LINK;SOURCES")
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LINK} GTest::gtest_main selfright_warnings selfright_options)
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  target_compile_definitions(${name} PRIVATE SELFRIGHT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

# Every TIMEOUT here is a hang guard sized for the release build. ASan + UBSan at -O1 runs the
# same trials about 2.2x slower (agreement.ci_grid alone on a 2-core machine: 30.6 s release,
# 66.5 s sanitizer), and among the parallel sanitizer suite on a CI machine that test
# ran past 180 s, so sanitizer builds scale each guard by 3. No test asserts a time. Tests
# without a guard of their own get the test preset's default: 600 s, 1800 s in the sanitizer
# presets (dev, ci; CMakePresets.json).
if(SELFRIGHT_SANITIZE)
  set(SELFRIGHT_TIMEOUT_SCALE 3)
else()
  set(SELFRIGHT_TIMEOUT_SCALE 1)
endif()
function(selfright_timeout seconds)
  math(EXPR scaled "${seconds} * ${SELFRIGHT_TIMEOUT_SCALE}")
  set_tests_properties(${ARGN} PROPERTIES TIMEOUT ${scaled})
endfunction()

if(SELFRIGHT_FUZZ)
  add_subdirectory(fuzz)
endif()

selfright_test(config_test LINK selfright_experiment SOURCES experiment/config_test.cpp)
selfright_test(actuation_test LINK selfright_model SOURCES template/model/actuation_test.cpp)
selfright_test(engines_test LINK selfright_model SOURCES template/model/engines_test.cpp)
selfright_test(vocabulary_test LINK selfright_template selfright_experiment_spec
  SOURCES template/model/vocabulary_test.cpp)
selfright_test(contact_test LINK selfright_template SOURCES template/dynamics/contact_test.cpp)
selfright_test(simulator_test LINK selfright_template selfright_experiment
  SOURCES template/dynamics/simulator_test.cpp)
selfright_test(repeated_test LINK selfright_template selfright_experiment
  SOURCES template/dynamics/repeated_test.cpp)
selfright_test(barrier_test LINK selfright_template SOURCES template/dynamics/barrier_test.cpp)
selfright_test(precision_test LINK selfright_bullet_anchor SOURCES bullet_anchor/precision_test.cpp)
# Bullet's MLCP types appear in the test itself.
selfright_test(coulomb_bounds_test LINK selfright_bullet_anchor selfright_bullet
  SOURCES bullet_anchor/coulomb_bounds_test.cpp)
selfright_test(results_test LINK selfright_compare selfright_experiment SOURCES compare/results_test.cpp)
selfright_test(sweep_test LINK selfright_app SOURCES app/sweep_test.cpp)
selfright_test(probabilities_test LINK selfright_compare selfright_experiment
  SOURCES compare/probabilities_test.cpp)
selfright_test(agreement_test LINK selfright_compare SOURCES compare/agreement_test.cpp)
selfright_test(validity_test LINK selfright_compare SOURCES compare/validity_test.cpp)
selfright_test(analysis_test LINK selfright_compare SOURCES compare/analysis_test.cpp)
selfright_test(report_test LINK selfright_compare SOURCES compare/report_test.cpp)
selfright_test(svg_test LINK selfright_compare ZLIB::ZLIB SOURCES compare/svg_test.cpp)
selfright_test(report_html_test LINK selfright_compare SOURCES compare/report_html_test.cpp)
selfright_test(view_test LINK selfright_compare selfright_template selfright_experiment
  SOURCES compare/view_test.cpp)
selfright_test(trial_view_test LINK selfright_app SOURCES app/trial_view_test.cpp)
selfright_test(engine_registry_test LINK selfright_app SOURCES app/engine_registry_test.cpp)
selfright_test(explain_test LINK selfright_app SOURCES compare/explain_test.cpp)

# CLI smoke tests (plain add_test): help, version, a bad config, a tiny run end to end.
set(SR $<TARGET_FILE:selfright>)
add_test(NAME cli.help COMMAND ${SR} --help)
set_tests_properties(cli.help PROPERTIES PASS_REGULAR_EXPRESSION "trial.*run.*barrier")
add_test(NAME cli.trial_help COMMAND ${SR} trial --help)
set_tests_properties(cli.trial_help PROPERTIES PASS_REGULAR_EXPRESSION "--wing-amplitude-deg.*deg, in \\(0, 90\\)")
add_test(NAME cli.version COMMAND ${SR} --version)
set_tests_properties(cli.version PROPERTIES PASS_REGULAR_EXPRESSION "selfright ${PROJECT_VERSION} \\(git [0-9a-f]")
add_test(NAME cli.bad_config_exits_2
  COMMAND sh -c "\"$1\" check \"$2\"; test $? -eq 2" sh ${SR} "${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_key.toml")
add_test(NAME cli.bad_config_message COMMAND ${SR} check "${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_key.toml")
set_tests_properties(cli.bad_config_message PROPERTIES WILL_FAIL FALSE
  PASS_REGULAR_EXPRESSION "bad_key.toml:4:1: robot.leg_mas_kg = 0.05: unknown key \\(did you mean robot.leg_mass_kg\\?\\)")
add_test(NAME cli.bad_flag_exits_2 COMMAND sh -c "\"$1\" trial --phase 1.5; test $? -eq 2" sh ${SR})
add_test(NAME cli.check_paper COMMAND ${SR} check "${PROJECT_SOURCE_DIR}/configs/paper.toml")
set_tests_properties(cli.check_paper PROPERTIES PASS_REGULAR_EXPRESSION "config_hash = [0-9a-f]+, cells = 80")
add_test(NAME cli.trial_json COMMAND ${SR} trial --json --wing-amplitude-deg 76 --leg-amplitude-deg 40 --phase 0.5)
set_tests_properties(cli.trial_json PROPERTIES PASS_REGULAR_EXPRESSION "\"E_barrier_J\": 0.00415")
add_test(NAME cli.run_tiny COMMAND sh -c
  "rm -rf \"$2\" && \"$1\" run \"$3\" --out \"$2\" --quiet && test -f \"$2/manifest.json\" && test $(wc -l < \"$2/results.csv\") -eq 9"
  sh ${SR} "${CMAKE_CURRENT_BINARY_DIR}/tiny_run" "${CMAKE_CURRENT_SOURCE_DIR}/cli/tiny.toml")
selfright_test(bullet_engine_test LINK selfright_bullet_anchor selfright_template selfright_experiment
  SOURCES bullet_anchor/bullet_engine_test.cpp)
# It also tests the scenes' shared rules (bullet_anchor/scene_parts.h), which name Bullet's types.
target_link_libraries(bullet_engine_test PRIVATE selfright_bullet)
add_test(NAME cli.trial_bullet_json COMMAND ${SR} trial --engine bullet --json --wing-amplitude-deg 76 --leg-amplitude-deg 40 --phase 0.5)
set_tests_properties(cli.trial_bullet_json PROPERTIES PASS_REGULAR_EXPRESSION "\"anchor\": \\{.*\"max_tracking_error_leg_deg\"")
add_test(NAME cli.barrier_flags COMMAND ${SR} barrier --wing-angle-deg 76 --leg-angle-deg 40 --body-mass-kg 0.21)
set_tests_properties(cli.barrier_flags PROPERTIES PASS_REGULAR_EXPRESSION "E_barrier = 4.151490 mJ")
add_test(NAME cli.barrier_bad_mass_exits_2 COMMAND sh -c "\"$1\" barrier --leg-mass-kg -1; test $? -eq 2" sh ${SR})
add_test(NAME cli.resume_after_kill COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/cli/resume_test.sh" ${SR}
  "${CMAKE_CURRENT_SOURCE_DIR}/cli/resume.toml" "${CMAKE_CURRENT_BINARY_DIR}/resume_work")
add_test(NAME cli.run_deterministic_across_threads COMMAND sh -c
  "rm -rf \"$2\" && \"$1\" run \"$3\" --out \"$2/t1\" --threads 1 --quiet >/dev/null && \"$1\" run \"$3\" --out \"$2/t3\" --threads 3 --quiet >/dev/null && cmp \"$2/t1/results.csv\" \"$2/t3/results.csv\" && cmp \"$2/t1/agreement.json\" \"$2/t3/agreement.json\""
  sh ${SR} "${CMAKE_CURRENT_BINARY_DIR}/threads_work" "${CMAKE_CURRENT_SOURCE_DIR}/cli/resume.toml")
# Figures: every SVG of a run parses as an <svg> document with cells and markers, and a real
# renderer (rsvg-convert, Debian's librsvg2-bin) draws it to a non-empty PNG.
add_test(NAME cli.figures_render COMMAND sh -c
  "rm -rf \"$2\" && \"$1\" run \"$3\" --out \"$2\" --quiet >/dev/null && for f in \"$2\"/figures/*.svg; do grep -q '<svg' \"$f\" && test $(grep -c \"class='cell'\" \"$f\") -eq 6 && grep -q \"class='marker'\" \"$f\" && rsvg-convert \"$f\" -o \"$f.png\" && test -s \"$f.png\" || exit 1; done && grep -q '\"boundary_offset_deg\"' \"$2/agreement.json\" && grep -q '\"kappa\"' \"$2/agreement.json\""
  sh ${SR} "${CMAKE_CURRENT_BINARY_DIR}/figures_work" "${CMAKE_CURRENT_SOURCE_DIR}/cli/resume.toml")
add_test(NAME cli.report_html_renders COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/cli/report_html_test.sh" "${CMAKE_CURRENT_BINARY_DIR}/figures_work")
set_tests_properties(cli.report_html_renders PROPERTIES DEPENDS cli.figures_render)
add_test(NAME cli.compare_folders COMMAND sh -c
  "\"$1\" compare \"$2\" \"$2\" --engine-a bullet --engine-b bullet" sh ${SR} "${CMAKE_CURRENT_BINARY_DIR}/figures_work")
set_tests_properties(cli.compare_folders PROPERTIES DEPENDS cli.figures_render PASS_REGULAR_EXPRESSION "0.5 +6 +1.000 +")
add_test(NAME cli.convergence_tiny COMMAND ${SR} convergence "${CMAKE_CURRENT_SOURCE_DIR}/cli/tiny.toml" --quiet)
set_tests_properties(cli.convergence_tiny PROPERTIES PASS_REGULAR_EXPRESSION "time_step/2.*time_step/4.*solver.*ramp/2.*ramp\\*2.*physical.*whole +0.5 +dt/4~dt/2 +refinement.*single_stroke +0.5 +dt/4~dt/2 +refinement.*bullet joint tracking, worst over every map \\(deg\\): default [0-9.e+-]+ time_step/2 [0-9.e+-]+ time_step/4 [0-9.e+-]+")
# CI boundary-agreement test: both engines on part of the Fig. 7 grid, thresholds in the config.
add_test(NAME agreement.ci_grid COMMAND sh -c "rm -rf \"$2\" && \"$1\" run \"$3\" --out \"$2\" --quiet"
  sh ${SR} "${CMAKE_CURRENT_BINARY_DIR}/agreement_work" "${PROJECT_SOURCE_DIR}/configs/ci_agreement.toml")
set_tests_properties(agreement.ci_grid PROPERTIES LABELS agreement)
selfright_timeout(180 agreement.ci_grid)
add_test(NAME cli.phase_leg_figure COMMAND sh -c
  "rm -rf \"$2\" && \"$1\" run \"$3\" --out \"$2\" --quiet >/dev/null && test $(grep -c \"class='cell'\" \"$2/figures/phase_leg_template.svg\") -eq 9 && rsvg-convert \"$2/figures/phase_leg_template.svg\" -o \"$2/f.png\" && test -s \"$2/f.png\""
  sh ${SR} "${CMAKE_CURRENT_BINARY_DIR}/phases_work" "${CMAKE_CURRENT_SOURCE_DIR}/cli/phases.toml")
add_test(NAME cli.refine COMMAND sh -c
  "rm -rf \"$2\" && \"$1\" run \"$3\" --out \"$2\" --quiet --refine 2 >/dev/null && grep -q '\"refined_mean_abs_boundary_offset_deg\": [0-9]' \"$2/agreement.json\""
  sh ${SR} "${CMAKE_CURRENT_BINARY_DIR}/refine_work" "${CMAKE_CURRENT_SOURCE_DIR}/cli/resume.toml")
# The bar: one page, every engine, no external URL.
add_test(NAME cli.trial_view_all_engines COMMAND sh -c
  "rm -f \"$2\" && \"$1\" trial --engine all --wing-amplitude-deg 76 --leg-amplitude-deg 40 --phase 0.5 --view \"$2\" >/dev/null && grep -q '<!DOCTYPE html>' \"$2\" && grep -q '\"name\":\"mujoco\"' \"$2\" && ! grep -qE 'src=\"http|href=\"http|<link|@import' \"$2\""
  sh ${SR} "${CMAKE_CURRENT_BINARY_DIR}/view_all.html")
add_test(NAME cli.check_ranges COMMAND ${SR} check --ranges)
set_tests_properties(cli.check_ranges PROPERTIES PASS_REGULAR_EXPRESSION "body_mass_kg: \\[1e-04, 1000\\]  # M, Fig. 2A.*max_cells: \\[1, 1e\\+09\\], an integer")
# Every bad-input and environment case exits 2 or 1 with one line naming the file or
# key, without a hang and without leaving anything behind.
add_test(NAME cli.hardening COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/cli/hardening_test.sh" ${SR}
  "${CMAKE_CURRENT_SOURCE_DIR}/cli/resume.toml" "${CMAKE_CURRENT_SOURCE_DIR}/cli/tiny.toml" "${CMAKE_CURRENT_BINARY_DIR}/hardening_work")
selfright_timeout(300 cli.hardening)
# Scale-out: shards merged equal a single run; merge refuses gaps, duplicates, other configs.
add_test(NAME scaleout.shards_merge COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/cli/shard_merge_test.sh" ${SR}
  "${CMAKE_CURRENT_SOURCE_DIR}/cli/resume.toml" "${CMAKE_CURRENT_BINARY_DIR}/shards_work")
set_tests_properties(scaleout.shards_merge PROPERTIES LABELS scaleout)
add_test(NAME scaleout.slurm_scripts COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/cli/slurm_scripts_test.sh" ${SR}
  "${CMAKE_CURRENT_SOURCE_DIR}/cli/resume.toml" "${CMAKE_CURRENT_BINARY_DIR}/slurm_work" "${PROJECT_SOURCE_DIR}/docs/cluster")
set_tests_properties(scaleout.slurm_scripts PROPERTIES LABELS scaleout)
# The same scripts under a real one-node Slurm cluster started in a scratch folder (munged,
# slurmctld, slurmd): skipped, with the reason, where Slurm or munge is missing or not root.
add_test(NAME slurm.real_cluster COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/cli/slurm_real_test.sh" ${SR}
  "${CMAKE_CURRENT_SOURCE_DIR}/cli/slurm.toml" "${CMAKE_CURRENT_BINARY_DIR}/slurm_real_work" "${PROJECT_SOURCE_DIR}/docs/cluster")
set_tests_properties(slurm.real_cluster PROPERTIES LABELS slurm SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
selfright_timeout(600 slurm.real_cluster)
add_test(NAME cli.bad_shard_exits_2 COMMAND sh -c "\"$1\" run --shard 3/3 --out \"$2\"; test $? -eq 2 && test ! -e \"$2\""
  sh ${SR} "${CMAKE_CURRENT_BINARY_DIR}/bad_shard_work")
if(SELFRIGHT_MPI)
  add_test(NAME scaleout.mpirun_np3 COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/cli/mpi_test.sh" ${SR}
    "${CMAKE_CURRENT_SOURCE_DIR}/cli/resume.toml" "${CMAKE_CURRENT_BINARY_DIR}/mpi_work")
  set_tests_properties(scaleout.mpirun_np3 PROPERTIES LABELS scaleout)
  selfright_timeout(600 scaleout.mpirun_np3)
endif()
# The paper's analyses as config files; reduced versions run and their figures render.
add_test(NAME experiments.configs_reduced COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/cli/experiments_test.sh" ${SR}
  "${PROJECT_SOURCE_DIR}/configs" "${CMAKE_CURRENT_BINARY_DIR}/experiments_work")
set_tests_properties(experiments.configs_reduced PROPERTIES LABELS experiments)
selfright_timeout(300 experiments.configs_reduced)
# Benchmark smoke test: the binary runs (timings are never asserted; see BENCHMARKS.md).
add_test(NAME bench.smoke COMMAND selfright_bench --benchmark_filter=BM_TemplateTrial/0 --benchmark_min_time=0.01)
set_tests_properties(bench.smoke PROPERTIES PASS_REGULAR_EXPRESSION "BM_TemplateTrial/0")
selfright_test(mujoco_engine_test LINK selfright_mujoco_anchor selfright_bullet_anchor selfright_template
  selfright_experiment SOURCES mujoco_anchor/mujoco_engine_test.cpp)
# The Bullet anchor's maps stay put when its solve is refined (time step /2, /4, a
# tighter solve), on cells next to the good-phase boundary; the legacy solver does not.
add_test(NAME convergence.bullet_default COMMAND ${SR} convergence "${CMAKE_CURRENT_SOURCE_DIR}/cli/convergence.toml" --quiet)
add_test(NAME convergence.bullet_legacy_moves COMMAND sh -c
  "\"$1\" convergence \"$2\" --quiet --set 'bullet.solver=\"sequential_impulse\"' --set bullet.solver_iterations=100 --set bullet.solver_residual_threshold=0 --set bullet.split_impulse=true --set bullet.cfm=0 --set bullet.impact_substeps=1 --set anchor.start_before_ramp=false; test $? -eq 1"
  sh ${SR} "${CMAKE_CURRENT_SOURCE_DIR}/cli/convergence.toml")
# A flip is sensitive when the boundary runs through the cell at the default's settings or at
# the flipping variant's: one cell where only the variant's side changes within +-0.1 deg.
add_test(NAME convergence.sensitive_at_variant COMMAND sh -c
  "rm -rf \"$2\" && \"$1\" convergence \"$3\" --quiet --out \"$2\" > \"$2.txt\"; grep -q 'sensitive cells .*: 1 of 1 flipped' \"$2.txt\" && grep -A2 '\"sensitive\": true' \"$2/convergence.json\" | tr -d ' \\n' | grep -q '\"sensitive\":true,\"sensitive_at_default\":false,\"sensitive_at_variant\":true'"
  sh ${SR} "${CMAKE_CURRENT_BINARY_DIR}/sensitive_at_variant_work" "${CMAKE_CURRENT_SOURCE_DIR}/cli/sensitive_at_variant.toml")
# A coin-flip cell's share of a bisected boundary shift is reported beside the shift.
# Convergence reruns under the anchors' relaxations (docs/anchor.md, "Relaxing the template"), so
# a relaxed anchor is itself checked: a verdict (exit 0 or 1, never refused) on the effective
# config with them.
add_test(NAME convergence.under_relaxations COMMAND sh -c
  "rm -rf \"$3\"; \"$1\" convergence \"$2\" --quiet --out \"$3\" --set 'anchor.contact_model=\"chrono_paper\"' --set anchor.max_penetration_m=0.02 --set anchor.wing_spring_stiffness_n_m_per_rad=30 --set anchor.wing_spring_damping_n_m_s_per_rad=0.02 --set 'anchor.body_shape=\"shell\"' > /dev/null; rc=$?; test $rc -le 1 && grep -q 'contact_model = .*chrono_paper' \"$3/convergence.json\" && grep -q 'wing_spring_stiffness_n_m_per_rad = 30' \"$3/convergence.json\""
  sh ${SR} "${CMAKE_CURRENT_SOURCE_DIR}/cli/convergence.toml" "${CMAKE_CURRENT_BINARY_DIR}/convergence_relaxed")
add_test(NAME convergence.shift_without_sensitive COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/cli/sensitive_shift_test.sh" ${SR}
  "${CMAKE_CURRENT_BINARY_DIR}/sensitive_shift_work" "${CMAKE_CURRENT_SOURCE_DIR}/cli/sensitive_shift.toml")
set_tests_properties(convergence.bullet_default convergence.bullet_legacy_moves convergence.sensitive_at_variant
  convergence.shift_without_sensitive convergence.under_relaxations PROPERTIES LABELS convergence)
selfright_timeout(180 convergence.bullet_default convergence.bullet_legacy_moves convergence.sensitive_at_variant
  convergence.shift_without_sensitive convergence.under_relaxations)
selfright_test(anchor_protocol_test LINK selfright_anchor selfright_bullet_anchor selfright_mujoco_anchor
  selfright_experiment SOURCES anchor/anchor_protocol_test.cpp)
selfright_test(physical_validity_test LINK selfright_anchor selfright_bullet_anchor
  selfright_mujoco_anchor selfright_experiment SOURCES anchor/physical_validity_test.cpp)
selfright_test(relaxation_test LINK selfright_anchor selfright_bullet_anchor selfright_mujoco_anchor
  selfright_experiment SOURCES anchor/relaxation_test.cpp)
# Figures and tables labelled from what ran, settings against settings, logs.
add_test(NAME cli.reports_say_what_ran COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/cli/reports_test.sh" ${SR}
  "${CMAKE_CURRENT_SOURCE_DIR}/cli/tiny.toml" "${CMAKE_CURRENT_BINARY_DIR}/reports_work")
selfright_timeout(300 cli.reports_say_what_ran)
# compare on any two folders: itself gives zero, different grids compare on what they share.
# Repeated attempts and measured trials from the command line (tests/cli/repeated_test.sh says what).
add_test(NAME cli.repeated_attempts COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/cli/repeated_test.sh" ${SR}
  "${PROJECT_SOURCE_DIR}/configs" "${PROJECT_SOURCE_DIR}/examples" "${CMAKE_CURRENT_BINARY_DIR}/repeated_work")
selfright_timeout(300 cli.repeated_attempts)
add_test(NAME cli.compare_any_two_folders COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/cli/compare_test.sh" ${SR}
  "${CMAKE_CURRENT_BINARY_DIR}/compare_work")
selfright_timeout(300 cli.compare_any_two_folders)
# docs/reference.md is generated from the config schema: the page and the code must agree.
add_test(NAME docs.reference_is_current COMMAND sh -c "\"$1\" check --reference | diff -u \"$2\" -"
  sh ${SR} "${PROJECT_SOURCE_DIR}/docs/reference.md")
add_test(NAME docs.columns_are_current COMMAND sh -c "\"$1\" check --columns | diff -u \"$2\" -"
  sh ${SR} "${PROJECT_SOURCE_DIR}/docs/columns.md")
# explain names a cause and the deciding term for the paper grid's later-stroke cell, text and JSON.
add_test(NAME cli.explain_names_cause_and_term COMMAND sh -c "\"$1\" explain --engine all \
--wing-amplitude-deg 72 --leg-amplitude-deg 50 --phase 0.25 | grep -q \
'^  confirmed by: with template.pivot_impulse_rule = paper_pivot the template succeeds like' && \
\"$1\" explain --wing-amplitude-deg 72 --leg-amplitude-deg 50 --phase 0.25 --json | jq -e \
'.cause == \"pivot_rule_while_opening\" and ([.comparisons[] | .pattern_cause == \"later_stroke\" \
and (.deciding_term | test(\"stroke\")) and (.confirmed_by | test(\"paper_pivot\"))] | all)'" sh ${SR})
add_test(NAME docs.explain_causes_are_current COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/cli/causes_doc_test.sh"
  ${SR} "${PROJECT_SOURCE_DIR}/docs/compare.md")
add_test(NAME docs.trial_schema_is_current
  COMMAND sh -c "\"$1\" check --trial-schema | diff -u \"$2\" -"
  sh ${SR} "${PROJECT_SOURCE_DIR}/docs/trial_json.md")

# The Python module (python/): its pytest tests against the CLI, and the example notebook run end
# to end with nbclient. Not under the sanitizers (a sanitized module cannot load into an
# unsanitized python3); skipped with the reason where pytest, pandas or nbclient is missing.
if(SELFRIGHT_BUILD_PYTHON AND NOT SELFRIGHT_SANITIZE)
  set(SELFRIGHT_PY_ENV "PYTHONPATH=${PROJECT_BINARY_DIR}/python" "SELFRIGHT_EXE=$<TARGET_FILE:selfright>"
    "SELFRIGHT_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  add_test(NAME python.api COMMAND sh -c "\"$1\" -c 'import pytest, pandas, numpy' 2>/dev/null || \
{ echo 'skipped: needs python3-pytest, python3-pandas, python3-numpy'; exit 77; }; \
exec \"$1\" -m pytest -q -p no:cacheprovider --basetemp=\"$3\" \"$2\""
    sh "${Python3_EXECUTABLE}" "${PROJECT_SOURCE_DIR}/python/tests" "${CMAKE_CURRENT_BINARY_DIR}/python_work")
  add_test(NAME python.notebook COMMAND sh -c "rm -rf \"$3\" && SELFRIGHT_NOTEBOOK_OUT=\"$3\" exec \"$1\" \"$2\" \
\"${PROJECT_SOURCE_DIR}/examples/fig7_and_friction.ipynb\""
    sh "${Python3_EXECUTABLE}" "${PROJECT_SOURCE_DIR}/examples/run_notebook.py" "${CMAKE_CURRENT_BINARY_DIR}/notebook_work")
  set_tests_properties(python.api python.notebook PROPERTIES LABELS python SKIP_RETURN_CODE 77
    ENVIRONMENT "${SELFRIGHT_PY_ENV}")
  selfright_timeout(600 python.api python.notebook)
endif()
