#!/usr/bin/env bash
# Every test: set up, build, run every suite; then the compiler/VM suites under ASan + UBSan (clang), and the fuzzers.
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
# Sanitizers and fuzzing in one instrumented build (docs/fuzzing.md): clang-19 with ASan + UBSan + libFuzzer's
# coverage, the test programs included (FUZZ_TESTS=ON). The suites that exercise the compiler, the VM and the
# scenes run under the sanitizers; the ones that only drive the tool's plumbing (diff against the golden tool
# output, the threads' bit-identity, the browser, the install and CMake package, the peer benchmark) ran above.
FUZZ_PKGS="clang-19 libclang-rt-19-dev libfuzzer-19-dev"
install_packages required $FUZZ_PKGS
export FUZZ_TESTS=ON FUZZ_WERROR=ON FUZZ_JOBS=2 HLSLC=build/bin/hlslc
scripts/fuzz.sh build
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --test-dir build-fuzz --output-on-failure -j2 -E '^(diff|threads|serve_browser|package|cli-build|peer|jit.*)$'
# Then every fuzz target over its regression corpus (tests/fuzz/corpus/<target>/), and 20 s of fuzzing each from
# seeds generated out of the tests. A crash fails.
scripts/fuzz.sh ci 20
