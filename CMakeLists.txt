cmake_minimum_required(VERSION 3.16)
project(RoombotsStudio VERSION 0.2.0 LANGUAGES CXX
  DESCRIPTION "Assemble Roombots modular robots, design their CPG, simulate and optimize their gaits")
include(GNUInstallDirs)

# build options
option(ROOMBOTS_BUILD_GUI "Build the widgets library and roombots-studio" ON)
option(ROOMBOTS_BUILD_TESTS "Build the Qt Test executables" ON)
option(ROOMBOTS_BUILD_BENCHMARKS "Build the benchmark programs" ON)
option(ROOMBOTS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# ccache when present: a rebuild after a clean clone costs seconds, not minutes
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

# the warnings every target of the project compiles with (roombots_layer, roombots_add_test);
# ROOMBOTS_WERROR makes them errors (CI)
option(ROOMBOTS_WERROR "Treat the project's warnings as errors" OFF)
set(ROOMBOTS_WARNINGS -Wall -Wextra -Wpedantic -Wshadow)
if(ROOMBOTS_WERROR)
  list(APPEND ROOMBOTS_WARNINGS -Werror)
endif()
if(ROOMBOTS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

set(CMAKE_AUTOMOC ON)
find_package(Qt5 5.15 REQUIRED COMPONENTS Core Xml Network Test)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(BLISS REQUIRED IMPORTED_TARGET libbliss-cxx)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
# MuJoCo, the second engine (libmujoco-dev; its CMake package names a directory it lacks)
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)
find_library(MUJOCO_LIBRARY mujoco REQUIRED)
add_library(roombots_mujoco INTERFACE)
target_include_directories(roombots_mujoco SYSTEM INTERFACE ${MUJOCO_INCLUDE_DIR})
target_link_libraries(roombots_mujoco INTERFACE ${MUJOCO_LIBRARY})
if(ROOMBOTS_BUILD_GUI)
  find_package(Qt5 5.15 REQUIRED COMPONENTS Gui Widgets 3DCore 3DRender 3DExtras 3DInput Charts)
endif()

# MPI for `roombots optimize --mpi` (cluster runs; app/cli only, never core): AUTO builds it
# when an MPI (Open MPI from Debian: libopenmpi-dev) is found, ON requires it, OFF leaves it out
set(ROOMBOTS_WITH_MPI AUTO CACHE STRING "Build the MPI evaluation back-end: AUTO, ON or OFF")
set_property(CACHE ROOMBOTS_WITH_MPI PROPERTY STRINGS AUTO ON OFF)
set(ROOMBOTS_HAVE_MPI OFF)
if(ROOMBOTS_WITH_MPI STREQUAL "ON")
  enable_language(C)
  find_package(MPI REQUIRED COMPONENTS C)
  set(ROOMBOTS_HAVE_MPI ON)
elseif(ROOMBOTS_WITH_MPI STREQUAL "AUTO")
  include(CheckLanguage)
  check_language(C)
  if(CMAKE_C_COMPILER)
    enable_language(C)
    find_package(MPI COMPONENTS C)
  endif()
  if(MPI_C_FOUND)
    set(ROOMBOTS_HAVE_MPI ON)
  endif()
elseif(NOT ROOMBOTS_WITH_MPI STREQUAL "OFF")
  message(FATAL_ERROR "ROOMBOTS_WITH_MPI must be AUTO, ON or OFF, got '${ROOMBOTS_WITH_MPI}'")
endif()
message(STATUS "MPI support (roombots optimize --mpi): ${ROOMBOTS_HAVE_MPI}")

# roombots_layer(TARGET FOLDER): TARGET's headers are included as "FOLDER/name.h", by TARGET and
# by what links it, and by nothing else: its include root is a folder of the build tree that
# holds a link to FOLDER alone. So a layer that includes a header of a layer it does not link
# (core reaching sim, sim reaching widgets, model reaching net) fails to compile, and the
# dependencies between the libraries are the layering.
function(roombots_layer target folder)
  set(root ${PROJECT_BINARY_DIR}/include/${target})
  get_filename_component(parent ${root}/${folder} DIRECTORY)
  file(MAKE_DIRECTORY ${parent})
  if(NOT EXISTS ${root}/${folder})
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${folder} ${root}/${folder} SYMBOLIC)
  endif()
  target_include_directories(${target} PUBLIC ${root})
  target_compile_options(${target} PRIVATE ${ROOMBOTS_WARNINGS})
endfunction()

# a single definition so that every layer finds the DTD and the example configs
set(ROOMBOTS_RESOURCES_DIR ${PROJECT_SOURCE_DIR}/resources)
set(ROOMBOTS_CONFIGS_DIR ${PROJECT_SOURCE_DIR}/configs)
# installed: PREFIX/share/roombots-studio (core/util/data_files.h finds it from PREFIX/bin)
set(ROOMBOTS_DATA_INSTALL_DIR ${CMAKE_INSTALL_DATADIR}/roombots-studio)

add_subdirectory(core)
add_subdirectory(sim)
if(ROOMBOTS_BUILD_GUI)
  add_subdirectory(widgets)
endif()
add_subdirectory(app)

if(ROOMBOTS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# what `cmake --install` puts in place besides the programs (app/CMakeLists.txt)
install(FILES resources/roombot_config.dtd resources/catalog.xml
  DESTINATION ${ROOMBOTS_DATA_INSTALL_DIR})
install(DIRECTORY configs/ DESTINATION ${ROOMBOTS_DATA_INSTALL_DIR}/configs
  FILES_MATCHING PATTERN "*.xml" PATTERN "*.dtd")
install(FILES README.md LICENSE DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/roombots-studio)
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/roombots-studio/docs)
if(ROOMBOTS_BUILD_GUI)
  install(FILES resources/roombots-studio.desktop
    DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
  install(FILES resources/roombots-studio.svg
    DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps)
endif()

# a Debian package: cpack -G DEB in the build folder (Depends from the linked libraries)
set(CPACK_PACKAGE_NAME roombots-studio)
set(CPACK_PACKAGE_VENDOR "The Roombots Studio developers")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_RESOURCE_FILE_LICENSE ${PROJECT_SOURCE_DIR}/LICENSE)
set(CPACK_GENERATOR DEB)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "The Roombots Studio developers <roombots-studio@localhost>")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION
  "Roombots Studio: a desktop application (roombots-studio) and a command-line tool
(roombots) to assemble Roombots modular robots, give them a Central Pattern Generator,
simulate them in ODE and learn their gaits by optimization, locally, with an optimizer
server and remote workers, or on MPI.")
include(CPack)
