gtamp_add_test(generator_test SOURCES generator_test.cpp LIBS gtamp_instances gtamp_predicates)
gtamp_add_test(harness_test SOURCES harness_test.cpp LIBS gtamp_bench_harness)
target_compile_definitions(harness_test PRIVATE GTAMP_EXE="$<TARGET_FILE:gtamp>")
add_dependencies(harness_test gtamp)
