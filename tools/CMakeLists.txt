add_executable(gtamp gtamp/main.cpp gtamp/service_commands.cpp gtamp/plan_in_process.cpp)
target_link_libraries(gtamp PRIVATE gtamp_predicates gtamp_master gtamp_baselines gtamp_validator gtamp_service CLI11::CLI11 spdlog::spdlog gtamp_warnings)

add_executable(foundation_bench bench/foundation_bench.cpp)
target_compile_definitions(foundation_bench PRIVATE GTAMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(foundation_bench PRIVATE gtamp_predicates gtamp_warnings)

add_executable(planner_bench bench/planner_bench.cpp)
target_link_libraries(planner_bench PRIVATE gtamp_master gtamp_predicates gtamp_warnings)

add_executable(service_bench bench/service_bench.cpp)
target_link_libraries(service_bench PRIVATE gtamp_service gtamp_validator gtamp_warnings)
