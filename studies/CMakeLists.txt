# The revision stamped into meta.json and the report, refreshed at every build (not only
# at configure time), with -dirty for uncommitted changes.
add_custom_target(spa_revision
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${PROJECT_BINARY_DIR}/generated/spa_revision.hpp
          -P ${PROJECT_SOURCE_DIR}/cmake/revision.cmake
  BYPRODUCTS ${PROJECT_BINARY_DIR}/generated/spa_revision.hpp)

# spa_studies, or with variant _portable its twin built without -march=native.
function(spa_add_studies variant)
  add_library(spa_studies${variant} settings.cpp scenario.cpp defluidization.cpp runner.cpp plan.cpp progress.cpp)
  target_link_libraries(spa_studies${variant} PUBLIC spa_analysis${variant})
  target_compile_definitions(spa_studies${variant} PUBLIC SPA_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/studies/scenarios"
                                                          SPA_PRESET_DIR="${PROJECT_SOURCE_DIR}/studies/presets")
  add_dependencies(spa_studies${variant} spa_revision)
  target_include_directories(spa_studies${variant} PRIVATE ${PROJECT_BINARY_DIR}/generated)
endfunction()
spa_add_layer(spa_add_studies spa_studies)
