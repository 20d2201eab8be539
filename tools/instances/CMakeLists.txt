# Seeded generators of the Sec. 5.2 benchmark instances (`gtamp generate`, `gtamp bench`).
add_library(gtamp_instances STATIC src/generators.cpp)
target_include_directories(gtamp_instances PUBLIC include)
target_link_libraries(gtamp_instances PUBLIC gtamp_problem PRIVATE gtamp_predicates spdlog::spdlog gtamp_warnings)
