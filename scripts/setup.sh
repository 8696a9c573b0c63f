#!/usr/bin/env bash
# Installs, idempotently, every Debian package binpick needs to build, test and run.
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev nlohmann-json3-dev libcli11-dev libfmt-dev libboost-dev
  libmujoco-dev libmujoco-samples libosmesa6-dev libassimp-dev
  libstb-dev libtbb-dev libpng-dev python3
  pybind11-dev python3-dev python3-numpy python3-pytest
  googletest libgtest-dev libgmock-dev libbenchmark-dev
  clang libclang-rt-14-dev ccache
  slurm-wlm munge
  chromium libjs-three
  pcl-tools
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -q
  $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
# The browser tests' driver (tests/browser/): playwright-core, pinned by the lock file
# (a version that runs on bookworm's Node 18 too); it never downloads a browser (the
# tests run Debian's /usr/bin/chromium). Node and npm are not installed here.
if command -v npm > /dev/null; then
  here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
  (cd "$here/tools/browser" && PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --no-audit --no-fund --ignore-scripts)
fi
