# Task skeletons (Sec. 4.2.1): the collaborative manipulation task graph (Alg. 1) and the
# MIP (1)-(12) solved with CBC.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CBC REQUIRED IMPORTED_TARGET cbc osi-cbc)

add_library(gtamp_solver STATIC src/cmtg.cpp src/diagnosis.cpp src/skeleton_mip.cpp src/skeleton_start.cpp)
target_include_directories(gtamp_solver PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(gtamp_solver PUBLIC gtamp_problem PRIVATE PkgConfig::CBC spdlog::spdlog $<BUILD_INTERFACE:gtamp_warnings>)
