#!/usr/bin/env bash
# The test command (README; CI runs exactly it, .ci/run): installs what is missing, then
# builds and runs the tests in stages, each with warnings as errors (VIVFARM_WERROR):
#   release  build/ (the release preset): the whole suite;
#   asan     build-asan/: the whole suite again under AddressSanitizer + UBSan;
#   tsan     build-tsan/: the coordinator, worker and process tests (tests/farm, and
#            tests/launch when it exists) under ThreadSanitizer.
# The sanitizers' options are the test presets' (CMakePresets.json).
#
#   scripts/test.sh [CTEST_ARGS...]                       the release stage, as CI runs it
#   VIVFARM_TEST_STAGES="release asan tsan" scripts/test.sh  every stage
#   VIVFARM_TEST_STAGES="release tsan" scripts/test.sh -R Coordinator
#
# CTEST_ARGS go to every stage's ctest. VIVFARM_BUILD_JOBS sets the build's and ctest's
# parallelism (default: the number of cores). ccache is used when it is installed.
set -euo pipefail
cd "$(dirname "$0")/.."

# The sanitizer stages are not yet in the default: the whole suite has not been
# measured under them inside CI's 40 minutes.
stages=${VIVFARM_TEST_STAGES:-release}
stages=${stages//,/ }
for stage in $stages; do
  case $stage in
    release | asan | tsan) ;;
    *) echo "test.sh: unknown stage '$stage' in VIVFARM_TEST_STAGES (release, asan, tsan)" >&2; exit 2 ;;
  esac
done
jobs=${VIVFARM_BUILD_JOBS:-$(nproc)}

bash scripts/install-deps.sh

configure_args=(-DVIVFARM_WERROR=ON)
if command -v ccache > /dev/null; then configure_args+=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi

run_stage() {
  local stage=$1
  shift
  local started=$SECONDS
  echo "test.sh: stage $stage"
  cmake --preset "$stage" "${configure_args[@]}" > /dev/null
  # The tsan test preset runs the label farm only, so its stage builds only those tests.
  local target=()
  if [ "$stage" = tsan ]; then target=(--target farm_tests); fi
  cmake --build --preset "$stage" -j "$jobs" "${target[@]}"
  ctest --preset "$stage" -j "$jobs" "$@"
  echo "test.sh: stage $stage passed in $((SECONDS - started)) s"
}

for stage in $stages; do
  run_stage "$stage" "$@"
done
