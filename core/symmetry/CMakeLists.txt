# roombots_symmetry: the structure analysis (bliss) and the CPG designed from it
add_library(roombots_symmetry STATIC
  structural_graph.h structural_graph.cpp
  automorphisms.h automorphisms.cpp
  morphology.h morphology.cpp
  analysis.h analysis.cpp
  cpg_design.h cpg_design.cpp
  mirror.h mirror.cpp
)
roombots_layer(roombots_symmetry core/symmetry)
target_link_libraries(roombots_symmetry PUBLIC roombots_model PRIVATE PkgConfig::BLISS)
