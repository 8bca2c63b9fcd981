#!/usr/bin/env bash
# Installs the Debian 12 packages hlslc needs (as root) and configures + builds into build/.
set -euo pipefail
cd "$(dirname "$0")/.."
PKGS="cmake ninja-build g++ libfmt-dev catch2 python3 libpng-dev libtomlplusplus-dev libtinyobjloader-dev nlohmann-json3-dev libmpfr-dev libcpp-httplib-dev pkg-config"
missing=""
for p in $PKGS; do dpkg -s "$p" >/dev/null 2>&1 || missing="$missing $p"; done
if [ -n "$missing" ]; then
  if [ "$(id -u)" = 0 ]; then
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $missing
  else
    echo "missing Debian packages:$missing (run as root or: sudo apt-get install$missing)" >&2
    exit 1
  fi
fi
BUILD=${BUILD_DIR:-build}
cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHLSLC_WERROR=ON ${CMAKE_ARGS:-} >/dev/null
ninja -C "$BUILD"
