add_library(gtamp_manipulation STATIC src/manipulator.cpp)
target_include_directories(gtamp_manipulation PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(gtamp_manipulation PUBLIC gtamp_problem gtamp_motion PRIVATE $<BUILD_INTERFACE:gtamp_warnings>)
