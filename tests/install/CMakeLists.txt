# The install tree as another project sees it: cmake --install into a temporary prefix, then a
# consumer project (consumer/) with find_package(gtamp) plans examples/tiny.json (gtamp::planner)
# and a navigation map (gtamp::navigation) and validates both plans. Serial: it compiles and
# links two programs while it runs.
add_test(NAME install.consumer
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(install.consumer PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE
                     ENVIRONMENT "CXX_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}")
