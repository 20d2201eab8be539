gtamp_add_test(test_kinematics SOURCES test_robot_model.cpp LIBS gtamp_kinematics Threads::Threads TIMEOUT 120)
gtamp_add_test(test_fk_reference SOURCES test_fk_reference.cpp LIBS gtamp_kinematics Threads::Threads protobuf::libprotobuf TIMEOUT 120)
gtamp_add_test(test_opw SOURCES test_opw.cpp LIBS gtamp_kinematics Threads::Threads TIMEOUT 120)
gtamp_add_test(test_vendor_robot SOURCES test_vendor_robot.cpp LIBS gtamp_kinematics Threads::Threads TIMEOUT 120)
