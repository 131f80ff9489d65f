add_library(spa_studies settings.cpp scenario.cpp defluidization.cpp runner.cpp plan.cpp progress.cpp)
target_link_libraries(spa_studies PUBLIC spa_analysis)
target_compile_definitions(spa_studies PUBLIC SPA_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/studies/scenarios"
                                              SPA_PRESET_DIR="${PROJECT_SOURCE_DIR}/studies/presets")

# The revision stamped into meta.json and the report, refreshed at every build (not only
# at configure time), with -dirty for uncommitted changes.
add_custom_target(spa_revision
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${PROJECT_BINARY_DIR}/generated/spa_revision.hpp
          -P ${PROJECT_SOURCE_DIR}/cmake/revision.cmake
  BYPRODUCTS ${PROJECT_BINARY_DIR}/generated/spa_revision.hpp)
add_dependencies(spa_studies spa_revision)
target_include_directories(spa_studies PRIVATE ${PROJECT_BINARY_DIR}/generated)
