add_subdirectory(predicates)
add_subdirectory(solver)
add_subdirectory(grounding)
add_subdirectory(master)
