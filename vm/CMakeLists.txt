# The instruction set belongs to the machine: a leaf library that includes nothing else of ours.
add_library(hlslc_isa STATIC isa/isa.cpp isa/encode.cpp isa/decode.cpp isa/disasm.cpp isa/ctab.cpp isa/assemble.cpp)
hlslc_headers(hlslc_isa vm/isa)
target_link_libraries(hlslc_isa PUBLIC fmt::fmt)

# The shader core of the virtual GPU: validation, pre-decoding, the batch interpreter, texture sampling.
add_library(hlslc_vm STATIC exec/load.cpp exec/numerics.cpp exec/machine.cpp exec/texture.cpp raster/pipeline.cpp)
hlslc_headers(hlslc_vm vm/exec vm/raster)
# profiles/: the flow-control nesting limits the loader validates (the checker's data, FlowLimitsFor).
target_link_libraries(hlslc_vm PUBLIC hlslc_isa hlslc_profiles)
