# The Sec. 5.1 baselines (Ap1, Ap2) as a library; `gtamp bench --planner ap1|ap2` runs them.
add_library(gtamp_baselines STATIC src/baselines_pending.cpp)
target_include_directories(gtamp_baselines PUBLIC include)
target_link_libraries(gtamp_baselines PUBLIC gtamp_master PRIVATE gtamp_warnings)
