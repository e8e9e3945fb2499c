roombots_add_test(test_part_geometry SOURCES test_part_geometry.cpp LIBS roombots_sim LABELS sim)
roombots_add_test(test_simulation SOURCES test_simulation.cpp LIBS roombots_sim LABELS sim)
roombots_add_test(test_gait_evaluation SOURCES test_gait_evaluation.cpp LIBS roombots_sim LABELS sim)
