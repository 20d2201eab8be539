#!/usr/bin/env bash
# Quick start (2): builds and runs the whole test suite with CTest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/build.sh
cd build
ctest -j2 --output-on-failure --timeout 600
