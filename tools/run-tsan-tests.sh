#!/usr/bin/env bash
# Builds the service tests (the master's scheduler, and master, workers and client over DDS in
# one process) and the navigation tests (roadmaps planned on threads) with clang and
# ThreadSanitizer into ./build-tsan and runs them with CTest.
set -euo pipefail
cd "$(dirname "$0")/.."
tests=(scheduler_test service_test test_navigation)
launcher=()
if command -v ccache > /dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
CXX=clang++ cmake -S . -B build-tsan -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O1 -g1 -DNDEBUG" \
  -DGTAMP_SANITIZE=thread -DGTAMP_VIEWER=OFF -DGTAMP_WERROR="${GTAMP_WERROR:-OFF}" "${launcher[@]}" \
  > build-tsan.log 2>&1 || { cat build-tsan.log; exit 1; }
ninja -C build-tsan -j"${JOBS:-2}" "${tests[@]}"

# Fast DDS and Protobuf are not instrumented: races inside them are not seen, and the
# suppressions name only their frames (tools/sanitizer/tsan.supp).
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$PWD/tools/sanitizer/tsan.supp"
labels=$(IFS='|'; echo "${tests[*]}")
cd build-tsan
ctest -j2 --output-on-failure --timeout 900 -L "^(${labels})\$"
