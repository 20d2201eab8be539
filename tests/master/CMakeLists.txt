gtamp_add_test(plan_test SOURCES plan_test.cpp LIBS gtamp_master gtamp_predicates TIMEOUT 600)
