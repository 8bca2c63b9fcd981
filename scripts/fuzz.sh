#!/usr/bin/env bash
# libFuzzer targets of hlslc (tests/fuzz, docs/fuzzing.md).
#
#   scripts/fuzz.sh build                    configure + build build-fuzz (clang-19, HLSLC_FUZZ=ON)
#   scripts/fuzz.sh seed                     generate seed corpora in build-fuzz/seeds/<target>/ from the tests
#   scripts/fuzz.sh regress [target...]      run each target once over tests/fuzz/corpus/<target>/ (must not crash)
#   scripts/fuzz.sh run <target> <seconds>   fuzz (nice 19, one process); new inputs in build-fuzz/corpus/<target>/,
#                                            crashes in build-fuzz/artifacts/<target>/
#   scripts/fuzz.sh minimize <target> <crash-file>   shrink a crashing input (-minimize_crash)
#   scripts/fuzz.sh ci [seconds]             build, seed, regress, then run every target for `seconds` (default 20)
#
# Targets: fuzz_compile (HLSL/.fx at every profile + fit), fuzz_asm (assembler round trip), fuzz_vm (bytecode
# loader, interpreter, a tiny draw), fuzz_scene (TOML scenes rendered at most 16x16), fuzz_fxo (the fx_2_0 effect
# binary reader and its listing).
# Environment: BUILD_DIR (default build-fuzz), FUZZ_JOBS (ninja -j, default 1), FUZZ_FLAGS (extra libFuzzer flags),
# FUZZ_TESTS=ON (the test programs too, for ctest under the sanitizers), FUZZ_WERROR=ON,
# HLSLC (the hlslc that compiles seed bytecode; default the instrumented one in build-fuzz).
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
B=${BUILD_DIR:-build-fuzz}
TARGETS="fuzz_compile fuzz_asm fuzz_vm fuzz_scene fuzz_fxo"
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1}
COMMON_FLAGS="-rss_limit_mb=2048 -timeout=10 -print_final_stats=1"

max_len() {
  case "$1" in
    fuzz_compile) echo 16384 ;;  # room for nesting past the parser's limits (X3095 at 256/1024 levels)
    fuzz_asm) echo 8192 ;;
    fuzz_vm) echo 8192 ;;
    fuzz_scene) echo 4096 ;;
    fuzz_fxo) echo 16384 ;;
    *) echo "unknown target '$1' (one of: $TARGETS)" >&2; exit 2 ;;
  esac
}

lock() {
  # Builds share the machine: one at a time (see README); no lock tool, no lock.
  # FUZZ_LOCK names the lock file (default /tmp/hlslc-build.lock); FUZZ_LOCK= (empty) builds without one.
  local lockfile=${FUZZ_LOCK-/tmp/hlslc-build.lock}
  if [ -n "$lockfile" ] && command -v flock >/dev/null; then flock "$lockfile" "$@"; else "$@"; fi
}

build() {
  # The seeds need an hlslc to compile bytecode: the instrumented one unless HLSLC names another.
  local tool=hlslc
  [ -n "${HLSLC:-}" ] && tool=
  # FUZZ_TESTS=ON builds the test programs too, instrumented the same way: CI runs its sanitizer suites in this
  # build (one instrumented build instead of two). FUZZ_WERROR=ON makes clang's warnings errors. -O1 with line
  # tables only: the sanitizers' usual setting, stack traces with file:line, and a third less compile time.
  local targets="fuzz $tool"
  [ "${FUZZ_TESTS:-OFF}" = ON ] && targets=all
  lock sh -c "CC=clang-19 CXX=clang++-19 cmake -S . -B '$B' -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHLSLC_FUZZ=ON \
              -DHLSLC_TESTS=${FUZZ_TESTS:-OFF} -DHLSLC_BENCHMARKS=OFF -DHLSLC_JIT=OFF -DHLSLC_WERROR=${FUZZ_WERROR:-OFF} \
              -DCMAKE_CXX_FLAGS_RELWITHDEBINFO='-O1 -gline-tables-only -DNDEBUG' \
              ${FUZZ_CMAKE_ARGS:-} >/dev/null && ninja -j${FUZZ_JOBS:-1} -C '$B' $targets"
}

seed() {
  local S=$B/seeds hlslc=${HLSLC:-$B/bin/hlslc}
  [ -x "$hlslc" ] || build
  [ -x "$hlslc" ] || { echo "no hlslc at $hlslc" >&2; exit 1; }
  rm -rf "$S"
  mkdir -p "$S"/fuzz_compile "$S"/fuzz_asm "$S"/fuzz_vm "$S"/fuzz_scene "$S"/fuzz_fxo
  # HLSL: the samples, the error cases, the cli inputs and every shader section of the execution tests.
  cp samples/*.fx tests/errors/*.hlsl tests/cli/*.fx "$S"/fuzz_compile/
  # The runaway-macro case expands 10^7 tokens before X1510: half a second per compilation, a timeout under the
  # sanitizers at the ~15 compilations the target runs per input.
  rm -f "$S"/fuzz_compile/x1510_runaway_macro.hlsl
  # Likewise the 1,040 nested exit guards before X3095 (0.13 s at one profile in a release build; past the 10 s
  # timeout at the target's every-profile compile under the sanitizers).
  rm -f "$S"/fuzz_compile/x3095_guards_too_deep.hlsl
  # And the nested loops unrolled up to the instruction limit before X3511 (0.4 s at one profile in a release build).
  rm -f "$S"/fuzz_compile/x3511_nested_too_large.hlsl "$S"/fuzz_compile/x3511_nested_while_too_large.hlsl
  # And the call tree inlined up to the instruction limit before X5608 (0.25 s at one profile in a release build).
  rm -f "$S"/fuzz_compile/x5608_inline_too_large.hlsl
  python3 - "$S"/fuzz_compile tests/exec/*.shader_test <<'PY'
import pathlib, sys
out = pathlib.Path(sys.argv[1])
for f in sys.argv[2:]:
    cur, n = None, 0
    for line in pathlib.Path(f).read_text().splitlines() + ["[end]"]:
        s = line.strip()
        if s.startswith("[") and s.endswith("]"):
            if cur is not None and cur.strip():
                (out / f"{pathlib.Path(f).stem}_{n:03d}.hlsl").write_text(cur)
                n += 1
            cur = "" if s.startswith("[pixel shader") or s.startswith("[vertex shader") else None
        elif cur is not None:
            cur += line + "\n"
PY
  # Assembly: every golden listing.
  for f in $(find samples tests -name '*.asm'); do cp "$f" "$S/fuzz_asm/$(echo "$f" | tr / _)"; done
  # Bytecode: the listings assembled, and every sample entry point compiled at its golden profile.
  for f in "$S"/fuzz_asm/*.asm; do
    "$hlslc" asm "$f" -o "$S/fuzz_vm/$(basename "$f" .asm).bin" >/dev/null 2>&1 || true
  done
  for f in samples/*.fx; do
    for p in vs_1_1 vs_2_0 vs_3_0; do "$hlslc" /nologo /T $p /E VS "$f" /Fo "$S/fuzz_vm/$(basename "$f").VS.$p.bin" >/dev/null 2>&1 || true; done
    for p in ps_1_1 ps_1_4 ps_2_0 ps_3_0; do "$hlslc" /nologo /T $p /E PS "$f" /Fo "$S/fuzz_vm/$(basename "$f").PS.$p.bin" >/dev/null 2>&1 || true; done
  done
  for f in "$S"/fuzz_compile/*.hlsl; do
    for p in ps_2_0 ps_3_0; do "$hlslc" /nologo /T $p /E main "$f" /Fo "$S/fuzz_vm/$(basename "$f" .hlsl).$p.bin" >/dev/null 2>&1 || true; done
  done
  # Effect binaries: every sample effect and golden effect (expressions included) written as fx_2_0.
  for f in samples/*.fx tests/golden/effect_*.fx; do "$hlslc" /nologo /T fx_2_0 "$f" /Fo "$S/fuzz_fxo/$(basename "$f" .fx).fxo" >/dev/null 2>&1 || true; done
  # Scenes: the samples' scenes (the harness's work directory holds copies of their effects).
  cp samples/*.toml "$S"/fuzz_scene/
  for t in $TARGETS; do echo "$t: $(ls "$S/$t" | wc -l) seeds in $S/$t"; done
}

regress() {
  local t fail=0
  for t in ${@:-$TARGETS}; do
    [ -x "$B/fuzz/$t" ] || build
    local files=(tests/fuzz/corpus/$t/*)
    [ -e "${files[0]}" ] || continue
    echo "== $t: ${#files[@]} regression inputs"
    if ! "$B/fuzz/$t" $COMMON_FLAGS -max_len=1000000 "${files[@]}" >"$B/regress-$t.log" 2>&1; then
      tail -60 "$B/regress-$t.log"
      echo "FAIL: $t crashes on its regression corpus (log: $B/regress-$t.log)" >&2
      fail=1
    fi
  done
  return $fail
}

run() {
  local t=$1 secs=${2:-60}
  max_len "$t" >/dev/null
  [ -x "$B/fuzz/$t" ] || build
  mkdir -p "$B/corpus/$t" "$B/artifacts/$t" "$B/seeds/$t"
  local dirs=("$B/corpus/$t" "$B/seeds/$t")
  [ -d "tests/fuzz/corpus/$t" ] && dirs+=("tests/fuzz/corpus/$t")
  local dict=()
  [ -f "tests/fuzz/$t.dict" ] && dict=(-dict="tests/fuzz/$t.dict")
  echo "== $t for ${secs}s (corpus $B/corpus/$t, crashes in $B/artifacts/$t/)"
  nice -n 19 "$B/fuzz/$t" $COMMON_FLAGS -max_len="$(max_len "$t")" -max_total_time="$secs" \
    -artifact_prefix="$B/artifacts/$t/" "${dict[@]}" ${FUZZ_FLAGS:-} "${dirs[@]}"
}

minimize() {
  local t=$1 crash=$2
  mkdir -p "$B/artifacts/$t"
  nice -n 19 "$B/fuzz/$t" -minimize_crash=1 -runs=20000 -timeout=10 -rss_limit_mb=2048 \
    -exact_artifact_path="$B/artifacts/$t/minimized-$(basename "$crash")" "$crash" || true
  echo "minimized: $B/artifacts/$t/minimized-$(basename "$crash")"
}

# One updating progress line on stderr, only when stderr is a terminal (never in pipes or CI logs).
progress() {
  if [ -t 2 ]; then printf '\r[%s/%s] %s\033[K' "$1" "$2" "$3" >&2; fi
}
progress_done() {
  if [ -t 2 ]; then printf '\r\033[K' >&2; fi
}

ci() {
  local secs=${1:-20} t fail=0 k=0 n pid rc elapsed
  n=$(echo $TARGETS | wc -w)
  build
  seed >/dev/null
  regress || fail=1
  for t in $TARGETS; do
    k=$((k + 1))
    mkdir -p "$B/artifacts/$t"
    touch "$B/artifacts/.ci-start"
    run "$t" "$secs" >"$B/ci-$t.log" 2>&1 &
    pid=$!
    elapsed=0
    while kill -0 "$pid" 2>/dev/null; do
      progress "$k" "$n" "fuzzing $t: ${elapsed}s of about ${secs}s"
      sleep 1
      elapsed=$((elapsed + 1))
    done
    rc=0
    wait "$pid" || rc=$?
    progress_done
    if [ "$rc" != 0 ]; then
      tail -60 "$B/ci-$t.log"
      echo "FAIL: $t found a crash in ${secs}s: $(find "$B/artifacts/$t" -type f -newer "$B/artifacts/.ci-start" | tr '\n' ' ')" >&2
      fail=1
    else
      grep -E '^stat::number_of_executed_units|^Done' "$B/ci-$t.log" | tr '\n' ' '; echo "($t)"
    fi
  done
  return $fail
}

cmd=${1:-}
shift || true
case "$cmd" in
  build) build ;;
  seed) seed ;;
  regress) regress "$@" ;;
  run) [ $# -ge 1 ] || { echo "usage: scripts/fuzz.sh run <target> <seconds>" >&2; exit 2; }; run "$@" ;;
  minimize) [ $# -eq 2 ] || { echo "usage: scripts/fuzz.sh minimize <target> <crash-file>" >&2; exit 2; }; minimize "$@" ;;
  ci) ci "$@" ;;
  *) sed -n '2,17p' "$0" | sed 's/^# \{0,1\}//'; exit 2 ;;
esac
