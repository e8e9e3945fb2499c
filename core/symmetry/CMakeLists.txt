target_sources(roombots_core PRIVATE
  structural_graph.h structural_graph.cpp
  automorphisms.h automorphisms.cpp
  morphology.h morphology.cpp
  analysis.h analysis.cpp
  cpg_design.h cpg_design.cpp
  mirror.h mirror.cpp
)
