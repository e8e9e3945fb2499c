# sources of core/optim: ask/tell optimizers, evaluation back-ends, checkpoints, logs
target_sources(roombots_core PRIVATE
  random.h random.cpp
  parameter_space.h parameter_space.cpp
  settings.h settings.cpp
  evaluation.h
  of_calculator.h of_calculator.cpp
  optimizer.h optimizer.cpp
  random_search.h random_search.cpp
  pso.h pso.cpp
  cmaes.h cmaes.cpp
  powell.h powell.cpp
  factory.h factory.cpp
  checkpoint.h checkpoint.cpp
  evaluator.h evaluator.cpp
  thread_pool_evaluator.h thread_pool_evaluator.cpp
  run.h run.cpp
  optimization_log.h optimization_log.cpp
  test_functions.h test_functions.cpp
)
