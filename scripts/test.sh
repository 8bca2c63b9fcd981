#!/usr/bin/env bash
# Every test: set up, build, run the unit and golden tests; then the same under ASan + UBSan.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/packages.sh
# The peer benchmark (tests/bench/llvmpipe_peer.cpp, ctest peer: Mesa llvmpipe through OSMesa): optional, before
# setup.sh configures, so the build finds it.
install_packages optional libosmesa6-dev || echo "note: the peer benchmark and its test are skipped" >&2
# The optional LLVM JIT (vm/jit, docs/vm.md "JIT") is not in this run: its build, libLLVM's load at every hlslc
# start and its suites cost about 4 of CI's 30 minutes. scripts/jit.sh builds it (build-jit) and runs ctest jit and
# jit_unit; HLSLC_TEST_JIT=1 puts it into this run's main build instead.
JIT_ARGS="-DHLSLC_JIT=OFF"
if [ "${HLSLC_TEST_JIT:-0}" = 1 ] && install_packages optional llvm-19-dev; then JIT_ARGS="-DHLSLC_JIT=ON"; fi
CMAKE_ARGS="$JIT_ARGS" scripts/setup.sh
# The playground's browser test (tests/serve, ctest serve_browser) drives Debian's chromium with puppeteer-core,
# which `npm ci` installs from the npm registry: chromium, and node + npm when missing.
BROWSER_PKGS="chromium"
command -v node >/dev/null && command -v npm >/dev/null || BROWSER_PKGS="$BROWSER_PKGS nodejs npm"
install_packages optional $BROWSER_PKGS || echo "note: the browser test is skipped" >&2
ctest --test-dir build --output-on-failure -j2
BUILD_DIR=build-asan CMAKE_ARGS="-DHLSLC_SANITIZE=ON -DHLSLC_BENCHMARKS=OFF -DHLSLC_JIT=OFF" scripts/setup.sh
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 ctest --test-dir build-asan --output-on-failure -j2
# Fuzzing (docs/fuzzing.md): clang-19 + libFuzzer; build build-fuzz, run every target over its regression corpus
# (tests/fuzz/corpus/<target>/), then fuzz each for 20 s from seeds generated out of the tests. A crash fails.
FUZZ_PKGS="clang-19 libclang-rt-19-dev libfuzzer-19-dev"
install_packages required $FUZZ_PKGS
HLSLC=build/bin/hlslc FUZZ_JOBS=2 scripts/fuzz.sh ci 20
