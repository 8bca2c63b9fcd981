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
target_link_libraries(hlslc_vm PUBLIC hlslc_isa PRIVATE hwy::hwy Threads::Threads)
target_compile_options(hlslc_vm PRIVATE -ffp-contract=off)
# The kernels: -O3 (vectorisation), and no errno from sqrt nor trapping FP (neither changes a result: they let
# sqrt and guarded divisions vectorise).
set_source_files_properties(exec/run.cpp raster/tile.cpp PROPERTIES COMPILE_OPTIONS "-O3;-fno-math-errno;-fno-trapping-math")
