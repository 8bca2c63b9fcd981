#!/usr/bin/env bash
# Regenerates the generated tables of docs/accuracy.md ("Per-operation accuracy"): builds hlslc_accuracy (it needs
# libmpfr-dev; scripts/setup.sh installs it) and runs it over every model with the full sample count.
#   SAMPLES=N    results per op and domain (default 65536)
#   BUILD_DIR    the build directory (default build; configured like scripts/setup.sh when missing)
#   NINJA        the ninja command (default ninja; e.g. "flock /tmp/hlslc-build.lock ninja" on a shared machine)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${BUILD_DIR:-build}
SAMPLES=${SAMPLES:-65536}
NINJA=${NINJA:-ninja}
if [ ! -f "$BUILD/build.ninja" ]; then
  cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHLSLC_WERROR=ON ${CMAKE_ARGS:-} >/dev/null
fi
targets=$($NINJA -C "$BUILD" -t targets all)  # (not piped into grep -q: with pipefail, ninja's SIGPIPE would fail it)
if ! grep -q '^hlslc_accuracy:' <<<"$targets"; then
  echo "accuracy.sh: no hlslc_accuracy target: MPFR (libmpfr-dev) was not found when $BUILD was configured" >&2
  exit 1
fi
$NINJA -C "$BUILD" hlslc_accuracy
"$BUILD/tests/accuracy/hlslc_accuracy" --samples "$SAMPLES" --update-doc docs/accuracy.md
echo "docs/accuracy.md: tables regenerated ($SAMPLES samples per op and domain)"
