#!/usr/bin/env bash
# Quick start (1): installs the Debian packages, builds, and runs the main job on an example:
# the predicate table of the roof-bolting scenario 1 (the planner arrives with the
# MR-GTAMP issue), then validates the hand-written example plan of the packaging scene.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh
bash tools/build.sh
build/tools/gtamp predicates examples/roof_bolting_1.json
build/tools/gtamp validate examples/packaging.json examples/plans/packaging_hand.json
