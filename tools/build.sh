#!/usr/bin/env bash
# Configures and builds gtamp into ./build (Ninja, -j2 by default; set JOBS to change;
# GTAMP_WERROR=ON makes warnings of the project's own code errors).
set -euo pipefail
cd "$(dirname "$0")/.."
launcher=()
if command -v ccache > /dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE="${BUILD_TYPE:-RelWithDebInfo}" \
      -DGTAMP_WERROR="${GTAMP_WERROR:-OFF}" "${launcher[@]}" > build.log 2>&1 || { cat build.log; exit 1; }
ninja -C build -j"${JOBS:-2}"
