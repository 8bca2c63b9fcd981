# The instruction set belongs to the machine: a leaf library that includes nothing else of ours.
add_library(hlslc_isa STATIC isa/isa.cpp isa/encode.cpp isa/decode.cpp isa/disasm.cpp isa/ctab.cpp isa/assemble.cpp)
hlslc_headers(hlslc_isa vm/isa)
target_link_libraries(hlslc_isa PUBLIC fmt::fmt)

# The shader core of the virtual GPU: validation, pre-decoding, the batch interpreter, texture sampling.
# The interpreter (exec/run.cpp) is compiled once per SIMD target and dispatched at run time by Highway
# (docs/vm.md "Speed"); no FMA contraction anywhere in the VM, so every target gives the same bits.
find_package(hwy REQUIRED CONFIG)
find_package(Threads REQUIRED)
add_library(hlslc_vm STATIC exec/load.cpp exec/numerics.cpp exec/machine.cpp exec/run.cpp exec/texture.cpp
            raster/pipeline.cpp raster/setup.cpp raster/tile.cpp)
hlslc_headers(hlslc_vm vm/exec vm/raster)
# profiles/: the flow-control nesting limits the loader validates (the checker's data, FlowLimitsFor).
target_link_libraries(hlslc_vm PUBLIC hlslc_isa hlslc_profiles PRIVATE hwy::hwy Threads::Threads)
target_compile_options(hlslc_vm PRIVATE -ffp-contract=off)
# The kernels: -O3 (vectorisation), and no errno from sqrt nor trapping FP (neither changes a result: they let
# sqrt and guarded divisions vectorise).
set_source_files_properties(exec/run.cpp raster/tile.cpp PROPERTIES COMPILE_OPTIONS "-O3;-fno-math-errno;-fno-trapping-math")
# Sanitizer and fuzz builds check the code, not its speed: they compile Highway's baseline target only
# (HWY_COMPILE_ONLY_STATIC). Every target gives the same bits, and run.cpp for three targets under ASan took 8 of
# CI's 30 minutes.
# HLSLC_HWY_BASELINE=ON does the same for a normal build: its images, compared with those of a build that
# dispatches to AVX2 or AVX-512, check that every target gives the same bits.
option(HLSLC_HWY_BASELINE "Compile only Highway's static baseline target for the VM kernels (HWY_SCALAR with Highway 1.0 on x86-64)" OFF)
if(HLSLC_SANITIZE OR HLSLC_FUZZ OR HLSLC_HWY_BASELINE)
  target_compile_definitions(hlslc_vm PRIVATE HWY_COMPILE_ONLY_STATIC=1)
endif()

# The optional LLVM ORC JIT of the bytecode (vm/jit, docs/vm.md "JIT"): HLSLC_JIT=ON needs Debian's llvm-19-dev.
# LLVM is linked here only; without the option nothing of LLVM is searched for, built or linked.
option(HLSLC_JIT "Build the LLVM 19 ORC JIT of shader bytecode (vm/jit; needs llvm-19-dev)" OFF)
if(HLSLC_JIT)
  # LLVM's version file accepts only an exact major.minor, so the major version is checked here.
  find_package(LLVM REQUIRED CONFIG HINTS /usr/lib/llvm-19/lib/cmake/llvm)
  if(NOT LLVM_VERSION_MAJOR EQUAL 19)
    message(FATAL_ERROR "HLSLC_JIT needs LLVM 19 (Debian: llvm-19-dev), found ${LLVM_PACKAGE_VERSION} in ${LLVM_DIR}")
  endif()
  message(STATUS "HLSLC_JIT: LLVM ${LLVM_PACKAGE_VERSION} from ${LLVM_DIR}")
  add_library(hlslc_jit STATIC jit/engine.cpp jit/translate.cpp jit/adapter.cpp)
  hlslc_headers(hlslc_jit vm/jit)
  target_link_libraries(hlslc_jit PUBLIC hlslc_vm PRIVATE LLVM)
  # LLVM's headers are not ours: no warnings from them
  target_include_directories(hlslc_jit SYSTEM PRIVATE ${LLVM_INCLUDE_DIRS})
  separate_arguments(HLSLC_LLVM_DEFS NATIVE_COMMAND "${LLVM_DEFINITIONS}")
  target_compile_definitions(hlslc_jit PRIVATE ${HLSLC_LLVM_DEFS})
  target_compile_definitions(hlslc_jit PUBLIC HLSLC_HAVE_JIT=1)
endif()
