find_package(Catch2 REQUIRED)
# Catch2's main (about a minute of compile) once for every test program.
add_library(hlslc_catch_main OBJECT unit/main.cpp)
target_link_libraries(hlslc_catch_main PRIVATE Catch2::Catch2)
# Catch's own runner needs neither optimisation, debug info nor the sanitizers (the tests around it have them):
# -O0 -g0 takes its compile from 60 s (171 s under ASan) to about 15 s. The last flags given win.
target_compile_options(hlslc_catch_main PRIVATE -O0 -g0 $<$<BOOL:${HLSLC_SANITIZE}>:-fno-sanitize=all>
                       $<$<BOOL:${HLSLC_FUZZ}>:-fno-sanitize=all>)
find_package(Python3 REQUIRED COMPONENTS Interpreter)

add_executable(hlslc_unit_tests $<TARGET_OBJECTS:hlslc_catch_main> unit/test_pp.cpp unit/test_parse.cpp unit/test_passes.cpp
               unit/test_isa.cpp unit/test_compile.cpp unit/test_vm.cpp unit/test_profiles.cpp unit/test_raster.cpp
               unit/test_fold.cpp unit/test_scaling.cpp
               unit/test_scene.cpp unit/test_vm_numeric.cpp unit/test_limits.cpp unit/test_load.cpp unit/test_reflect.cpp
               unit/test_precision.cpp unit/test_ir_verify.cpp unit/test_structured.cpp unit/test_promote.cpp unit/test_flatten.cpp unit/test_flowgen.cpp
               unit/test_flow_choice.cpp unit/test_effect.cpp unit/test_effect_fxlc.cpp unit/test_vm_plan.cpp unit/test_unroll.cpp)
target_link_libraries(hlslc_unit_tests PRIVATE hlslc_driver hlslc_scene hlslc_reflect hlslc_effect Catch2::Catch2)
target_compile_definitions(hlslc_unit_tests PRIVATE HLSLC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME unit COMMAND hlslc_unit_tests)

add_test(NAME cli COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/run.py --hlslc $<TARGET_FILE:hlslc>)
add_test(NAME golden COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/golden/run.py --hlslc $<TARGET_FILE:hlslc>)

# Benchmarks (programs, not tests; docs/performance.md). The sanitizer build in CI leaves them out.
option(HLSLC_BENCHMARKS "Build the benchmark programs (tests/bench)" ON)
if(HLSLC_BENCHMARKS)
add_executable(hlslc_compile_bench bench/compile_bench.cpp)
target_link_libraries(hlslc_compile_bench PRIVATE hlslc_driver)
target_compile_definitions(hlslc_compile_bench PRIVATE HLSLC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(hlslc_scene_bench bench/render_bench.cpp)
target_link_libraries(hlslc_scene_bench PRIVATE hlslc_scene)
target_compile_definitions(hlslc_scene_bench PRIVATE HLSLC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(hlslc_scaling_bench bench/scaling_bench.cpp)
target_link_libraries(hlslc_scaling_bench PRIVATE hlslc_driver)
# The peer benchmark (docs/vm.md "Peer benchmark"): the same scene through Mesa llvmpipe (OSMesa) and the VM in one
# run. Optional: only with OSMesa (libosmesa6-dev, pkg-config 'osmesa'); the 'peer' test is a smoke test of its
# output (one small frame, the JSON's shape, the two images agree), never a timing.
find_package(PkgConfig QUIET)
if(PKG_CONFIG_FOUND)
  pkg_check_modules(OSMESA QUIET IMPORTED_TARGET osmesa)
endif()
if(OSMESA_FOUND)
  find_package(nlohmann_json REQUIRED)
  add_executable(hlslc_peer_bench bench/llvmpipe_peer.cpp)
  target_link_libraries(hlslc_peer_bench PRIVATE hlslc_scene nlohmann_json::nlohmann_json PkgConfig::OSMESA)
  target_compile_definitions(hlslc_peer_bench PRIVATE HLSLC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(TARGET hlslc_jit)  # --jit (JIT builds only)
    target_link_libraries(hlslc_peer_bench PRIVATE hlslc_jit)
    target_compile_definitions(hlslc_peer_bench PRIVATE HLSLC_PEER_JIT=1)
  endif()
  add_test(NAME peer COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/bench/peer_smoke.py
           --bench $<TARGET_FILE:hlslc_peer_bench> --out ${CMAKE_CURRENT_BINARY_DIR}/peer)
else()
  message(STATUS "OSMesa (libosmesa6-dev) not found: hlslc_peer_bench and the 'peer' test are skipped")
endif()
endif()
add_test(NAME exec COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/exec/run.py --hlslc $<TARGET_FILE:hlslc>)
# Every intrinsic (kCore, kMath, kTex) has an executed probe in tests/exec at ps_2_0, ps_3_0, vs_2_0 and vs_3_0
# where it applies, and a negative test (X4532) at every profile that cannot do it (issue 8).
add_test(NAME intrinsic_coverage COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/exec/coverage.py --check all
         --check-restrictions)
# The syntax coverage table of docs/language.md: every test it cites exists and contains the row's text.
add_test(NAME language_coverage COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/exec/coverage.py --check-docs)
# --threads 2 and 3 give the bytes of --threads 1 for every sample under every model (docs/vm.md "Threads").
add_test(NAME threads COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/threads/run.py --hlslc $<TARGET_FILE:hlslc>)
# Issue 7's probes (flow control, int/bool, functions, relative addressing at every profile, vertex shaders too):
# runs listed in tests/exec7/xfail.txt may fail (the compiler cannot do them yet); every other run must pass.
add_test(NAME exec7 COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/exec7/run.py --hlslc $<TARGET_FILE:hlslc>)
add_test(NAME scene COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/scene/run.py --hlslc $<TARGET_FILE:hlslc>)
# Differential checks (no expected values): folding vs the VM, ps_2_0 vs ps_3_0, /Od vs /O3, asm round trip.
add_test(NAME diff COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/diff/run.py --hlslc $<TARGET_FILE:hlslc>)
set(HLSLC_IMAGE_FLAGS "")
if(HLSLC_SANITIZE)
  set(HLSLC_IMAGE_FLAGS --no-memory-check)  # ASan's shadow memory is not the renderer's
endif()
add_test(NAME images COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/images/run.py --hlslc $<TARGET_FILE:hlslc>
         --out ${CMAKE_CURRENT_BINARY_DIR}/images ${HLSLC_IMAGE_FLAGS})

# hlslc trade (compiler/trade): metrics, variants, output forms, and the stability cases at the extremes.
add_executable(hlslc_trade_tests $<TARGET_OBJECTS:hlslc_catch_main> trade/test_trade.cpp trade/test_stability.cpp)
target_link_libraries(hlslc_trade_tests PRIVATE hlslc_trade Catch2::Catch2)
target_compile_definitions(hlslc_trade_tests PRIVATE HLSLC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME trade COMMAND hlslc_trade_tests)
add_test(NAME trade_cli COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/trade/run.py --hlslc $<TARGET_FILE:hlslc>)
add_test(NAME reflect COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/reflect/run.py --hlslc $<TARGET_FILE:hlslc>)
# The install and the CMake package: a consumer project builds with find_package(hlslc) + hlslc_add_shaders.
find_program(HLSLC_NINJA NAMES ninja ninja-build)
if(HLSLC_NINJA)
  add_test(NAME package COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/package/run.py
           --build ${PROJECT_BINARY_DIR} --cmake ${CMAKE_COMMAND} --ninja ${HLSLC_NINJA} --cxx ${CMAKE_CXX_COMPILER})
endif()
# Build integration on the command line: SARIF, depfiles, batch compiles and their progress line.
add_test(NAME cli-build COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/build_integration.py
         --hlslc $<TARGET_FILE:hlslc>)
target_sources(hlslc_unit_tests PRIVATE unit/test_progress.cpp)

# The playground (hlslc serve): the JSON endpoints over HTTP (fast, no browser), and the page driven in headless
# Chromium with puppeteer-core (tests/serve/run_browser.py; exit 77 = skipped when chromium, node or npm is missing).
add_test(NAME serve COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/serve/api.py --hlslc $<TARGET_FILE:hlslc>)
add_test(NAME serve_browser COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/serve/run_browser.py
         --hlslc $<TARGET_FILE:hlslc> --work ${CMAKE_CURRENT_BINARY_DIR}/serve_browser)
set_tests_properties(serve_browser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
# The VM's per-operation accuracy against MPFR (docs/accuracy.md); skipped without libmpfr-dev.
add_subdirectory(accuracy)

# The optional JIT (HLSLC_JIT=ON, vm/jit): its instructions against the interpreter's, bit for bit (jit_unit),
# and every exec test and sample scene rendered on both engines and compared (jit).
if(TARGET hlslc_jit)
  add_executable(hlslc_jit_tests $<TARGET_OBJECTS:hlslc_catch_main> jit/test_jit.cpp)
  target_link_libraries(hlslc_jit_tests PRIVATE hlslc_jit Catch2::Catch2)
  add_test(NAME jit_unit COMMAND hlslc_jit_tests)
  add_test(NAME jit COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/jit/run.py --hlslc $<TARGET_FILE:hlslc>)
  if(HLSLC_BENCHMARKS)
    add_executable(hlslc_jit_bench bench/jit_bench.cpp)
    target_link_libraries(hlslc_jit_bench PRIVATE hlslc_scene hlslc_jit)
    target_compile_definitions(hlslc_jit_bench PRIVATE HLSLC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
endif()
