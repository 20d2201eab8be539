# CBTAMP (Lee and Long): conflict-based multi-robot multi-goal navigation, as a library with no
# DDS. The navigation daemon (built elsewhere) calls gtamp::nav::plan_navigation().
find_package(yaml-cpp REQUIRED)

add_library(gtamp_navigation STATIC
  src/geometry.cpp src/roadmap.cpp src/problem.cpp src/validator.cpp src/pddl.cpp src/render.cpp
  # the planner, one file per part
  src/setup.cpp src/connectivity.cpp src/abstraction.cpp src/simulator.cpp src/task_search.cpp src/motion.cpp src/conflicts.cpp
  src/planner.cpp)
target_include_directories(gtamp_navigation PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> PRIVATE src)
target_include_directories(gtamp_navigation SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(gtamp_navigation PUBLIC gtamp_core gtamp_proto
  PRIVATE ${OMPL_LIBRARIES} yaml-cpp spdlog::spdlog $<BUILD_INTERFACE:gtamp_warnings>)
