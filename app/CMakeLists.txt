# the command-line tool: thin, every command lives in roombots_cli so tests can reach it
add_library(roombots_cli STATIC)
roombots_layer(roombots_cli app/cli)
target_link_libraries(roombots_cli PUBLIC roombots_sim roombots_symmetry)
target_sources(roombots_cli PRIVATE
  cli/commands.h cli/commands.cpp
  cli/cli_util.h cli/cli_util.cpp
  cli/cmd_validate.cpp
  cli/cmd_info.cpp
  cli/cmd_simulate.cpp
  cli/cmd_convergence.cpp
  cli/cmd_optimize.cpp
  cli/optimize_common.h cli/optimize_common.cpp
  cli/serve_common.h cli/serve_common.cpp
  cli/cmd_serve.cpp
  cli/cmd_work.cpp
  cli/cmd_analyze.cpp
  cli/cmd_design_cpg.cpp
  cli/cmd_learn.cpp
  cli/cmd_zoo.cpp
  cli/cmd_export.cpp
)
# the MPI back-end of `roombots optimize --mpi`, when the build has MPI
if(ROOMBOTS_HAVE_MPI)
  target_sources(roombots_cli PRIVATE cli/mpi_evaluator.h cli/mpi_evaluator.cpp)
  target_link_libraries(roombots_cli PUBLIC MPI::MPI_C)
  # the C API only (no MPI C++ bindings, which need their own library)
  target_compile_definitions(roombots_cli PRIVATE ROOMBOTS_HAVE_MPI OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
endif()
add_executable(roombots cli/main.cpp)
target_compile_definitions(roombots PRIVATE ROOMBOTS_VERSION="${PROJECT_VERSION}")
target_link_libraries(roombots PRIVATE roombots_cli)
target_compile_options(roombots PRIVATE ${ROOMBOTS_WARNINGS})
install(TARGETS roombots RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(ROOMBOTS_BUILD_GUI)
  add_executable(roombots-studio studio/main.cpp)
  target_link_libraries(roombots-studio PRIVATE roombots_widgets)
  target_compile_options(roombots-studio PRIVATE ${ROOMBOTS_WARNINGS})
  target_compile_definitions(roombots-studio PRIVATE ROOMBOTS_VERSION="${PROJECT_VERSION}")
  install(TARGETS roombots-studio RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
