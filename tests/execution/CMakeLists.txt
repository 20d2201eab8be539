gtamp_add_test(execution_test SOURCES plan_clock_test.cpp export_test.cpp rapid_check.cpp LIBS gtamp_execution)
