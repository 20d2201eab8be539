add_library(gtamp_validator STATIC src/validator.cpp)
target_include_directories(gtamp_validator PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(gtamp_validator PUBLIC gtamp_problem PRIVATE $<BUILD_INTERFACE:gtamp_warnings>)
