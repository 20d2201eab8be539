gtamp_add_test(test_collision SOURCES test_collision_world.cpp LIBS gtamp_collision TIMEOUT 120)
target_include_directories(test_collision PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../kinematics)
gtamp_add_test(test_mesh_collision SOURCES test_mesh_collision.cpp LIBS gtamp_collision TIMEOUT 120)
