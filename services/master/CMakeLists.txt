# The MCTS master's search (Sec. 4.2) as a library with no DDS; the daemon wraps it.
add_library(gtamp_master STATIC src/mcts.cpp src/backend.cpp)
target_include_directories(gtamp_master PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(gtamp_master PUBLIC gtamp_grounding gtamp_validator Threads::Threads PRIVATE $<BUILD_INTERFACE:gtamp_warnings>)
