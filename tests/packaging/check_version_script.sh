#!/usr/bin/env bash
# check_version_script.sh CMAKE SOURCE_DIR
#
# cmake/write_version.cmake, which writes base/version.hpp at every build, run on source
# folders made here:
# 1. a folder in no git checkout: the revision is "unknown", the version the one given;
# 2. a folder inside another checkout: "unknown" too (not the outer checkout's revision);
# 3. a checkout of its own: `git describe --always --dirty`, then "-dirty" once a tracked
#    file changes;
# 4. run again with nothing changed, the header is not rewritten (so nothing recompiles).
# Fails (exit 1) naming the case that is wrong.
set -euo pipefail

[ $# -eq 2 ] || { echo "usage: $0 CMAKE SOURCE_DIR" >&2; exit 2; }
cmake=$1
src=$2

fail() { echo "check_version_script: FAIL: $*" >&2; exit 1; }

work=$(mktemp -d /tmp/vivfarm-version-test.XXXXXX)
trap 'rm -rf "$work"' EXIT
# git looks for a checkout no higher than $work, wherever the temporary folder lies.
export GIT_CEILING_DIRECTORIES=$work
git_here() { git -C "$1" -c user.name=test -c user.email=test@localhost "${@:2}"; }

header=$work/generated/base/version.hpp
write() {  # write SOURCE_DIR
  "$cmake" -DSOURCE_DIR="$1" -DVERSION=9.8.7 -DTEMPLATE="$src/cmake/version.hpp.in" \
    -DOUTPUT="$header" -P "$src/cmake/write_version.cmake"
}
revision() { sed -n 's/.*kGitRevision\[\] = "\(.*\)";/\1/p' "$header"; }

mkdir -p "$work/plain"
write "$work/plain"
grep -q 'kVersion\[\] = "9.8.7";' "$header" || fail "no version 9.8.7 in $header: $(cat "$header")"
[ "$(revision)" = unknown ] || fail "outside git the revision is '$(revision)', not 'unknown'"

mkdir -p "$work/outer/inner"
git_here "$work/outer" init -q
echo one > "$work/outer/file"
git_here "$work/outer" add file
git_here "$work/outer" commit -q -m one
write "$work/outer/inner"
[ "$(revision)" = unknown ] || fail "inside another checkout the revision is '$(revision)', not 'unknown'"

write "$work/outer"
expected=$(git_here "$work/outer" describe --always --dirty)
[ "$(revision)" = "$expected" ] || fail "in a checkout the revision is '$(revision)', not '$expected'"
touch -d 2000-01-01 "$header"
write "$work/outer"
[ "$(stat -c %Y "$header")" = "$(date -d 2000-01-01 +%s)" ] || fail "an unchanged header was rewritten"
echo two > "$work/outer/file"
write "$work/outer"
[ "$(revision)" = "$expected-dirty" ] || fail "with a change the revision is '$(revision)', not '$expected-dirty'"

echo "check_version_script: unknown outside git and inside another checkout, $expected(-dirty) in one"
