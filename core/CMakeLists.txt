# core: the robot model, kinematics and XML (model), CPG models (cpg), optimizers and their
# evaluation back-ends (optim), the optimizer-server protocol (net), the structure analysis
# and CPG design (symmetry), shared utilities (util). Qt Core and Network, Eigen and bliss:
# never QtGui, QtWidgets or a physics engine. One library per folder, linked as
#   util <- cpg <- model <- symmetry,   util <- optim <- net,   optim <- model
# (roombots_core is all of them).
add_subdirectory(util)
add_subdirectory(cpg)
add_subdirectory(model)
add_subdirectory(optim)
add_subdirectory(net)
add_subdirectory(symmetry)

add_library(roombots_core INTERFACE)
target_link_libraries(roombots_core INTERFACE roombots_util roombots_cpg roombots_model
  roombots_optim roombots_net roombots_symmetry)
