#!/usr/bin/env bash
# The optional LLVM 19 JIT (vm/jit, docs/vm.md "JIT"): installs llvm-19-dev (as root), builds build-jit with
# -DHLSLC_JIT=ON and runs its suites: jit (every exec test and sample scene through --jit-check, bit for bit against
# the interpreter) and jit_unit (every instruction and modifier over special values).
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/packages.sh
install_packages required llvm-19-dev
BUILD_DIR=build-jit CMAKE_ARGS="-DHLSLC_JIT=ON" scripts/setup.sh
ctest --test-dir build-jit --output-on-failure -R '^jit' -j2
