include(GoogleTest)

# One test executable per layer, each linking only that layer (and, through it, the layers
# below): a test of the solver cannot lean on the analysis, and so on up.
#   spa_add_layer_tests(<name> <library> <sources>...)
function(spa_add_layer_tests name library)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE ${library} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE SPA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # One OpenMP thread per test: ctest -j runs tests side by side, and oversubscribed OpenMP
  # barriers spin for whole time slices. Tests that compare thread counts set them inside.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT OMP_NUM_THREADS=1)
endfunction()

spa_add_layer_tests(spa_solver_tests spa_solver
  solver/unit/test_params.cpp
  solver/unit/test_hooke.cpp
  solver/unit/test_drag.cpp
  solver/unit/test_weights.cpp
  solver/unit/test_diffusion_filter.cpp
  solver/unit/test_cohesion.cpp
  solver/dem/test_collision.cpp
  solver/dem/test_rolling.cpp
  solver/dem/test_energy.cpp
  solver/dem/test_static_bed.cpp
  solver/dem/test_neighbors.cpp
  solver/dem/test_checkpoint.cpp
  solver/dem/test_input_errors.cpp
  solver/dem/test_external_force.cpp
  solver/dem/test_liquid_bridge.cpp
  solver/dem/test_force_pass.cpp
  solver/fluid/test_gas_phase.cpp
  solver/fluid/test_coupling.cpp
  solver/fluid/test_fluctuation_relaxation.cpp
  solver/fluid/test_pressure_solver.cpp
  solver/spa/test_spa.cpp
)

spa_add_layer_tests(spa_analysis_tests spa_analysis
  analysis/test_umf.cpp
  analysis/test_holds.cpp
  analysis/test_mixing.cpp
  analysis/test_metrics.cpp
  analysis/test_seed_statistics.cpp
  analysis/test_vtk.cpp
  analysis/test_bubbles.cpp
  analysis/test_study.cpp
  analysis/test_run_record.cpp
)
# The bubble tests draw synthetic fields with OpenCV.
target_include_directories(spa_analysis_tests SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(spa_analysis_tests PRIVATE opencv_core opencv_imgproc)
# Other solvers' formats, written by VTK's own writers (only in a build with VTK).
if(SPA_WITH_VTK)
  target_sources(spa_analysis_tests PRIVATE analysis/test_vtk_foreign.cpp)
  target_link_libraries(spa_analysis_tests PRIVATE VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
endif()

spa_add_layer_tests(spa_studies_tests spa_studies
  studies/test_settings.cpp
  studies/test_runner.cpp
  studies/test_defluidization.cpp
  studies/test_progress.cpp
  studies/test_plan.cpp
)

# The regression tier (as ../shared/STYLE.md's three tiers): tiny fixed runs against stored
# numbers with a stated epsilon. It runs the study runner, so it links the studies layer.
# Its numbers are a baseline x86-64 build's, checked bit for bit where the build is one
# (SPA_REGRESSION_PORTABLE) and against bands elsewhere (regression/test_regression.cpp says
# why). With SPA_NATIVE it also runs from the layers' portable twins, as portable.Regression.*:
# built by the same `cmake --build` (about 2 minutes of compiling on 2 cores), they cost the
# suite only their 3 s of runs, where a test that configured and built a second tree would
# add a configure and that build to the suite's time.
spa_add_layer_tests(spa_regression_tests spa_studies regression/test_regression.cpp)
target_compile_definitions(spa_regression_tests PRIVATE SPA_REGRESSION_PORTABLE=$<NOT:$<BOOL:${SPA_NATIVE}>>)
if(SPA_NATIVE)
  add_executable(spa_regression_tests_portable regression/test_regression.cpp)
  set_target_properties(spa_regression_tests_portable PROPERTIES SPA_PORTABLE ON)
  target_link_libraries(spa_regression_tests_portable PRIVATE spa_studies_portable GTest::gtest_main)
  target_compile_definitions(spa_regression_tests_portable PRIVATE SPA_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SPA_REGRESSION_PORTABLE=1)
  gtest_discover_tests(spa_regression_tests_portable TEST_PREFIX portable. DISCOVERY_TIMEOUT 60
                       PROPERTIES ENVIRONMENT OMP_NUM_THREADS=1)
endif()

spa_add_layer_tests(spa_reports_tests spa_reports
  reports/test_plots.cpp
  reports/test_verdicts.cpp
  reports/test_seed_verdicts.cpp
  reports/test_change.cpp
  reports/test_mesh_effect.cpp
  reports/test_controls.cpp
  reports/test_findings.cpp
  reports/test_history.cpp
)

# The app: the commands called in-process, the executable spawned as a user would, and the
# layer order of every source file.
spa_add_layer_tests(spa_app_tests spa_app
  app/test_commands.cpp
  app/test_threads.cpp
  app/test_kill.cpp
  app/test_all_report.cpp
  app/test_layers.cpp
  app/test_slurm.cpp
)
add_dependencies(spa_app_tests spa-validate)
target_compile_definitions(spa_app_tests PRIVATE SPA_CLI_PATH="$<TARGET_FILE:spa-validate>")

# The matrix on a real Slurm: a private one-node cluster that the test starts and stops
# under a temporary folder (scripts/slurm-local.sh; needs root and install-deps.sh's
# slurm-wlm and munge), about 2 minutes.
add_test(NAME slurm.matrix_on_a_private_cluster
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/test_slurm_cluster.sh $<TARGET_FILE:spa-validate> ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm.matrix_on_a_private_cluster PROPERTIES LABELS slurm TIMEOUT 900)

# The smoke report in headless chromium (install-deps.sh installs it): images decode, a
# grid cell per verdict, every link has its target, under 10 MB. About 30 s.
add_test(NAME browser.smoke_report_renders
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/reports/test_report_in_browser.sh $<TARGET_FILE:spa-validate>)
set_tests_properties(browser.smoke_report_renders PROPERTIES LABELS browser TIMEOUT 600)

# CI runs the README's test command word for word, and it fails a run with no tests.
add_test(NAME ci.runs_the_readme_test_command
         COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/ci_command_test.cmake)

# The command line end to end: a small pour reports its bed; bad input is named. Each also
# checks the exit status (a crash after printing the expected line must fail).
add_test(NAME bench.writes_the_lammps_comparison_input
         COMMAND ${CMAKE_COMMAND} -DBENCH=$<TARGET_FILE:bench> -DWORK=${CMAKE_CURRENT_BINARY_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/app/bench_lammps_test.cmake)
add_test(NAME bench.times_the_rows_asked_for
         COMMAND ${CMAKE_COMMAND} -DBENCH=$<TARGET_FILE:bench> -DWORK=${CMAKE_CURRENT_BINARY_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/app/bench_rows_test.cmake)

function(spa_add_cli_test name status regex)
  add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:spa-validate> "-DARGS=${ARGN}"
                                -DSTATUS=${status} "-DREGEX=${regex}" -P ${CMAKE_CURRENT_SOURCE_DIR}/app/cli_test.cmake)
endfunction()
spa_add_cli_test(cli.demo_small_bed 0 "packing fraction \\(2D\\) +0\\.[89][0-9]*.*coordination number"
                 demo --n 300 --width 0.06 --height 0.1 --threads 1)
spa_add_cli_test(cli.demo_rejects_bad_restitution 2
                 "e \\(restitution coefficient\\) = 1.5 is outside the allowed range \\(0, 1\\]" demo --e 1.5)
spa_add_cli_test(cli.version_names_the_build_and_libraries 0 "spa-validate [0-9a-f]+.*Eigen 3\\.[0-9.]+, OpenCV 4\\.[0-9.]+, Boost 1\\.[0-9.]+" --version)
spa_add_cli_test(cli.list_shows_scenarios_and_models 0
                 "group_a_bubbling.*group_d_wet.*nightly.*paper.*smoke.*ergun_wen_yu.*di_felice.*liquid_bridge_mikami" list)
spa_add_cli_test(cli.all_refuses_a_scenario_the_folder_lacks 2
                 "no scenario 'group_d_dryy' in .*; known: group_a_bubbling, group_a_homogeneous, group_d_dry, group_d_wet"
                 all --preset smoke --scenarios group_d_dryy --out cli_unused)
spa_add_cli_test(cli.all_refuses_a_magnification_off_the_ladder 2
                 "--magnifications: '2' is not a magnification of the ladder 1, 3, 6" all --preset smoke --magnifications 2 --out cli_unused)
spa_add_cli_test(cli.report_refuses_an_unknown_preset 2 "no preset 'nope'" report /nonexistent --preset nope)
spa_add_cli_test(cli.findings_refuses_an_unknown_preset 2 "no preset 'nope'" findings /nonexistent --preset nope)
spa_add_cli_test(cli.list_refuses_a_missing_scenario_folder 2 "--scenarios: folder '/nonexistent' does not exist \\(the shipped scenarios are in .*studies/scenarios\\)" list --scenarios /nonexistent)
spa_add_cli_test(cli.list_shows_the_study_presets 0 "bandwidth-wide +the averaging study.*mesh-fine +the mesh study.*paper-width.*spring-2 .*wide +the width study" list)
spa_add_cli_test(cli.findings_needs_a_results_folder 2 "give one or more results folders" findings)
spa_add_cli_test(cli.history_needs_a_results_folder 2 "give one or more results folders" history)
spa_add_cli_test(cli.history_refuses_a_folder_without_sets 2
                 "cli_no_history: neither a results folder with report/verdicts.json nor a folder of them"
                 history cli_no_history --out cli_history_unused)
spa_add_cli_test(cli.plan_lists_the_smoke_matrix 0
                 "group_d_wet/naive_m6_seed1 +75 +[0-9.e+]+ +~[0-9]+s +not started.*20 runs, 0 complete, 0 running; .* of work left on 1 thread\\(s\\) per run, about .* with 2 jobs at a time; pours not counted"
                 plan --preset smoke --controls naive --threads 1 --jobs 2 --out cli_plan_unused)
# No preset is a choice to make, not the paper's weeks: each command that starts a matrix
# refuses and lists every preset with its estimate.
set(preset_menu "give --preset: .*nightly +44 runs, [0-9]+h.*paper +12 runs, [0-9]+h.*smoke +12 runs, [0-9]+s")
spa_add_cli_test(cli.all_needs_a_preset_and_lists_them_with_their_cost 2 "${preset_menu}" all --out cli_unused)
spa_add_cli_test(cli.plan_needs_a_preset_and_lists_them_with_their_cost 2 "${preset_menu}" plan --out cli_unused)
spa_add_cli_test(cli.submit_needs_a_preset_and_lists_them_with_their_cost 2 "${preset_menu}"
                 submit --engine slurm --out cli_unused --dry-run)
spa_add_cli_test(cli.usage_lists_every_preset 0
                 "presets \\(--preset of all, plan and submit.*\n +bandwidth-wide mesh-fine nightly paper paper-width smoke spring-2 spring-20 stepped wide\n"
                 --help)
foreach(command demo list run all plan submit status report compare history findings umf bubbles mixing metrics)
  spa_add_cli_test(cli.${command}_help_gives_an_example_and_the_exit_statuses 0
                   "example:\n  spa-validate ${command}[^\n]*\nexit status: 0" ${command} --help)
endforeach()
spa_add_cli_test(cli.status_needs_a_results_folder_of_all 2 "cli_no_results has no study.json: not a results folder"
                 status cli_no_results)
spa_add_cli_test(cli.submit_dry_run_prints_the_arrays_and_the_report_after_them 0
                 "m1_1h.sbatch \\(4 tasks\\).*#SBATCH --cpus-per-task=16.*#SBATCH --mem=[0-9]+M.*--grid-m 6.*m6_1h.sbatch.*sbatch --parsable --dependency=afterany:<m1_1h>:<m3_1h>:<m6_1h> .*report.sbatch.*dry run: 12 runs to submit, 0 complete; nothing submitted"
                 submit --engine slurm --preset smoke --out cli_submit_unused --dry-run)
spa_add_cli_test(cli.submit_needs_an_engine 2 "--engine: give slurm" submit --preset smoke --out cli_submit_unused)
spa_add_cli_test(cli.report_refuses_a_missing_mesh_study 2
                 "--mesh: results folder 'cli_no_mesh' does not exist" report cli_no_results --mesh cli_no_mesh)
spa_add_cli_test(cli.all_refuses_a_missing_mesh_study 2
                 "--mesh: results folder 'cli_no_mesh' does not exist" all --preset smoke --mesh cli_no_mesh --out cli_unused)
