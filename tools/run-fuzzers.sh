#!/usr/bin/env bash
# Runs every libFuzzer target of tests/fuzz for SECONDS each (default 60) under
# AddressSanitizer + UndefinedBehaviorSanitizer, from the corpus fuzz_seeds writes.
# Builds ./build-fuzz first (tools/run-sanitized-tests.sh makes the same build).
# A crash, leak, timeout (an input taking over 30 s: above the mesh reader's own 20 s limit) or out-of-memory stops the run with
# the input saved as build-fuzz/findings/<target>/crash-* etc.: copy it into
# tests/fuzz/regressions/<target>/ with the fix, so that ctest -L fuzz replays it for good.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
source tools/sanitizer-build.sh
targets=(fuzz_problem_json fuzz_plan_json fuzz_map_yaml fuzz_urdf fuzz_mesh fuzz_dds_payload)
sanitizer_build fuzz_seeds "${targets[@]}"

corpus=build-fuzz/tests/fuzz/corpus
build-fuzz/tests/fuzz/fuzz_seeds "$corpus" > /dev/null
status=0
for t in "${targets[@]}"; do
  mkdir -p "build-fuzz/findings/$t" "build-fuzz/fuzz-work/$t"
  log="build-fuzz/findings/$t.log"
  # New inputs go to fuzz-work (the seeds stay as they are); -timeout and -rss_limit_mb turn
  # hangs and memory blow-ups into findings.
  if build-fuzz/tests/fuzz/"$t" -seed=1 -max_total_time="$seconds" -timeout=30 -rss_limit_mb=4096 -max_len=65536 \
       -print_final_stats=1 -artifact_prefix="build-fuzz/findings/$t/" \
       "build-fuzz/fuzz-work/$t" "$corpus/$t" "tests/fuzz/regressions/$t" > "$log" 2>&1; then
    echo "$t: $(grep -E '^stat::number_of_executed_units' "$log" | awk '{print $2}') runs in ${seconds} s, no findings"
  else
    echo "$t: FINDING (log $log):"; grep -E '^==[0-9]+== ?ERROR|runtime error|SUMMARY|Test unit written' "$log" | head -5
    status=1
  fi
done
exit $status
