#!/usr/bin/env bash
# Every test: set up, build, run the unit and golden tests; then the same under ASan + UBSan.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
ctest --test-dir build --output-on-failure
BUILD_DIR=build-asan CMAKE_ARGS="-DHLSLC_SANITIZE=ON" scripts/setup.sh
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 ctest --test-dir build-asan --output-on-failure
