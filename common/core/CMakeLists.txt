add_library(gtamp_core STATIC
  src/deadline.cpp
  src/error.cpp
  src/mesh.cpp
  src/pose.cpp
  src/rng.cpp
  src/shape.cpp
)
target_include_directories(gtamp_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(gtamp_core PUBLIC Eigen3::Eigen PRIVATE assimp::assimp Qhull::qhull_r $<BUILD_INTERFACE:gtamp_warnings>)
