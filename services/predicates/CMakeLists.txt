# Predicate computation (Sec. 4.1) as a library with no DDS; the worker daemon wraps it.
add_library(gtamp_predicates STATIC src/predicates.cpp)
target_include_directories(gtamp_predicates PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(gtamp_predicates PUBLIC gtamp_manipulation PRIVATE spdlog::spdlog Threads::Threads $<BUILD_INTERFACE:gtamp_warnings>)
