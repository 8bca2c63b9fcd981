#!/usr/bin/env bash
# Installs the Debian 12 packages hlslc needs (as root) and configures + builds into build/.
set -euo pipefail
cd "$(dirname "$0")/.."
PKGS="cmake ninja-build g++ libfmt-dev catch2 python3 libpng-dev libtomlplusplus-dev libtinyobjloader-dev nlohmann-json3-dev libmpfr-dev libcpp-httplib-dev pkg-config libhwy-dev"
source scripts/packages.sh
install_packages required $PKGS
BUILD=${BUILD_DIR:-build}
cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHLSLC_WERROR=ON ${CMAKE_ARGS:-} >/dev/null
ninja -C "$BUILD"
