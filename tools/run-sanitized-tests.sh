#!/usr/bin/env bash
# Builds the unit tests and the in-process service tests with AddressSanitizer and
# UndefinedBehaviorSanitizer into ./build-asan and runs them with CTest. The multi-process
# cluster tests, the command-line and viewer tests, and the master's long planning scenarios
# (plan_test, about ten times slower under ASan) are left to tools/run-tests.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD

# Test executables (tests/*/CMakeLists.txt); each one's tests carry its name as a CTest label.
tests=(test_core test_kinematics test_fk_reference test_collision test_motion test_trajectory_timing
       problem_test validator_test execution_test timeline_test solver_test predicates_test
       roof_bolting_test baselines_test test_navigation generator_test service_test scheduler_test)

launcher=()
if command -v ccache > /dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DGTAMP_SANITIZE=address,undefined \
      -DGTAMP_VIEWER=OFF "${launcher[@]}" > build-asan.log 2>&1 || { cat build-asan.log; exit 1; }
ninja -C build-asan -j"${JOBS:-2}" "${tests[@]}"

# new_delete_type_mismatch=0: Fast DDS 2.9 (uninstrumented) deletes its StatisticsReaderImpl
# through a DataReaderImpl pointer of another size in DataReader teardown; that check would stop
# every DDS test inside libfastrtps, and it can only report sized deletes of a mismatched type.
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:new_delete_type_mismatch=0
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export LSAN_OPTIONS="suppressions=$root/tools/sanitizer/lsan.supp:print_suppressions=0"
labels=$(IFS='|'; echo "${tests[*]}")
cd build-asan
ctest -j2 --output-on-failure --timeout 900 -L "^(${labels})\$" -E "${GTAMP_SANITIZE_EXCLUDE:-^\$}"
