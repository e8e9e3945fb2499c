# roombots_cpg: the CPG models (phase and Hopf oscillators), networks, gait templates
add_library(roombots_cpg STATIC
  network_spec.h
  model.h model.cpp
  model_registry.h model_registry.cpp
  neuron.h
  phase_oscillator.h phase_oscillator.cpp
  hopf_oscillator.h hopf_oscillator.cpp
  gait.h gait.cpp
  network.h network.cpp
  serialization.h serialization.cpp
  distributed_network.h distributed_network.cpp
  phase_locking.h phase_locking.cpp
)
roombots_layer(roombots_cpg core/cpg)
target_link_libraries(roombots_cpg PUBLIC roombots_util Eigen3::Eigen)
