# CBTAMP (seed 001): conflict-based multi-robot multi-goal navigation, as a library with no
# DDS. The navigation daemon (built elsewhere) calls gtamp::nav::plan_navigation().
find_package(yaml-cpp REQUIRED)

add_library(gtamp_navigation STATIC
  src/geometry.cpp src/roadmap.cpp src/problem.cpp src/planner.cpp src/validator.cpp src/pddl.cpp src/render.cpp)
target_include_directories(gtamp_navigation PUBLIC include PRIVATE src)
target_include_directories(gtamp_navigation SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(gtamp_navigation PUBLIC gtamp_core gtamp_proto
  PRIVATE ${OMPL_LIBRARIES} yaml-cpp spdlog::spdlog gtamp_warnings)
