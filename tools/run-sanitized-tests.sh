#!/usr/bin/env bash
# Builds the unit tests, the in-process service tests and the fuzz targets with clang,
# AddressSanitizer and UndefinedBehaviorSanitizer into ./build-fuzz and runs them with CTest
# (the fuzz targets replay their seed corpus and tests/fuzz/regressions once). The
# multi-process cluster tests, the command-line and viewer tests, and the master's long
# planning scenarios (plan_test, about ten times slower under ASan) are left to
# tools/run-tests.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
source tools/sanitizer-build.sh

# Test executables (tests/*/CMakeLists.txt); each one's tests carry its name as a CTest label.
tests=(test_core test_kinematics test_opw test_fk_reference test_vendor_robot test_collision
       test_mesh_collision test_motion test_trajectory_timing problem_test validator_test execution_test
       timeline_test solver_test predicates_test roof_bolting_test baselines_test test_navigation generator_test
       service_test scheduler_test)
fuzzers=(fuzz_seeds fuzz_problem_json fuzz_plan_json fuzz_map_yaml fuzz_urdf fuzz_mesh fuzz_dds_payload)
sanitizer_build "${tests[@]}" "${fuzzers[@]}"

labels=$(IFS='|'; echo "${tests[*]}|fuzz")
cd build-fuzz
# Baselines.ImpossibleProblemIsExhausted... runs Ap1 and Ap2 to exhaustion on 120 s budgets: like
# plan_test, a long search that ASan's slowdown can push past its budget on a busy machine.
ctest -j2 --output-on-failure --timeout 900 -L "^(${labels})\$" \
  -E "${GTAMP_SANITIZE_EXCLUDE:-^Baselines\.ImpossibleProblemIsExhaustedWithAReason\$}"
