# The Sec. 5.1 baselines (Ap1, Ap2) as a library; `gtamp plan --planner ap1|ap2` and the
# benchmark harness run them.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CBC REQUIRED IMPORTED_TARGET cbc osi-cbc)

add_library(gtamp_baselines STATIC src/catalogue.cpp src/ap1.cpp src/ap2.cpp src/task_planner.cpp
                                   src/forward_grounding.cpp)
target_include_directories(gtamp_baselines PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(gtamp_baselines PUBLIC gtamp_master PRIVATE PkgConfig::CBC spdlog::spdlog $<BUILD_INTERFACE:gtamp_warnings>)
