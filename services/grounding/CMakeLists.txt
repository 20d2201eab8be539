# Reverse-search grounding (Alg. 2) as a library with no DDS; the worker daemon wraps it.
add_library(gtamp_grounding STATIC src/grounding.cpp src/timeline.cpp)
target_include_directories(gtamp_grounding PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(gtamp_grounding PUBLIC gtamp_manipulation gtamp_solver PRIVATE spdlog::spdlog $<BUILD_INTERFACE:gtamp_warnings>)
