target_sources(roombots_core PRIVATE
  module.h module.cpp
  robot_design.h robot_design.cpp
  kinematics.h kinematics.cpp
  config.h config.cpp
  config_xml.h config_xml.cpp
  cpg_edit.h cpg_edit.cpp
  subtree.h subtree.cpp
)
