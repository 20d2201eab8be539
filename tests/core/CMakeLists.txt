gtamp_add_test(test_core SOURCES test_shape.cpp test_mesh.cpp test_pose.cpp test_deadline.cpp test_rng.cpp LIBS gtamp_core TIMEOUT 60)
