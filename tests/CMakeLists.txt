find_package(Catch2 REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter)

add_executable(hlslc_unit_tests unit/main.cpp unit/test_pp.cpp unit/test_parse.cpp unit/test_passes.cpp
               unit/test_isa.cpp unit/test_compile.cpp unit/test_vm.cpp unit/test_profiles.cpp unit/test_raster.cpp
               unit/test_fold.cpp unit/test_scaling.cpp
               unit/test_scene.cpp unit/test_vm_numeric.cpp unit/test_limits.cpp unit/test_load.cpp
               unit/test_precision.cpp)
target_link_libraries(hlslc_unit_tests PRIVATE hlslc_driver hlslc_scene Catch2::Catch2)
target_compile_definitions(hlslc_unit_tests PRIVATE HLSLC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME unit COMMAND hlslc_unit_tests)

add_test(NAME cli COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/run.py --hlslc $<TARGET_FILE:hlslc>)
add_test(NAME golden COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/golden/run.py --hlslc $<TARGET_FILE:hlslc>)

add_executable(hlslc_compile_bench bench/compile_bench.cpp)
target_link_libraries(hlslc_compile_bench PRIVATE hlslc_driver)
target_compile_definitions(hlslc_compile_bench PRIVATE HLSLC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME exec COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/exec/run.py --hlslc $<TARGET_FILE:hlslc>)
add_test(NAME scene COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/scene/run.py --hlslc $<TARGET_FILE:hlslc>)
# Differential checks (no expected values): folding vs the VM, ps_2_0 vs ps_3_0, /Od vs /O3, asm round trip.
add_test(NAME diff COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/diff/run.py --hlslc $<TARGET_FILE:hlslc>)
set(HLSLC_IMAGE_FLAGS "")
if(HLSLC_SANITIZE)
  set(HLSLC_IMAGE_FLAGS --no-memory-check)  # ASan's shadow memory is not the renderer's
endif()
add_test(NAME images COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/images/run.py --hlslc $<TARGET_FILE:hlslc>
         --out ${CMAKE_CURRENT_BINARY_DIR}/images ${HLSLC_IMAGE_FLAGS})
add_executable(hlslc_scene_bench bench/render_bench.cpp)
target_link_libraries(hlslc_scene_bench PRIVATE hlslc_scene)
target_compile_definitions(hlslc_scene_bench PRIVATE HLSLC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(hlslc_scaling_bench bench/scaling_bench.cpp)
target_link_libraries(hlslc_scaling_bench PRIVATE hlslc_driver)
# The VM's per-operation accuracy against MPFR (docs/accuracy.md); skipped without libmpfr-dev.
add_subdirectory(accuracy)
