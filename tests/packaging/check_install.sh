#!/usr/bin/env bash
# check_install.sh CMAKE BUILD_DIR SOURCE_DIR VERSION
#
# Installs BUILD_DIR into a fresh temporary prefix P and checks that
# - P/bin/vivfarm runs and `--version` says VERSION and a git revision;
# - the documentation is under P/share/doc/vivfarm (README.md, LICENSE, CHANGELOG.md,
#   CONTRIBUTING.md, and docs/*.md under docs/), every file of examples/ under
#   P/share/vivfarm/examples and of deploy/ under P/share/vivfarm/deploy, the same bytes,
#   the Slurm script still executable;
# - the installed program creates a study from the installed demo spec, so the installed
#   examples are whole (the spec finds its deck and current beside it).
# Fails (exit 1) naming the first thing that is wrong.
set -euo pipefail

[ $# -eq 4 ] || { echo "usage: $0 CMAKE BUILD_DIR SOURCE_DIR VERSION" >&2; exit 2; }
cmake=$1
build=$2
src=$3
version=$4

fail() { echo "check_install: FAIL: $*" >&2; exit 1; }

work=$(mktemp -d /tmp/vivfarm-install-test.XXXXXX)
trap 'rm -rf "$work"' EXIT
prefix=$work/prefix

"$cmake" --install "$build" --prefix "$prefix" > "$work/install.log" ||
  { cat "$work/install.log" >&2; fail "cmake --install $build --prefix $prefix failed"; }

bin=$prefix/bin/vivfarm
[ -x "$bin" ] || fail "$bin is not an executable"
said=$("$bin" --version) || fail "$bin --version failed"
[[ $said =~ ^vivfarm\ ${version//./\\.}\ \(git\ [0-9A-Za-z._-]+\)$ ]] ||
  fail "$bin --version said '$said', not 'vivfarm $version (git REVISION)'"

same_file() {  # same_file SOURCE INSTALLED
  [ -f "$2" ] || fail "$2 is missing (from $1)"
  cmp -s "$1" "$2" || fail "$2 differs from $1"
}
doc=$prefix/share/doc/vivfarm
for f in README.md LICENSE CHANGELOG.md CONTRIBUTING.md; do
  same_file "$src/$f" "$doc/$f"
done
count=0
for f in "$src"/docs/*.md; do
  same_file "$f" "$doc/docs/$(basename "$f")"
  count=$((count + 1))
done
[ $count -gt 0 ] || fail "no docs/*.md in $src"
for part in examples deploy; do
  (cd "$src" && find "$part" -type f) > "$work/$part.list"
  [ -s "$work/$part.list" ] || fail "no files under $src/$part"
  while IFS= read -r f; do
    same_file "$src/$f" "$prefix/share/vivfarm/$f"
  done < "$work/$part.list"
done
sbatch=$prefix/share/vivfarm/deploy/slurm/vivfarm.sbatch
[ -x "$sbatch" ] || fail "$sbatch is not executable"

"$bin" study create "$prefix/share/vivfarm/examples/studies/demo.toml" --db "$work/demo.db" \
  > "$work/create.log" 2>&1 || { cat "$work/create.log" >&2; fail "the installed demo spec did not create a study"; }
[ -s "$work/demo.db" ] || fail "study create wrote no $work/demo.db"

echo "check_install: $prefix holds vivfarm $version ($said), its documentation," \
  "$(wc -l < "$work/examples.list") example and $(wc -l < "$work/deploy.list") deploy files"
