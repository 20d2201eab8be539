#!/usr/bin/env bash
# Quick start (1): installs the Debian packages, builds, and runs the main job on an example:
# the predicate table of the roof-bolting scenario 1 (the planner arrives with the
# MR-GTAMP issue).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh
bash tools/build.sh
build/tools/gtamp predicates examples/roof_bolting_1.json
