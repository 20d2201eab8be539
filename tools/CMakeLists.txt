add_executable(gtamp gtamp/main.cpp)
target_link_libraries(gtamp PRIVATE gtamp_predicates gtamp_validator CLI11::CLI11 spdlog::spdlog gtamp_warnings)
