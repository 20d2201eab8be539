gtamp_add_test(plan_test SOURCES plan_test.cpp LIBS gtamp_master gtamp_predicates TIMEOUT 600)
gtamp_add_test(goals_test SOURCES goals_test.cpp LIBS gtamp_master gtamp_predicates gtamp_baselines TIMEOUT 300)
