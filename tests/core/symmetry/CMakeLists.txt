roombots_add_test(test_structural_graph SOURCES test_structural_graph.cpp LIBS roombots_core LABELS core)
roombots_add_test(test_automorphisms SOURCES test_automorphisms.cpp LIBS roombots_core LABELS core)
roombots_add_test(test_morphology SOURCES test_morphology.cpp LIBS roombots_core LABELS core)
roombots_add_test(test_cpg_design SOURCES test_cpg_design.cpp LIBS roombots_core LABELS core)
