gtamp_add_test(solver_test SOURCES skeleton_mip_test.cpp cmtg_test.cpp LIBS gtamp_solver gtamp_predicates TIMEOUT 120)
target_include_directories(solver_test PRIVATE ${PROJECT_SOURCE_DIR}/services/solver/src)
