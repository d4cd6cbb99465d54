#!/usr/bin/env bash
# Installs the Debian packages vivfarm builds and tests with. Safe to run again:
# it only asks apt for what is missing. Needs root (or sudo).
set -euo pipefail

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
  slurm-wlm munge          # the one-node Slurm cluster test (deploy/)
  clang-format clang-tidy  # the layout test (architecture.format) and static analysis
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
