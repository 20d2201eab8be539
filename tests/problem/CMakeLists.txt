gtamp_add_test(problem_test SOURCES scene_test.cpp LIBS gtamp_problem)
