#!/usr/bin/env bash
# The test command (README; CI runs exactly it, .ci/run): installs what is missing, then
# builds and tests in stages, each build with warnings as errors (VIVFARM_WERROR):
#   release  build/ (the release preset): the whole suite;
#   tidy     clang-tidy (.clang-tidy) over the sources changed since main (scripts/tidy.sh
#            --changed), with build/'s compile commands;
#   asan     build-asan/: the suite under AddressSanitizer + UBSan, but for the Slurm
#            cluster test (ctest label slurm), which runs the release programs, and two
#            long runs that outlast ctest's limit under ASan (CONTRIBUTING.md says which);
#   asan-farm  build-asan/: the coordinator, worker and process tests (label farm: the
#            sockets, frames, leases, kills and the `vivfarm` processes) under ASan + UBSan;
#   tsan     build-tsan/: the coordinator, worker and process tests (tests/farm,
#            tests/launch, tests/cli: ctest label farm) under ThreadSanitizer.
# The sanitizers' options are the test presets' (CMakePresets.json); CONTRIBUTING.md says
# what each stage takes.
#
#   scripts/test.sh [CTEST_ARGS...]                       release, tidy, asan-farm: as CI runs it
#   VIVFARM_TEST_STAGES=release scripts/test.sh           the suite only
#   VIVFARM_TEST_STAGES="release tidy asan tsan" scripts/test.sh   every stage
#   VIVFARM_TEST_STAGES="release tsan" scripts/test.sh -R Coordinator
#
# CTEST_ARGS go to every stage's ctest. VIVFARM_BUILD_JOBS sets the build's and ctest's
# parallelism (default: the number of cores). ccache is used when it is installed.
set -euo pipefail
cd "$(dirname "$0")/.."

# CI runs the release stage, then tidy over what changed (the whole tree has been checked
# clean under .clang-tidy, so a finding is the change's own), then the farm's tests under
# ASan + UBSan. The whole suite under ASan does not fit CI's 40 minutes beside the release
# stage (its build alone takes 22 minutes of 2 cores, its tests 22 more: CONTRIBUTING.md
# has the figures); the farm's tests, where the code handles what peers send, do.
stages=${VIVFARM_TEST_STAGES:-release tidy asan-farm}
stages=${stages//,/ }
for stage in $stages; do
  case $stage in
    release | tidy | asan | asan-farm | tsan) ;;
    *) echo "test.sh: unknown stage '$stage' in VIVFARM_TEST_STAGES (release, tidy, asan, asan-farm, tsan)" >&2; exit 2 ;;
  esac
done
jobs=${VIVFARM_BUILD_JOBS:-$(nproc)}

bash scripts/install-deps.sh

configure_args=(-DVIVFARM_WERROR=ON)
if command -v ccache > /dev/null; then configure_args+=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi

# The files clang-tidy checks: those changed since the branch left main; on main itself
# (or with no main to compare with), those of the last commit.
tidy_base() {
  local base=""
  for ref in main origin/main; do
    if git rev-parse -q --verify "$ref^{commit}" > /dev/null; then
      base=$(git merge-base "$ref" HEAD)
      break
    fi
  done
  if [ -z "$base" ] || [ "$base" = "$(git rev-parse HEAD)" ]; then
    base=$(git rev-parse -q --verify 'HEAD~1^{commit}' || true)
  fi
  echo "$base"
}

run_stage() {
  local stage=$1
  shift
  local started=$SECONDS
  echo "test.sh: stage $stage"
  case $stage in
    tidy)
      [ -f build/compile_commands.json ] || cmake --preset release "${configure_args[@]}" > /dev/null
      # The generated headers (protobuf, base/version.hpp) that clang-tidy needs to parse.
      cmake --build --preset release -j "$jobs" --target vivfarm_proto_schema vivfarm_version_header
      local base
      base=$(tidy_base)
      if [ -n "$base" ]; then
        VIVFARM_BUILD_JOBS=$jobs scripts/tidy.sh --changed "$base"
      else
        VIVFARM_BUILD_JOBS=$jobs scripts/tidy.sh
      fi
      ;;
    *)
      # asan-farm is the asan build and test presets, with the label farm alone.
      local preset=${stage%-farm}
      cmake --preset "$preset" "${configure_args[@]}" > /dev/null
      # The tsan test preset and asan-farm run the label farm only, so they build only those
      # tests (and the program they start).
      local target=() label=()
      if [ "$stage" = tsan ] || [ "$stage" = asan-farm ]; then target=(--target farm_tests); fi
      if [ "$stage" = asan-farm ]; then label=(-L '^farm$'); fi
      cmake --build --preset "$preset" -j "$jobs" "${target[@]}"
      ctest --preset "$preset" -j "$jobs" "${label[@]}" "$@"
      ;;
  esac
  echo "test.sh: stage $stage passed in $((SECONDS - started)) s"
}

for stage in $stages; do
  run_stage "$stage" "$@"
done
