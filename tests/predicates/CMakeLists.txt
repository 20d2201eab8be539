gtamp_add_test(predicates_test SOURCES predicates_test.cpp LIBS gtamp_predicates TIMEOUT 600)
gtamp_add_test(roof_bolting_test SOURCES roof_bolting_test.cpp LIBS gtamp_predicates TIMEOUT 600)
