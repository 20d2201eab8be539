#!/usr/bin/env bash
# Formats the project's C++ sources with .clang-format; `tools/format.sh --check` only lists
# the files that are not formatted and fails if there are any (CI runs it so).
set -euo pipefail
cd "$(dirname "$0")/.."
mapfile -t files < <(git ls-files '*.cpp' '*.hpp' '*.h' '*.cc' | grep -v '^robots/vendor/')
if [[ "${1:-}" == "--check" ]]; then
  bad=()
  for f in "${files[@]}"; do
    clang-format --dry-run -Werror "$f" > /dev/null 2>&1 || bad+=("$f")
  done
  if ((${#bad[@]})); then
    printf 'not formatted (run tools/format.sh):\n'; printf '  %s\n' "${bad[@]}"; exit 1
  fi
  echo "all ${#files[@]} C++ files are formatted"
else
  clang-format -i "${files[@]}"
fi
