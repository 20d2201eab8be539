add_library(gtamp_collision STATIC src/collision_world.cpp)
target_include_directories(gtamp_collision PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(gtamp_collision PUBLIC gtamp_kinematics PRIVATE fcl $<BUILD_INTERFACE:gtamp_warnings>)
