gtamp_add_test(baselines_test SOURCES baselines_test.cpp LIBS gtamp_baselines gtamp_predicates spdlog::spdlog TIMEOUT 300)
