#!/usr/bin/env bash
# Configures (once, with the release preset) and builds vivfarm into build/; the CLI lands
# at build/bin/vivfarm. ccache is used when it is installed.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${VIVFARM_BUILD_JOBS:-$(nproc)}
if [ ! -f build/CMakeCache.txt ]; then
  configure_args=()
  if command -v ccache > /dev/null; then configure_args+=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
  cmake --preset release "${configure_args[@]}"
fi
cmake --build --preset release -j "$jobs"
