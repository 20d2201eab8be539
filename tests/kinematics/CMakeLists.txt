gtamp_add_test(test_kinematics SOURCES test_robot_model.cpp LIBS gtamp_kinematics Threads::Threads TIMEOUT 120)
gtamp_add_test(test_fk_reference SOURCES test_fk_reference.cpp LIBS gtamp_kinematics Threads::Threads protobuf::libprotobuf TIMEOUT 120)
