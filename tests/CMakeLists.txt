# Unit tests per library, then integration tests. Each folder owns its CMakeLists.
function(gtamp_add_test name)
  cmake_parse_arguments(T "" "TIMEOUT" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main gtamp_warnings)
  target_compile_definitions(${name} PRIVATE GTAMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  # Each test carries its executable's name as a label (ctest -L test_core).
  gtest_discover_tests(${name} PROPERTIES TIMEOUT ${T_TIMEOUT} LABELS ${name} DISCOVERY_TIMEOUT 60)
endfunction()

foreach(dir core kinematics collision motion problem validator execution predicates solver grounding master baselines navigation service tools viewer install)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
