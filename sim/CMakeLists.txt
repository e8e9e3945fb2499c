# roombots_sim: the physics (ODE and MuJoCo) of a robot model. Knows no GUI.
add_library(roombots_sim STATIC)
roombots_layer(roombots_sim sim)
target_link_libraries(roombots_sim PUBLIC roombots_model roombots_optim roombots_net
  roombots_symmetry PkgConfig::ODE roombots_mujoco)
target_sources(roombots_sim PRIVATE
  ode_thread.h ode_thread.cpp
  part_geometry.h part_geometry.cpp
  roombot_geom.h roombot_geom.cpp
  physics_model.h physics_model.cpp
  physics_world.h
  ode_world.h ode_world.cpp ode_engine.cpp
  mujoco_model.h mujoco_model.cpp mujoco_engine.cpp
  warm_start.h warm_start.cpp
  simulation.h simulation.cpp
  physics_checks.h physics_checks.cpp
  gait_evaluation.h gait_evaluation.cpp
  convergence.h convergence.cpp
  convergence_job.h convergence_job.cpp
  optimization_session.h optimization_session.cpp
  learning.h learning.cpp
  zoo.h zoo.cpp
  online_learning.h online_learning.cpp
  remote_worker.h remote_worker.cpp
  remote_run.h remote_run.cpp
)
# exporters: Webots world, URDF, MJCF (sim/export/)
target_sources(roombots_sim PRIVATE
  export/exporters.h export/exporters.cpp
  export/export_wbt.cpp export/export_urdf.cpp export/export_mjcf.cpp
)
