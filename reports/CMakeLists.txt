add_library(spa_reports study.cpp bands.cpp verdicts.cpp gnuplot.cpp particles_vtk.cpp plots.cpp report.cpp)
target_link_libraries(spa_reports PUBLIC spa_studies spa_analysis spa_solver)
target_compile_definitions(spa_reports PUBLIC SPA_REFERENCE_DIR="${PROJECT_SOURCE_DIR}/reference")
