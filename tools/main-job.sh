#!/usr/bin/env bash
# Quick start (1): installs the Debian packages, builds, and runs the main job: plans the
# roof-bolting scenario 1 (Sec. 6.2 of the MR-GTAMP paper) end to end and validates the
# plan with the independent validator.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh
bash tools/build.sh
mkdir -p out
build/tools/gtamp plan examples/roof_bolting_1.json --first -o out/roof_bolting_1.plan.json
build/tools/gtamp validate examples/roof_bolting_1.json out/roof_bolting_1.plan.json
