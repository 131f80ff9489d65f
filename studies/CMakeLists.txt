add_library(spa_studies settings.cpp scenario.cpp runner.cpp progress.cpp cli.cpp command_analysis.cpp)
target_link_libraries(spa_studies PUBLIC spa_solver spa_analysis Boost::program_options)

add_executable(spa-validate spa_validate.cpp)
target_link_libraries(spa-validate PRIVATE spa_studies)
target_compile_definitions(spa-validate PRIVATE SPA_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/studies/scenarios"
                                                 SPA_PRESET_DIR="${PROJECT_SOURCE_DIR}/studies/presets")
set_target_properties(spa-validate PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# The revision stamped into meta.json (as of configure time).
execute_process(COMMAND git rev-parse --short HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE SPA_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT SPA_GIT_REVISION)
  set(SPA_GIT_REVISION unknown)
endif()
set_source_files_properties(runner.cpp PROPERTIES COMPILE_DEFINITIONS SPA_GIT_REVISION="${SPA_GIT_REVISION}")
