cmake_minimum_required(VERSION 3.25)
project(spa_validate LANGUAGES CXX)

# Release unless told otherwise: the solver is the product, and a Debug DEM is 20x slower.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SPA_NATIVE "Tune for this machine's CPU (-march=native)" ON)
option(SPA_WERROR "Treat warnings as errors" OFF)
option(SPA_WITH_VTK "Read VTK XML and unstructured voidage fields with VTK (libvtk9-dev); off: legacy STRUCTURED_POINTS only" ON)

add_compile_options(-Wall -Wextra -Wpedantic)
# sqrt never sets errno, so the contact loop has no branch for it and GCC runs it a vector
# at a time (results unchanged: sqrt is correctly rounded either way).
add_compile_options(-fno-math-errno)
if(SPA_WERROR)
  add_compile_options(-Werror)
endif()
# -march=native on every target but the portable twins (target property SPA_PORTABLE).
if(SPA_NATIVE)
  add_compile_options("$<$<NOT:$<BOOL:$<TARGET_PROPERTY:SPA_PORTABLE>>>:-march=native>")
endif()

find_package(OpenMP REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
find_package(Boost REQUIRED COMPONENTS program_options)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
if(SPA_WITH_VTK)
  find_package(VTK 9 REQUIRED COMPONENTS CommonCore CommonDataModel IOLegacy IOXML FiltersCore)
endif()

# spa_add_layer(<adder> <library>): the layer's library, made by its folder's function
# adder(<variant>) as <library><variant>: once as itself (variant ""), and with SPA_NATIVE once
# more as its portable twin <library>_portable, built without -march=native.
function(spa_add_layer adder library)
  cmake_language(CALL ${adder} "")
  if(SPA_NATIVE)
    cmake_language(CALL ${adder} _portable)
    set_target_properties(${library}_portable PROPERTIES SPA_PORTABLE ON)
  endif()
endfunction()

# The layers, each linking only the one below: solver <- analysis <- studies <- reports <- app
# (tests/app/test_layers.cpp checks the #include lines against this order). With SPA_NATIVE,
# solver, analysis and studies are built a second time without it, as spa_<layer>_portable:
# the regression tier's stored numbers are a baseline x86-64 build's, the same bits on any
# x86-64 CPU, and the README's test command runs the tier from both (tests/CMakeLists.txt).
add_subdirectory(solver)
add_subdirectory(analysis)
add_subdirectory(studies)
add_subdirectory(reports)
add_subdirectory(app)

enable_testing()
add_subdirectory(tests)
