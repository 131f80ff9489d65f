include(GoogleTest)
add_executable(spa_tests
  unit/test_params.cpp
  unit/test_hooke.cpp
  unit/test_drag.cpp
  unit/test_weights.cpp
  unit/test_cohesion.cpp
  dem/test_collision.cpp
  dem/test_rolling.cpp
  dem/test_energy.cpp
  dem/test_static_bed.cpp
  dem/test_neighbors.cpp
  dem/test_checkpoint.cpp
  dem/test_input_errors.cpp
  dem/test_external_force.cpp
  dem/test_liquid_bridge.cpp
  fluid/test_gas_phase.cpp
  fluid/test_coupling.cpp
  spa/test_spa.cpp
  studies/test_settings.cpp
  studies/test_commands.cpp
  studies/test_runner.cpp
  studies/test_kill.cpp
  studies/test_progress.cpp
  studies/test_all_report.cpp
  analysis/test_umf.cpp
  analysis/test_mixing.cpp
  analysis/test_metrics.cpp
  analysis/test_vtk.cpp
  analysis/test_bubbles.cpp
  reports/test_plots.cpp
  reports/test_verdicts.cpp
  reports/test_study.cpp
)
target_link_libraries(spa_tests PRIVATE spa_studies spa_analysis spa_reports GTest::gtest_main)
target_include_directories(spa_tests SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(spa_tests PRIVATE opencv_core opencv_imgproc)
add_dependencies(spa_tests spa-validate)
target_compile_definitions(spa_tests PRIVATE SPA_CLI_PATH="$<TARGET_FILE:spa-validate>")
target_compile_definitions(spa_tests PRIVATE SPA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# One OpenMP thread per test: ctest -j runs tests side by side, and oversubscribed OpenMP
# barriers spin for whole time slices. Tests that compare thread counts set them inside.
gtest_discover_tests(spa_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT OMP_NUM_THREADS=1)

add_executable(bench bench/bench.cpp)
target_link_libraries(bench PRIVATE spa_solver spa_analysis Boost::program_options benchmark::benchmark)
set_target_properties(bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# The command line end to end: a small pour reports its bed; bad input is named.
add_test(NAME cli.demo_small_bed
         COMMAND spa-validate demo --n 300 --width 0.06 --height 0.1 --threads 1)
set_tests_properties(cli.demo_small_bed PROPERTIES
  PASS_REGULAR_EXPRESSION "packing fraction \\(2D\\) +0\\.[89][0-9]*.*coordination number")
add_test(NAME cli.demo_rejects_bad_restitution COMMAND spa-validate demo --e 1.5)
set_tests_properties(cli.demo_rejects_bad_restitution PROPERTIES
  PASS_REGULAR_EXPRESSION "e \\(restitution coefficient\\) = 1.5 is outside the allowed range \\(0, 1\\]")
add_test(NAME cli.list_shows_scenarios_and_models COMMAND spa-validate list)
set_tests_properties(cli.list_shows_scenarios_and_models PROPERTIES
  PASS_REGULAR_EXPRESSION "group_a_bubbling.*group_d_wet.*nightly.*paper.*smoke.*ergun_wen_yu.*di_felice.*liquid_bridge_mikami")
