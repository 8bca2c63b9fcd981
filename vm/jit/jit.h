// The optional LLVM 19 ORC JIT of shader bytecode (CMake option HLSLC_JIT, docs/vm.md "JIT"): each
// pre-decoded program (vm::Program) becomes one native function over a batch of lanes, SoA vectors of the
// batch's width, compiled for the CPU it runs on. Results are bit-identical to the interpreter's in the fp32
// model; under any other model (fp24, fp16, pp, ref, math d3d9, 0 * inf = 0) and for ps_1_x the engine returns
// no runner and the interpreter runs the shader.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "vm/exec/engine.h"

namespace hlslc::vm::jit {

class Engine : public ShaderEngine {
 public:
  // nullptr with `error` when LLVM cannot JIT for this machine.
  static std::unique_ptr<Engine> Create(std::string& error);
  ~Engine() override;
  // A compiled runner (cached per program), or nullptr: the interpreter runs it; `why` says why not.
  std::unique_ptr<BatchRunner> Prepare(const Program& p, const Numerics& n, std::string& why);
  std::unique_ptr<BatchRunner> Prepare(const Program& p, const Numerics& n) override {
    std::string why;
    return Prepare(p, n, why);
  }
  // The CPU LLVM compiles for and the lanes per batch (for reports).
  std::string Target() const;
  // The optimized IR of the last program compiled (tests, debugging).
  const std::string& LastIr() const;
  bool keepIr = false;
  // Since the caller last cleared them: the programs Prepare gave a runner, and why the others got none.
  int prepared = 0;
  std::vector<std::string> fallbacks;
  // The fused fragment stage (ShaderRunner::PrepareFragments, vm/exec/engine.h): on unless cleared (then the
  // rasterizer interpolates and writes around the compiled pixel shader, as before the fused stage).
  bool fragments = true;
  // Since the caller last cleared it: the PrepareFragments calls that got a fused function (one per draw and
  // thread; tile workers call it concurrently, so read it only after the draws).
  int fragmentStages = 0;

  struct State;  // (opaque)

 private:
  Engine();
  std::unique_ptr<BatchRunner> Compile(const Program& p, std::string& why);
  std::unique_ptr<State> s_;
};

}  // namespace hlslc::vm::jit
