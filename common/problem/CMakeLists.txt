add_library(gtamp_problem STATIC src/scene.cpp)
target_include_directories(gtamp_problem PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(gtamp_problem PUBLIC gtamp_proto gtamp_collision PRIVATE $<BUILD_INTERFACE:gtamp_warnings>)
