// Where another engine runs shaders instead of the interpreter (vm/jit, the optional LLVM JIT): vm::Draw asks
// a binding's engine for a runner once per draw and sets it as the Machine's runner (Machine::Run's seam); a
// runner executes the program over the batch exactly as the interpreter would (same results, same status).
// An engine that cannot run a program under a model returns no runner, and the interpreter runs it.
#pragma once
#include <memory>

#include "vm/exec/machine.h"

namespace hlslc::vm {

// A runner executes a program over a Machine's batch (machine.h's ShaderRunner: Draw sets Machine::runner).
using BatchRunner = ShaderRunner;

class ShaderEngine {
 public:
  virtual ~ShaderEngine() = default;
  // A runner for `p` under `n`, or nullptr (the interpreter runs it). `p` outlives the runner.
  virtual std::unique_ptr<BatchRunner> Prepare(const Program& p, const Numerics& n) = 0;
};

}  // namespace hlslc::vm
