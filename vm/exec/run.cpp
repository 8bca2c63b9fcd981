// The batch interpreter, compiled once per SIMD target (Highway's foreach_target: the static baseline, whose plain
// loops gcc vectorises with x86-64's SSE2; AVX2; AVX-512) and chosen at run time by the CPU. Each instruction runs
// over the whole batch as plain loops over aligned fixed-size lane arrays, which the compiler vectorises for the
// target; sources resolve to pointers into the register file (a swizzle is a choice of component rows, no copy),
// only the components of the write mask are computed, and the result goes straight to the destination when it cannot
// alias a source. The operations and their order are the ones of the scalar definition (no FMA contraction:
// -ffp-contract=off), so every target gives the same bits.
//
// Numeric policy (docs/vm.md): rcp(0) = rsq(0) = FLT_MAX (the documented pseudo-code), rcp(1) = rsq(1) = 1
// exactly, log(0) = -FLT_MAX, log and rsq of |x|, pow(x, y) = |x|^y, nrm of a zero vector = 0, min/max with a
// NaN operand return src1, exp overflows to +inf, scalar instructions read the replicated component (w when the
// swizzle is not a replicate, as vs_1_1 hardware does).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "vm/exec/run.cpp"
#ifndef HWY_DISABLED_TARGETS
#define HWY_DISABLED_TARGETS (HWY_SSSE3 | HWY_SSE4 | HWY_AVX3_DL)
#endif
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "vm/exec/normalize.h"
#include "vm/exec/run.h"

HWY_BEFORE_NAMESPACE();
namespace hlslc::vm {
namespace HWY_NAMESPACE {
namespace {

#include "vm/exec/ops-inl.h"

}  // namespace

ExecStatus RunFloatTarget(Machine& m, int variant) {
  switch (variant) {
    case 0: return Interpreter<float, false, false>(m).Run();
    case 1: return Interpreter<float, true, false>(m).Run();
    case 2: return Interpreter<float, false, true>(m).Run();
    default: return Interpreter<float, true, true>(m).Run();
  }
}

ExecStatus RunDoubleTarget(Machine& m, int z) {
  return z ? Interpreter<double, true, true>(m).Run() : Interpreter<double, false, true>(m).Run();
}

}  // namespace HWY_NAMESPACE
}  // namespace hlslc::vm
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace hlslc::vm {
HWY_EXPORT(RunFloatTarget);
HWY_EXPORT(RunDoubleTarget);

ExecStatus RunFloat(Machine& m, bool round, bool zeroTimesInf) {
  return HWY_DYNAMIC_DISPATCH(RunFloatTarget)(m, (round ? 2 : 0) + (zeroTimesInf ? 1 : 0));
}
ExecStatus RunDouble(Machine& m, bool zeroTimesInf) { return HWY_DYNAMIC_DISPATCH(RunDoubleTarget)(m, zeroTimesInf ? 1 : 0); }
}  // namespace hlslc::vm
#endif
