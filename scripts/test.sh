#!/usr/bin/env bash
# Builds what changed and runs the whole test suite (ctest over GoogleTest).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh
ctest --test-dir build --output-on-failure -j "$(nproc)" "$@"
