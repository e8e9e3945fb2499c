# roombots_model: the robot design, kinematics, configuration files, edits
add_library(roombots_model STATIC
  module.h module.cpp
  robot_design.h robot_design.cpp
  kinematics.h kinematics.cpp
  config.h
  config_xml.h config_xml.cpp
  cpg_edit.h cpg_edit.cpp
  subtree.h subtree.cpp
  parameters.h parameters.cpp
)
roombots_layer(roombots_model core/model)
target_link_libraries(roombots_model PUBLIC roombots_cpg roombots_optim Eigen3::Eigen)
