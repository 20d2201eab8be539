gtamp_add_test(test_collision SOURCES test_collision_world.cpp LIBS gtamp_collision TIMEOUT 120)
target_include_directories(test_collision PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../kinematics)
