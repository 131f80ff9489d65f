# spa_solver, or with variant _portable its twin built without -march=native.
function(spa_add_solver variant)
  add_library(spa_solver${variant}
    params.cpp
    particles.cpp
    contact/hooke.cpp
    neighbor_list.cpp
    dem.cpp
    bed.cpp
    io/atomic_file.cpp
    io/file_lock.cpp
    io/binary_blocks.cpp
    io/checkpoint.cpp
    fluid/gas_phase.cpp
    fluid/pressure_solver.cpp
    drag/drag_model.cpp
    coupling/weights.cpp
    coupling/diffusion_filter.cpp
    coupling/fluctuation_relaxation.cpp
    coupling/cfd_dem.cpp
    spa/scaling.cpp
    cohesion/cohesion_model.cpp
  )
  target_include_directories(spa_solver${variant} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(spa_solver${variant} PUBLIC OpenMP::OpenMP_CXX Eigen3::Eigen)
endfunction()
spa_add_layer(spa_add_solver spa_solver)

# GCC 12 reports a false -Wmaybe-uninitialized inside its own AVX-512 intrinsics when it
# inlines Eigen's dense Cholesky with -march=native; nothing in our code is involved.
set_source_files_properties(fluid/pressure_solver.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
