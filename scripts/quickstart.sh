#!/usr/bin/env bash
# From a fresh clone: install what is missing, build, and run the demo study end to
# end on this machine (a coordinator and local workers, results in demo.db).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
workers=${VIVFARM_WORKERS:-$(nproc)}
exec build/bin/vivfarm run examples/studies/demo.toml --db demo.db --workers "$workers"
