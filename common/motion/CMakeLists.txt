add_library(gtamp_motion STATIC src/corridor.cpp src/motion_planner.cpp src/trajectory_timing.cpp)
target_include_directories(gtamp_motion PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_include_directories(gtamp_motion SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(gtamp_motion PUBLIC gtamp_collision PRIVATE ${OMPL_LIBRARIES} $<BUILD_INTERFACE:gtamp_warnings>)
