#!/usr/bin/env bash
# Runs clang-tidy, with the checks of .clang-tidy, over the project's C++ sources, as the
# release build compiles them (build/compile_commands.json). A finding fails the run.
#
#   scripts/tidy.sh                   every tracked *.cpp (headers through the .cpp that include them)
#   scripts/tidy.sh FILE...           those files only
#   scripts/tidy.sh --changed [BASE]  the *.cpp changed since BASE (default main), and those
#                                     that include a changed *.hpp
#
# The build must exist (scripts/build.sh): clang-tidy reads the compile commands, and the
# generated headers (the protobuf code, base/version.hpp). VIVFARM_BUILD_JOBS sets how many
# clang-tidy processes run at once (default: the number of cores); VIVFARM_TIDY_BUILD the
# build folder (default build).
set -euo pipefail
cd "$(dirname "$0")/.."
src=$(pwd)
build=${VIVFARM_TIDY_BUILD:-build}
jobs=${VIVFARM_BUILD_JOBS:-$(nproc)}
clang_tidy=${CLANG_TIDY:-clang-tidy}

command -v "$clang_tidy" > /dev/null ||
  { echo "tidy: $clang_tidy not found: install it with scripts/install-deps.sh" >&2; exit 1; }
[ -f "$build/compile_commands.json" ] ||
  { echo "tidy: no $build/compile_commands.json: build first (scripts/build.sh)" >&2; exit 1; }

files=()
if [ "${1:-}" = --changed ]; then
  base=${2:-main}
  since=$(git merge-base "$base" HEAD)
  mapfile -t changed < <(git diff --name-only --diff-filter=d "$since" -- '*.cpp' '*.hpp')
  headers=()
  for f in "${changed[@]}"; do
    case $f in
      *.cpp) files+=("$f") ;;
      *.hpp) headers+=("$f") ;;
    esac
  done
  if [ ${#headers[@]} -gt 0 ]; then
    # Every file that names a changed header (by its path from the root) is checked too.
    mapfile -t includers < <(git grep -l -F "${headers[@]/#/-e}" -- '*.cpp' || true)
    files+=("${includers[@]}")
  fi
  if [ ${#files[@]} -gt 0 ]; then mapfile -t files < <(printf '%s\n' "${files[@]}" | sort -u); fi
elif [ $# -gt 0 ]; then
  files=("$@")
else
  mapfile -t files < <(git ls-files '*.cpp')
fi
if [ ${#files[@]} -eq 0 ]; then
  echo "tidy: no C++ file to check"
  exit 0
fi

# Findings in the project's own headers count; the build's generated headers and the
# system's do not (the header filter is anchored at the rooms, so build/ is left out).
rooms=$(git ls-files '*.hpp' | cut -d/ -f1 | sort -u | paste -sd'|')
header_filter="^$src/($rooms)/"

started=$SECONDS
log=$(mktemp)
trap 'rm -f "$log"' EXIT
# clang-tidy prints its findings on stdout and a count of suppressed ones on stderr; each
# file's output is kept whole, so parallel runs do not interleave.
status=0
printf '%s\0' "${files[@]}" |
  xargs -0 -n 1 -P "$jobs" sh -c 'out=$("$0" -p "$1" --quiet --header-filter="$2" "$3" 2>&1) || { printf "%s\n" "$out"; exit 1; }' \
    "$clang_tidy" "$build" "$header_filter" > "$log" || status=$?
grep -v -E '^[0-9]+ warnings? (and [0-9]+ errors? )?generated\.$' "$log" || true
if [ $status -ne 0 ]; then
  echo "tidy: FAIL: findings above ($((SECONDS - started)) s, ${#files[@]} files, $("$clang_tidy" --version | grep -o 'version [0-9.]*'))" >&2
  exit 1
fi
echo "tidy: ${#files[@]} files clean in $((SECONDS - started)) s ($("$clang_tidy" --version | grep -o 'version [0-9.]*'))"
