add_library(gtamp_execution STATIC src/plan_clock.cpp src/text.cpp src/csv_export.cpp src/json_export.cpp
            src/rapid_export.cpp src/export.cpp)
target_include_directories(gtamp_execution PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(gtamp_execution PUBLIC gtamp_problem PRIVATE $<BUILD_INTERFACE:gtamp_warnings>)
