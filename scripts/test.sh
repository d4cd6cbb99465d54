#!/usr/bin/env bash
# Installs what is missing, builds what changed and runs the whole test suite (ctest over
# GoogleTest).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
scripts/build.sh
ctest --test-dir build --output-on-failure -j "$(nproc)" "$@"
