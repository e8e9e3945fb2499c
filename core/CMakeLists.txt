# roombots_core: robot model, kinematics, XML, CPG, optimizers, symmetry, protocol.
# Qt Core/Xml/Network, Eigen and bliss only: never QtGui, QtWidgets or ODE.
add_library(roombots_core STATIC)
target_include_directories(roombots_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(roombots_core PUBLIC Qt5::Core Qt5::Xml Qt5::Network Eigen3::Eigen PRIVATE PkgConfig::BLISS)

# each subsystem lists its own sources
add_subdirectory(util)
# the source tree: where an uninstalled build finds its examples and the DTD (a source
# property of this folder, where the target is made)
set_property(SOURCE util/data_files.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  ROOMBOTS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_subdirectory(model)
add_subdirectory(cpg)
add_subdirectory(optim)
add_subdirectory(net)
add_subdirectory(symmetry)
