# sources of core/cpg
target_sources(roombots_core PRIVATE
  network_spec.h
  model.h model.cpp
  model_registry.h model_registry.cpp
  neuron.h
  phase_oscillator.h phase_oscillator.cpp
  hopf_oscillator.h hopf_oscillator.cpp
  gait.h gait.cpp
  network.h network.cpp
  serialization.h serialization.cpp
)
