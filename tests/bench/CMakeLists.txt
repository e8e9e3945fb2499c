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
  target_link_libraries(${name} PRIVATE ${B_LIBS} benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE ROOMBOTS_CONFIGS_DIR="${ROOMBOTS_CONFIGS_DIR}")
endfunction()

# one line per benchmark program
roombots_add_benchmark(bench_cpg SOURCES bench_cpg.cpp LIBS roombots_core)
