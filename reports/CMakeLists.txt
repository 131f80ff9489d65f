add_library(spa_reports gnuplot.cpp particles_vtk.cpp plots.cpp)
target_link_libraries(spa_reports PUBLIC spa_analysis spa_solver)
