# tests of core/cpg
foreach(t phase_oscillator hopf_oscillator gait network serialization feedback distributed)
  roombots_add_test(test_cpg_${t} SOURCES test_cpg_${t}.cpp cpg_test_util.h LIBS roombots_core LABELS core)
endforeach()
