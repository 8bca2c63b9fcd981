// Shared by the machine (vm/exec/machine.cpp) and its interpreter (vm/exec/run.cpp, compiled once per SIMD
// target with Highway's dynamic dispatch): the register file sizes and the entry points of the interpreter.
#pragma once
#include "vm/exec/machine.h"

namespace hlslc::vm {

// Registers per file, in File order: the layout of Machine::regs_ (machine.h, "The batch layout").
inline constexpr int kFileSizes[] = {32, 16, 8, 0, 0, 0, 0, 3, 2, 12, 4, 1, 1, 1, 1, 2, 0};

// A value as the model stores it (fp24/fp16 models: every pixel shader value; pp: only _pp results and inputs).
template <class T> T RoundAs(T x, bool fp24) {
  if (fp24) return T(RoundFp24(double(x)));
  return T(RoundFp16(double(x)));
}

// The interpreter over the batch: the float engine (fp32, fp16, pp; `round`: a model that rounds) and the double
// engine (fp24, ref). `zeroTimesInf`: ZeroTimesInf::Zero. The best SIMD target of the CPU is chosen at run time.
ExecStatus RunFloat(Machine& m, bool round, bool zeroTimesInf);
ExecStatus RunDouble(Machine& m, bool zeroTimesInf);

}  // namespace hlslc::vm
