gtamp_add_test(test_motion SOURCES test_motion_planner.cpp LIBS gtamp_motion TIMEOUT 180)
target_include_directories(test_motion PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../kinematics)
gtamp_add_test(test_trajectory_timing SOURCES test_trajectory_timing.cpp LIBS gtamp_motion TIMEOUT 60)
