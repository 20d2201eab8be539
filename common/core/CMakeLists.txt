add_library(gtamp_core STATIC
  src/deadline.cpp
  src/error.cpp
  src/pose.cpp
  src/rng.cpp
  src/shape.cpp
)
target_include_directories(gtamp_core PUBLIC include)
target_link_libraries(gtamp_core PUBLIC Eigen3::Eigen PRIVATE gtamp_warnings)
