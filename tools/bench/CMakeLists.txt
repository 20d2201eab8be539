# The `gtamp bench` harness: trials as child processes, statistics, JSON/Markdown/SVG reports.
add_library(gtamp_bench_harness STATIC src/harness.cpp)
target_include_directories(gtamp_bench_harness PUBLIC include)
target_link_libraries(gtamp_bench_harness PUBLIC gtamp_master gtamp_baselines gtamp_predicates gtamp_validator
                      PRIVATE gtamp_warnings)
add_executable(skeleton_probe src/skeleton_probe.cpp)
target_link_libraries(skeleton_probe PRIVATE gtamp_predicates gtamp_solver)
