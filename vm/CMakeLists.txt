# The instruction set belongs to the machine: a leaf library that includes nothing else of ours.
add_library(hlslc_isa STATIC isa/isa.cpp isa/encode.cpp isa/decode.cpp isa/disasm.cpp isa/ctab.cpp isa/assemble.cpp)
target_include_directories(hlslc_isa PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hlslc_isa PUBLIC fmt::fmt)

# The shader core of the virtual GPU: validation, pre-decoding, the batch interpreter, texture sampling.
add_library(hlslc_vm STATIC exec/load.cpp exec/machine.cpp exec/texture.cpp raster/pipeline.cpp)
target_link_libraries(hlslc_vm PUBLIC hlslc_isa)
