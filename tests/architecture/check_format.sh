#!/usr/bin/env bash
# check_format.sh SOURCE_DIR CLANG_FORMAT
#
# Fails (exit 1) when a tracked *.cpp or *.hpp differs from what CLANG_FORMAT makes of it
# with the project's .clang-format, naming each place. Fix: from SOURCE_DIR,
#   git ls-files '*.cpp' '*.hpp' | xargs clang-format -i
set -euo pipefail

[ $# -eq 2 ] || { echo "usage: $0 SOURCE_DIR CLANG_FORMAT" >&2; exit 2; }
cd "$1"
clang_format=$2
if [ ! -x "$clang_format" ]; then
  echo "check_format: FAIL: clang-format not found ('$clang_format'): install it with scripts/install-deps.sh" >&2
  exit 1
fi
count=$(git ls-files '*.cpp' '*.hpp' | wc -l)
[ "$count" -gt 0 ] || { echo "check_format: FAIL: no tracked *.cpp or *.hpp in $1" >&2; exit 1; }
if ! git ls-files -z '*.cpp' '*.hpp' | xargs -0 "$clang_format" --dry-run -Werror; then
  echo "check_format: FAIL: files above differ from $("$clang_format" --version);" \
    "fix with: git ls-files '*.cpp' '*.hpp' | xargs clang-format -i" >&2
  exit 1
fi
echo "check_format: $count files as .clang-format says ($("$clang_format" --version))"
