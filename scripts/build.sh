#!/usr/bin/env bash
# Configures (once) and builds vivfarm into build/; the CLI lands at build/bin/vivfarm.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${VIVFARM_BUILD_JOBS:-$(nproc)}
if [ ! -f build/CMakeCache.txt ]; then
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
fi
cmake --build build -j "$jobs"
