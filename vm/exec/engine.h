// The seam where another engine runs shaders instead of the interpreter (vm/jit, the optional LLVM JIT).
// vm::Draw asks a binding's engine for a runner once per draw and calls it for every batch; a runner executes
// the program over the Machine's batch registers exactly as Machine::Run would (same results, same status).
// An engine that cannot run a program under a model returns no runner, and the interpreter runs it.
#pragma once
#include <memory>

#include "vm/exec/machine.h"

namespace hlslc::vm {

class BatchRunner {
 public:
  virtual ~BatchRunner() = default;
  // Runs the program over m's batch: m's registers, constants, samplers, liveMask, killed, stepLimit, stats.
  virtual ExecStatus Run(Machine& m) = 0;
};

class ShaderEngine {
 public:
  virtual ~ShaderEngine() = default;
  // A runner for `p` under `n`, or nullptr (the interpreter runs it). `p` outlives the runner.
  virtual std::unique_ptr<BatchRunner> Prepare(const Program& p, const Numerics& n) = 0;
};

}  // namespace hlslc::vm
