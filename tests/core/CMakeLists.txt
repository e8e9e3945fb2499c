add_subdirectory(model)
add_subdirectory(cpg)
add_subdirectory(optim)
add_subdirectory(symmetry)
