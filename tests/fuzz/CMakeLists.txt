# libFuzzer targets for the inputs that come from outside: problem and plan JSON, map YAML,
# URDFs, meshes and DDS payloads (configure with clang and -DGTAMP_FUZZ=ON; see
# tools/run-fuzzers.sh). `fuzz_seeds` writes their starting corpus from the examples; each
# target's test replays that corpus and the inputs in regressions/<target>/ once.
add_executable(fuzz_seeds fuzz_seeds.cpp)
target_link_libraries(fuzz_seeds PRIVATE gtamp_service gtamp_warnings)
target_compile_definitions(fuzz_seeds PRIVATE GTAMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

set(GTAMP_FUZZ_CORPUS ${CMAKE_CURRENT_BINARY_DIR}/corpus)
add_test(NAME fuzz.seeds COMMAND fuzz_seeds ${GTAMP_FUZZ_CORPUS})
set_tests_properties(fuzz.seeds PROPERTIES FIXTURES_SETUP fuzz_corpus TIMEOUT 600 LABELS fuzz)

foreach(target fuzz_problem_json fuzz_plan_json fuzz_map_yaml fuzz_urdf fuzz_mesh fuzz_dds_payload)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE gtamp_service gtamp_validator gtamp_warnings)
  target_compile_definitions(${target} PRIVATE GTAMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target})
  add_test(NAME fuzz.${target}.replay
           COMMAND ${target} -runs=0 ${GTAMP_FUZZ_CORPUS}/${target} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target})
  set_tests_properties(fuzz.${target}.replay PROPERTIES FIXTURES_REQUIRED fuzz_corpus TIMEOUT 600 LABELS fuzz)
endforeach()
