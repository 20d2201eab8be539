add_library(gtamp_kinematics STATIC src/robot_model.cpp src/resources.cpp src/opw.cpp)
target_include_directories(gtamp_kinematics PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_include_directories(gtamp_kinematics SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
target_link_libraries(gtamp_kinematics PUBLIC gtamp_core PRIVATE ${urdfdom_LIBRARIES} tinyxml2::tinyxml2 $<BUILD_INTERFACE:gtamp_warnings>)
