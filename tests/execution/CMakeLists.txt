gtamp_add_test(execution_test SOURCES plan_clock_test.cpp export_test.cpp rapid_check.cpp LIBS gtamp_execution)
gtamp_add_test(export_cli_test SOURCES export_cli_test.cpp rapid_check.cpp LIBS gtamp_execution)
target_compile_definitions(export_cli_test PRIVATE GTAMP_EXE="$<TARGET_FILE:gtamp>")
add_dependencies(export_cli_test gtamp)
