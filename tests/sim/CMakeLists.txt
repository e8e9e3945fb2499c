roombots_add_test(test_ode_world SOURCES test_ode_world.cpp LIBS roombots_sim LABELS sim)
