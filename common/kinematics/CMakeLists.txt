add_library(gtamp_kinematics STATIC src/robot_model.cpp)
target_include_directories(gtamp_kinematics PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_include_directories(gtamp_kinematics SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS} ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(gtamp_kinematics PUBLIC gtamp_core PRIVATE ${urdfdom_LIBRARIES} ${orocos_kdl_LIBRARIES} $<BUILD_INTERFACE:gtamp_warnings>)
