add_library(gtamp_execution STATIC src/plan_clock.cpp src/text.cpp src/csv_export.cpp src/json_export.cpp
            src/rapid_export.cpp src/export.cpp)
target_include_directories(gtamp_execution PUBLIC include)
target_link_libraries(gtamp_execution PUBLIC gtamp_problem PRIVATE gtamp_warnings)
