add_library(spa_reports quantities.cpp bands.cpp verdicts.cpp change.cpp sensitivity.cpp findings.cpp mesh_effect.cpp gnuplot.cpp plots.cpp report.cpp history.cpp)
target_link_libraries(spa_reports PUBLIC spa_studies)
target_compile_definitions(spa_reports PUBLIC SPA_REFERENCE_DIR="${PROJECT_SOURCE_DIR}/reference")
