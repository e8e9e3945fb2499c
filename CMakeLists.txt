cmake_minimum_required(VERSION 3.16)
project(RoombotsStudio VERSION 0.1.0 LANGUAGES CXX)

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

add_compile_options(-Wall -Wextra -Wpedantic)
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
if(ROOMBOTS_BUILD_GUI)
  find_package(Qt5 5.15 REQUIRED COMPONENTS Gui Widgets 3DCore 3DRender 3DExtras 3DInput Charts)
endif()

# a single definition so that every layer finds the DTD and the example configs
set(ROOMBOTS_RESOURCES_DIR ${PROJECT_SOURCE_DIR}/resources)
set(ROOMBOTS_CONFIGS_DIR ${PROJECT_SOURCE_DIR}/configs)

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
