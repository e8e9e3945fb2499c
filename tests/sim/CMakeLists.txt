roombots_add_test(test_part_geometry SOURCES test_part_geometry.cpp LIBS roombots_sim LABELS sim)
# (under the sanitizers its step studies take minutes)
roombots_add_test(test_simulation SOURCES test_simulation.cpp LIBS roombots_sim LABELS sim slow
  TIMEOUT 900)
roombots_add_test(test_warm_start SOURCES test_warm_start.cpp LIBS roombots_sim LABELS sim)
roombots_add_test(test_gait_evaluation SOURCES test_gait_evaluation.cpp LIBS roombots_sim LABELS sim)
roombots_add_test(test_learning SOURCES test_learning.cpp
  LIBS roombots_sim roombots_test_support LABELS sim)
roombots_add_test(test_distributed_cpg SOURCES test_distributed_cpg.cpp
  LIBS roombots_sim roombots_test_support LABELS sim)
# the analytic physics cases in both engines
roombots_add_test(test_physics_checks SOURCES test_physics_checks.cpp
  LIBS roombots_sim roombots_test_support roombots_mujoco LABELS sim slow)
# the MuJoCo engine
roombots_add_test(test_mujoco_engine SOURCES test_mujoco_engine.cpp
  LIBS roombots_sim roombots_test_support Qt5::Xml LABELS sim)
# exporters, and the MJCF loaded by MuJoCo
roombots_add_test(test_export SOURCES test_export.cpp LIBS roombots_sim Qt5::Xml LABELS sim)
roombots_add_test(test_export_mujoco SOURCES test_export_mujoco.cpp
  LIBS roombots_sim roombots_mujoco LABELS sim)
roombots_add_test(test_optimization_session SOURCES test_optimization_session.cpp LIBS roombots_sim LABELS sim)
# the golden trajectories: any change of the physics changes their hashes
roombots_add_test(test_golden SOURCES test_golden.cpp LIBS roombots_sim LABELS sim)
# every shipped gait holds the phase relations its CPG declares (a whole run of each example:
# not run under the sanitizers)
roombots_add_test(test_shipped_gaits SOURCES test_shipped_gaits.cpp
  LIBS roombots_sim roombots_test_support LABELS configs slow)
