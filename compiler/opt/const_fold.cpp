// Constant folding: operations on constants become constants (ir::Evaluate holds the rules, computed the way
// this target's code computes them), plus the algebraic identities that hold bit for bit for every input:
// x*1 -> x, x + (-0) -> x, -(-x) -> x, sat(sat(x)) -> sat(x), x*2 -> x+x (no constant register), and
// max(b, 0) -> b, min(b, 1) -> b for a value b that is exactly 0 or 1 (a comparison).
// One identity is folded although it is exact only up to the sign of zero, as fxc folds it: x + (+0) -> x
// (-0 + +0 is +0; every other x, NaN and infinities included, is unchanged). It is the first step of every
// accumulation (`float4 c = 0; c += tex2D(...)`), and no D3D9 instruction tells +0 from -0 except rcp/rsq,
// whose result for 0 is infinity of the zero's sign (docs/vm.md, "Signed zeros").
// Not folded, because it is not exact: x*0 -> 0 (inf*0 and NaN*0 are NaN, a negative x gives -0).
// Also: a Lrp the front end marked as a select (ir::kLrpPick, kLrpSelect) on a constant 0/1 weight is its picked
// operand; UniformIndexed at a constant index is the register (Uniform); a Load/Store at a constant index is of
// that element (clamped, as the index is).
#include <algorithm>
#include <cmath>

#include "compiler/opt/pass.h"

namespace hlslc::opt {

namespace {
// True when every component of v is exactly +0 or 1: comparisons (slt/sge, a cmp choosing between constants 0
// and 1) and min/max/mul of such values (the front end's and/or of conditions and break flags).
bool IsZeroOne(const ir::Function& f, ir::ValueId v, int depth = 0) {
  const ir::Inst& in = f.insts[v];
  auto constZeroOne = [&](ir::ValueId c) {
    const ir::Inst& k = f.insts[c];
    if (k.op != ir::Op::Const) return false;
    for (int i = 0; i < k.width; ++i)
      if (!((k.f[size_t(i)] == 0.0f && !std::signbit(k.f[size_t(i)])) || k.f[size_t(i)] == 1.0f)) return false;
    return true;
  };
  switch (in.op) {
    case ir::Op::Slt:
    case ir::Op::Sge: return true;
    case ir::Op::Const: return constZeroOne(v);
    case ir::Op::Cmp: return constZeroOne(in.args[1]) && constZeroOne(in.args[2]);
    case ir::Op::Swizzle: return depth < 8 && IsZeroOne(f, in.args[0], depth + 1);
    case ir::Op::Min:
    case ir::Op::Max:
    case ir::Op::Mul:
      return depth < 8 && IsZeroOne(f, in.args[0], depth + 1) && IsZeroOne(f, in.args[1], depth + 1);
    default: return false;
  }
}
}  // namespace

bool ConstFold(ir::Function& f, const PassContext& ctx) {
  bool changed = false;
  const ir::EvalTarget target = EvalTargetOf(ctx);
  Forwarder fwd(f.insts.size());
  for (size_t i = 0; i < f.insts.size(); ++i) {
    ir::Inst& in = f.insts[i];
    if (in.dead || in.op == ir::Op::Const) continue;
    fwd.Resolve(in);
    // breakif 0 never leaves the loop
    if (in.op == ir::Op::BreakIf && IsSplat(f, in.args[0], 0.0f)) {
      in.dead = true;
      changed = true;
      continue;
    }
    // a select the front end marked (ir::kLrpPick, kLrpSelect) on a constant 0/1 weight is the picked operand
    if (in.op == ir::Op::Lrp && in.param != 0 && f.insts[in.args[0]].op == ir::Op::Const &&
        !(in.param == ir::kLrpSelect && f.insts[in.args[1]].op == ir::Op::Const &&
          f.insts[in.args[2]].op == ir::Op::Const)) {
      const ir::Inst& w = f.insts[in.args[0]];
      bool uniform = w.f[0] == 0 || w.f[0] == 1;
      for (int k = 1; k < w.width; ++k) uniform = uniform && w.f[size_t(k)] == w.f[0];
      ir::ValueId pick = w.f[0] == 1 ? in.args[1] : in.args[2];
      if (uniform && f.insts[pick].width == in.width) {
        fwd.Replace(ir::ValueId(i), pick);
        in.dead = true;
        changed = true;
        continue;
      }
    }
    // a uniform register at a constant index, a variable's element at a constant index
    if (in.op == ir::Op::UniformIndexed && f.insts[in.args[0]].op == ir::Op::Const) {
      float x = f.insts[in.args[0]].f[0];
      int reg = in.param2 + int(x);
      if (x == std::floor(x) && reg >= 0 && reg < f.uniforms[size_t(in.param)].regCount) {
        in.op = ir::Op::Uniform;
        in.param2 = reg;
        in.args.clear();
        changed = true;
        continue;
      }
    }
    if (((in.op == ir::Op::Load && in.args.size() == 1) || (in.op == ir::Op::Store && in.args.size() == 2)) &&
        f.insts[in.args.back()].op == ir::Op::Const) {
      int e = in.param2 + int(f.insts[in.args.back()].f[0]);
      in.param2 = std::clamp(e, 0, f.vars[size_t(in.param)].elements - 1);
      in.args.erase(in.args.end() - 1);
      changed = true;
      continue;
    }
    if (auto v = ir::Evaluate(f, in, &target)) {
      in.op = ir::Op::Const;
      in.f = *v;
      in.args.clear();
      changed = true;
      continue;
    }
    auto replaceBy = [&](ir::ValueId to) {
      if (f.insts[to].width != in.width) return false;
      fwd.Replace(ir::ValueId(i), to);
      in.dead = true;
      return true;
    };
    if (in.op == ir::Op::Mul) {
      for (int k = 0; k < 2 && !in.dead; ++k) {
        ir::ValueId x = in.args[size_t(k)], y = in.args[size_t(1 - k)];
        if (IsSplat(f, y, 1.0f) && replaceBy(x)) changed = true;
        else if (IsSplat(f, y, 2.0f) && f.insts[x].width == in.width) {
          in.op = ir::Op::Add;
          in.args = {x, x};
          changed = true;
          break;
        }
      }
    } else if (in.op == ir::Op::Add) {
      for (int k = 0; k < 2 && !in.dead; ++k)
        if ((IsSplat(f, in.args[size_t(1 - k)], -0.0f) || IsSplat(f, in.args[size_t(1 - k)], 0.0f)) &&
            replaceBy(in.args[size_t(k)]))
          changed = true;
    } else if (in.op == ir::Op::Max || in.op == ir::Op::Min) {
      // max(b, 0) and min(b, 1) of a 0/1 value b are b, bit for bit (the front end's "flag or false")
      float identity = in.op == ir::Op::Max ? 0.0f : 1.0f;
      for (int k = 0; k < 2 && !in.dead; ++k)
        if (IsSplat(f, in.args[size_t(1 - k)], identity) && IsZeroOne(f, in.args[size_t(k)]) && replaceBy(in.args[size_t(k)]))
          changed = true;
    } else if (in.op == ir::Op::Neg && f.insts[in.args[0]].op == ir::Op::Neg) {
      if (replaceBy(f.insts[in.args[0]].args[0])) changed = true;
    } else if (in.op == ir::Op::Sat && f.insts[in.args[0]].op == ir::Op::Sat) {
      if (replaceBy(in.args[0])) changed = true;
    }
  }
  fwd.Finish(f);
  return changed;
}

}  // namespace hlslc::opt
