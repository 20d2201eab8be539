gtamp_add_test(predicates_test SOURCES predicates_test.cpp LIBS gtamp_predicates TIMEOUT 600)
