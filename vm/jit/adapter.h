// The JIT's one dependence on the interpreter's register layout and batch (vm/exec/machine.h): where each
// register file sits in the Machine's flat register array, the context a compiled shader gets, and the
// run-time helpers it calls (texture sampling through the interpreter's own code, libm through functions
// compiled with the same compiler flags as the interpreter). When the batch layout (machine.h "The batch
// layout") changes, this file and adapter.cpp change; translate.cpp only sees Layout and Ctx.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "vm/exec/engine.h"
#include "vm/exec/machine.h"

namespace hlslc::vm::jit {

constexpr int kFiles = 17;  // vm::File's enumerators

// Registers as the compiled code addresses them: register (file, index), component c, lane l is the float at
// regs[base[file] + index * regStride + c * compStride + l].
struct Layout {
  int lanes = kLanes;
  int64_t regStride = 4 * kLanes, compStride = kLanes;
  std::array<int64_t, kFiles> base{};
  std::array<int, kFiles> size{};  // registers per file (relative reads outside read 0)
};

// The layout of a Machine for `p`; false when the Machine's registers are not laid out as expected (then the
// JIT leaves the program to the interpreter).
bool LayoutOf(const Program& p, Layout& out);

// What a compiled shader gets (field offsets are read by translate.cpp through offsetof).
struct Ctx {
  float* regs;
  const float* cf;  // c#: 4 floats each
  int64_t nf;
  const int32_t* ci;  // i#: 4 ints each
  int64_t ni;
  const uint8_t* cb;  // b#: one byte each
  int64_t nb;
  void* machine;
  uint64_t stepLimit;
  uint64_t steps;   // out: instructions executed (as the interpreter counts them)
  uint64_t killed;  // in/out: texkill lanes (LaneMask bits)
  FragmentBatch* frag;  // a fused fragment function's batch (vm/exec/engine.h), else null
};

using ShaderFn = int32_t (*)(Ctx*);

struct Helper {
  const char* name;
  void* address;
};
// The run-time helpers' names and addresses (the engine defines them in the JIT's symbol table).
std::span<const Helper> Helpers();

// Runs `fn` over m's batch as the interpreter would (several threads may run one fn on their own Machines).
// With `frag`: a fused fragment function (Translate's FragmentLayout) over that batch.
ExecStatus Invoke(ShaderFn fn, Machine& m, FragmentBatch* frag = nullptr);

}  // namespace hlslc::vm::jit
