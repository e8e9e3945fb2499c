# roombots_optim: ask/tell optimizers, evaluation back-ends, checkpoints, logs
add_library(roombots_optim STATIC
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
roombots_layer(roombots_optim core/optim)
target_link_libraries(roombots_optim PUBLIC roombots_util Eigen3::Eigen)
