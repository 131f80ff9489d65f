# The executables: the one place that may include every layer.
# The commands as a library, so the app tests call them in-process; main.cpp is the table.
add_library(spa_app STATIC cli.cpp threads.cpp command_study.cpp command_analysis.cpp command_report.cpp slurm.cpp)
target_link_libraries(spa_app PUBLIC spa_reports Boost::program_options)

add_executable(spa-validate main.cpp)
target_link_libraries(spa-validate PRIVATE spa_app)
target_include_directories(spa-validate SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
set_target_properties(spa-validate PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

add_executable(bench bench.cpp)
target_link_libraries(bench PRIVATE spa_studies Boost::program_options benchmark::benchmark)
set_target_properties(bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
