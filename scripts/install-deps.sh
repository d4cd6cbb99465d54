#!/usr/bin/env bash
# Installs the Debian packages vivfarm builds and tests with, then the npm packages pinned in
# web/ (the live page's plotting library, built into the binary) and tests/browser/ (the
# browser tests' driver). Safe to run again: it only asks apt for what is missing, and npm
# only when a lock file changed. Needs root (or sudo) for apt.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake pkg-config
  libeigen3-dev            # dense small linear algebra in the solver
  libzmq3-dev cppzmq-dev   # coordinator <-> worker transport
  libprotobuf-dev protobuf-compiler  # wire schema (proto/)
  libsqlite3-dev sqlite3   # study storage
  libspdlog-dev            # logging
  libgtest-dev libgmock-dev  # tests
  libcli11-dev             # command-line parsing
  nlohmann-json3-dev       # JSON output (--json, status)
  libtomlplusplus-dev      # study spec files
  libmuparser-dev          # derived-field expressions in study specs
  libboost-dev             # Boost.Math: Student-t quantiles of the robust-study race
  libfftw3-dev             # FFTs of the wavelet spectra (analysis/)
  python3-pywt             # PyWavelets: the reference of the wavelet tests (tests/analysis/)
  libcpp-httplib-dev       # the coordinator's live page (web/): HTTP server
  chromium                 # headless browser of the browser tests (tests/browser/)
  librsvg2-dev libcairo2-dev  # `vivfarm report`: its SVG figures rendered to PNG (report/svg_to_png.cpp)
  fonts-dejavu-core        # the figures' font, the same in the PNGs on every machine
  slurm-wlm munge          # the one-node Slurm cluster test (deploy/)
  clang-format clang-tidy  # the layout test (architecture.format) and static analysis
)

# Node.js and npm install the pinned JavaScript packages; a Node.js from elsewhere (with its
# own npm) is kept as it is.
command -v node >/dev/null 2>&1 || packages+=(nodejs)
command -v npm >/dev/null 2>&1 || packages+=(npm)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all Debian packages present"
else
  echo "install-deps: installing ${missing[*]}"
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# npm ci installs exactly what each package-lock.json pins. It runs again only when the lock
# differs from the one it last installed (kept in node_modules/).
for dir in web tests/browser; do
  if cmp -s "$dir/package-lock.json" "$dir/node_modules/.installed-lock.json"; then
    echo "install-deps: $dir/node_modules up to date"
    continue
  fi
  echo "install-deps: npm ci in $dir"
  (cd "$dir" && npm ci --no-audit --no-fund --ignore-scripts)
  cp "$dir/package-lock.json" "$dir/node_modules/.installed-lock.json"
done
