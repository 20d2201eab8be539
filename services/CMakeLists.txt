add_subdirectory(predicates)
add_subdirectory(solver)
