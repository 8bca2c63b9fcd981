// Program -> one LLVM function `int32_t name(Ctx*)` over a batch of lanes (vm/jit/adapter.h's Layout and Ctx),
// with the interpreter's semantics operation for operation (vm/exec/machine.cpp): the same order of floating-
// point operations, no contraction, the same special-value rules, masks and flow control as the interpreter's
// pc-level jumps (so the step count, aL and every register come out the same).
#pragma once
#include <string>

#include "vm/exec/machine.h"
#include "vm/jit/adapter.h"

namespace llvm {
class Module;
}

namespace hlslc::vm::jit {

// Adds the function to `m`; false with `why` when the program uses something the JIT does not translate
// (the interpreter runs it then). `chunkLanes`: the host's vector width in floats; straight-line programs
// without texture reads loop over chunks of that many lanes (the rest work on the whole batch at once).
// With `frag` (a pixel shader writing oC0 only): the fused fragment function of vm/exec/engine.h's
// FragmentLayout, called with Ctx::frag set: each chunk's interpolated inputs are computed from the batch's
// planes instead of loaded, and after the program its quads' depth test and colour write go to the tile buffers.
bool Translate(const Program& p, const Layout& layout, const std::string& name, llvm::Module& m, int chunkLanes,
               std::string& why, const FragmentLayout* frag = nullptr);

}  // namespace hlslc::vm::jit
