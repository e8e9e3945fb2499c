# tests that run the command-line tool as a user would
roombots_add_test(test_cli SOURCES test_cli.cpp LIBS Qt5::Core LABELS app)
add_dependencies(test_cli roombots)
roombots_add_test(test_cli_optimize SOURCES test_cli_optimize.cpp LIBS Qt5::Core LABELS app)
add_dependencies(test_cli_optimize roombots)
roombots_add_test(test_cli_sim SOURCES test_cli_sim.cpp LIBS Qt5::Core LABELS app)
add_dependencies(test_cli_sim roombots)
roombots_add_test(test_cli_export SOURCES test_cli_export.cpp LIBS Qt5::Core LABELS app)
add_dependencies(test_cli_export roombots)
