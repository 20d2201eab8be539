# The planning core: one library per layer, no DDS anywhere below this folder.
add_subdirectory(core)
add_subdirectory(kinematics)
add_subdirectory(collision)
add_subdirectory(motion)
add_subdirectory(problem)
add_subdirectory(manipulation)
add_subdirectory(validator)
add_subdirectory(execution)
