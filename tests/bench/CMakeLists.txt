# benchmark programs: they print figures; speed is never asserted in a test.
# Run them by hand, e.g. ./build/tests/bench/bench_cpg
find_package(benchmark QUIET)
if(NOT benchmark_FOUND)
  message(STATUS "Google Benchmark not found: benchmarks not built")
  return()
endif()

# roombots_add_benchmark(NAME SOURCES ... LIBS ...)
function(roombots_add_benchmark name)
  cmake_parse_arguments(B "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${B_SOURCES})
  target_compile_options(${name} PRIVATE ${ROOMBOTS_WARNINGS})
  target_link_libraries(${name} PRIVATE ${B_LIBS} benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE ROOMBOTS_CONFIGS_DIR="${ROOMBOTS_CONFIGS_DIR}")
endfunction()

# one line per benchmark program
roombots_add_benchmark(bench_cpg SOURCES bench_cpg.cpp LIBS roombots_core)
roombots_add_benchmark(bench_optim SOURCES bench_optim.cpp LIBS roombots_core)
roombots_add_benchmark(bench_symmetry SOURCES bench_symmetry.cpp LIBS roombots_core)

# our optimizers side by side with pagmo2's, when it is installed (apt-get install libpagmo-dev)
find_package(Pagmo QUIET)
if(Pagmo_FOUND)
  add_executable(compare_pagmo compare_pagmo.cpp)
  target_link_libraries(compare_pagmo PRIVATE roombots_core Pagmo::pagmo)
else()
  message(STATUS "pagmo2 not found: compare_pagmo not built")
endif()

# simulation speed (plain programs printing figures)
add_executable(bench_sim bench_sim.cpp)
target_link_libraries(bench_sim PRIVATE roombots_sim)
target_compile_definitions(bench_sim PRIVATE ROOMBOTS_CONFIGS_DIR="${ROOMBOTS_CONFIGS_DIR}")
add_executable(sim_convergence sim_convergence.cpp)
target_link_libraries(sim_convergence PRIVATE roombots_sim)
target_compile_definitions(sim_convergence PRIVATE ROOMBOTS_CONFIGS_DIR="${ROOMBOTS_CONFIGS_DIR}")

# the exported MJCF in MuJoCo against our ODE simulation, when MuJoCo is installed
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
find_library(MUJOCO_LIBRARY mujoco)
if(MUJOCO_INCLUDE_DIR AND MUJOCO_LIBRARY)
  add_executable(bench_export_mujoco bench_export_mujoco.cpp)
  target_include_directories(bench_export_mujoco PRIVATE ${MUJOCO_INCLUDE_DIR})
  target_link_libraries(bench_export_mujoco PRIVATE roombots_sim ${MUJOCO_LIBRARY})
  target_compile_definitions(bench_export_mujoco PRIVATE ROOMBOTS_CONFIGS_DIR="${ROOMBOTS_CONFIGS_DIR}")
else()
  message(STATUS "MuJoCo not found: bench_export_mujoco not built")
endif()

# the studio's GUI-thread stalls while a simulation or an optimization runs
if(ROOMBOTS_BUILD_GUI)
  add_executable(bench_gui_stall bench_gui_stall.cpp)
  target_link_libraries(bench_gui_stall PRIVATE roombots_widgets)
  target_compile_definitions(bench_gui_stall PRIVATE ROOMBOTS_CONFIGS_DIR="${ROOMBOTS_CONFIGS_DIR}")
endif()
