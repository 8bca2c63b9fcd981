#!/usr/bin/env bash
# The VM's benchmarks in one command (docs/vm.md "Peer benchmark"): builds what is missing, then, under the
# build lock of the shared machines (so no build runs beside the timings), renders the 1024x1024 Phong scene
#   - on the VM alone: `hlslc render samples/bench/phong1024.toml --bench N` (when the hlslc binary has --bench);
#   - through Mesa llvmpipe and the VM in one run, one thread and two: build/tests/hlslc_peer_bench (built only
#     when OSMesa, libosmesa6-dev, is installed).
# Each prints one JSON line.   scripts/bench.sh [frames]   (environment: BUILD_DIR=build, THREADS="1 2")
set -euo pipefail
cd "$(dirname "$0")/.."
FRAMES=${1:-11}
BUILD=${BUILD_DIR:-build}
LOCK=/tmp/hlslc-build.lock
[ -f "$BUILD/build.ninja" ] || cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
TARGETS="hlslc"
grep -q "hlslc_peer_bench" "$BUILD/build.ninja" && TARGETS="$TARGETS hlslc_peer_bench"
flock "$LOCK" ninja -C "$BUILD" $TARGETS >/dev/null
SCENE=samples/bench/phong1024.toml
for T in ${THREADS:-1 2}; do
  if "$BUILD/bin/hlslc" render --help 2>&1 | grep -q -- "--bench"; then
    echo "# hlslc render $SCENE --bench $FRAMES --threads $T"
    flock "$LOCK" "$BUILD/bin/hlslc" render "$SCENE" --bench "$FRAMES" --threads "$T"
  else
    echo "# hlslc render has no --bench in this build: skipped" >&2
  fi
  if [ -x "$BUILD/tests/hlslc_peer_bench" ]; then
    echo "# $BUILD/tests/hlslc_peer_bench $SCENE --frames $FRAMES --threads $T"
    flock "$LOCK" "$BUILD/tests/hlslc_peer_bench" "$SCENE" --frames "$FRAMES" --threads "$T"
  else
    echo "# no $BUILD/tests/hlslc_peer_bench (OSMesa, libosmesa6-dev, not found at configure time): skipped" >&2
  fi
done
