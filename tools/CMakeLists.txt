add_executable(gtamp gtamp/main.cpp gtamp/service_commands.cpp gtamp/plan_in_process.cpp gtamp/navigation_commands.cpp
                     gtamp/view_commands.cpp)
target_link_libraries(gtamp PRIVATE gtamp_predicates gtamp_master gtamp_baselines gtamp_validator gtamp_service gtamp_navigation
                      CLI11::CLI11 spdlog::spdlog gtamp_warnings)

add_executable(foundation_bench bench/foundation_bench.cpp)
target_compile_definitions(foundation_bench PRIVATE GTAMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(foundation_bench PRIVATE gtamp_predicates gtamp_warnings)

add_executable(planner_bench bench/planner_bench.cpp)
target_link_libraries(planner_bench PRIVATE gtamp_master gtamp_predicates gtamp_warnings)
add_executable(execution_bench bench/execution_bench.cpp)
target_link_libraries(execution_bench PRIVATE gtamp_master gtamp_predicates gtamp_warnings)

add_executable(service_bench bench/service_bench.cpp)
target_link_libraries(service_bench PRIVATE gtamp_service gtamp_validator gtamp_warnings)

add_executable(navigation_bench bench/navigation_bench.cpp)
target_compile_definitions(navigation_bench PRIVATE GTAMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(navigation_bench PRIVATE gtamp_navigation gtamp_warnings)

# Benchmark instances and harness: `gtamp generate`, `gtamp bench`.
add_subdirectory(instances)
target_sources(gtamp PRIVATE gtamp/generate_commands.cpp)
target_compile_definitions(gtamp PRIVATE GTAMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(gtamp PRIVATE gtamp_instances)
add_subdirectory(bench)
target_sources(gtamp PRIVATE gtamp/bench_commands.cpp)
target_link_libraries(gtamp PRIVATE gtamp_bench_harness)
target_sources(gtamp PRIVATE gtamp/export_commands.cpp)
target_link_libraries(gtamp PRIVATE gtamp_execution)

# `gtamp view` inlines the viewer bundle (tools/viewer) that is built next to the binary.
add_subdirectory(viewer)
if(TARGET gtamp_viewer)
  add_dependencies(gtamp gtamp_viewer)
  target_compile_definitions(gtamp PRIVATE GTAMP_VIEWER_JS="${bundle}")
endif()
