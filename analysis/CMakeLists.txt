# Analysis turns files into numbers, whatever solver wrote them: the file formats (CSV, INI,
# JSON, VTK grids and particles, the run folder), u_mf, mixing, bubbles, comparison metrics,
# correlations and the analysis of a finished study. It uses the solver library only for
# its checked-parameter errors, constants and the particle arrays it writes.

# spa_analysis, or with variant _portable its twin built without -march=native.
function(spa_add_analysis variant)
  add_library(spa_analysis${variant}
    csv.cpp
    ini.cpp
    json.cpp
    umf.cpp
    holds.cpp
    mixing.cpp
    metrics.cpp
    seed_statistics.cpp
    vtk.cpp
    vtk_particles.cpp
    bubbles.cpp
    run_record.cpp
    study.cpp
  )
  target_include_directories(spa_analysis${variant} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(spa_analysis${variant} PUBLIC spa_solver${variant}
                        PRIVATE Boost::program_options nlohmann_json::nlohmann_json opencv_core opencv_imgproc)
  # OpenCV 4.6's headers trip -Wpedantic/-Wdeprecated-enum under C++20; they are not ours.
  target_include_directories(spa_analysis${variant} SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  # Other solvers' fields through VTK's own readers, or legacy STRUCTURED_POINTS alone.
  if(SPA_WITH_VTK)
    target_sources(spa_analysis${variant} PRIVATE vtk_foreign.cpp)
    target_link_libraries(spa_analysis${variant} PRIVATE VTK::CommonCore VTK::CommonDataModel VTK::IOLegacy VTK::IOXML VTK::FiltersCore)
  else()
    target_sources(spa_analysis${variant} PRIVATE vtk_foreign_none.cpp)
  endif()
endfunction()
spa_add_layer(spa_add_analysis spa_analysis)
