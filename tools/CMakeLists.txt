add_executable(gtamp gtamp/main.cpp)
target_link_libraries(gtamp PRIVATE gtamp_predicates gtamp_master gtamp_validator CLI11::CLI11 spdlog::spdlog gtamp_warnings)

add_executable(foundation_bench bench/foundation_bench.cpp)
target_compile_definitions(foundation_bench PRIVATE GTAMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(foundation_bench PRIVATE gtamp_predicates gtamp_warnings)

add_executable(planner_bench bench/planner_bench.cpp)
target_link_libraries(planner_bench PRIVATE gtamp_master gtamp_predicates gtamp_warnings)

# Benchmark instances and harness (issue 5): `gtamp generate`, `gtamp bench`.
add_subdirectory(instances)
target_sources(gtamp PRIVATE gtamp/generate_commands.cpp)
target_compile_definitions(gtamp PRIVATE GTAMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(gtamp PRIVATE gtamp_instances)
add_subdirectory(bench)
target_sources(gtamp PRIVATE gtamp/bench_commands.cpp)
target_link_libraries(gtamp PRIVATE gtamp_bench_harness)
