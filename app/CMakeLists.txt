# the command-line tool: thin, every command lives in roombots_cli so tests can reach it
add_library(roombots_cli STATIC)
target_include_directories(roombots_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(roombots_cli PUBLIC roombots_core roombots_sim)
target_sources(roombots_cli PRIVATE
  cli/commands.h cli/commands.cpp
  cli/cli_util.h cli/cli_util.cpp
  cli/cmd_validate.cpp
  cli/cmd_info.cpp
  cli/cmd_simulate.cpp
  cli/cmd_optimize.cpp
  cli/optimize_common.h cli/optimize_common.cpp
  cli/cmd_serve.cpp
  cli/cmd_work.cpp
  cli/cmd_analyze.cpp
  cli/cmd_design_cpg.cpp
  cli/cmd_export.cpp
)
add_executable(roombots cli/main.cpp)
target_compile_definitions(roombots PRIVATE ROOMBOTS_VERSION="${PROJECT_VERSION}")
target_link_libraries(roombots PRIVATE roombots_cli)

if(ROOMBOTS_BUILD_GUI)
  add_executable(roombots-studio studio/main.cpp)
  target_link_libraries(roombots-studio PRIVATE roombots_widgets)
endif()
