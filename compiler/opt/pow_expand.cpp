// pow(x, n) for a small integer literal n becomes a chain of multiplications (binary exponentiation):
// x^8 = ((x^2)^2)^2, three mul instead of pow's three slots (or log/mul/exp where pow is missing).
// pow is |x|^n (the D3D9 pow instruction, and exp2(n * log2|x|) where it is missing), so an odd power
// multiplies |x| unless x is known not to be negative (saturate, abs, a square, ...): the expansion computes
// the sign the pow instruction would, and ir::Evaluate folds pow(literal, n) through the same chain.
#include <cmath>

#include "compiler/opt/pass.h"

namespace hlslc::opt {

namespace {
// The value's sign bit is clear for every input (NaN aside: its sign is not observable in D3D9 terms).
bool NonNegative(const ir::Function& f, ir::ValueId v, const PassContext& ctx) {
  const ir::Inst& in = f.insts[v];
  switch (in.op) {
    case ir::Op::Sat:
    case ir::Op::Exp2:
    case ir::Op::Rsq:
    case ir::Op::Slt:
    case ir::Op::Sge: return true;
    case ir::Op::Abs: return EvalTargetOf(ctx).abs;  // max(x, -x) where abs is missing keeps -0
    case ir::Op::Mul:
    case ir::Op::Dot: return in.args[0] == in.args[1];
    case ir::Op::Swizzle: return NonNegative(f, in.args[0], ctx);
    case ir::Op::Const:
      for (int k = 0; k < in.width; ++k)
        if (std::signbit(in.f[size_t(k)])) return false;
      return true;
    default: return false;
  }
}
}  // namespace

bool PowExpand(ir::Function& f, const PassContext& ctx) {
  // ps_1_x has no pow; fxc rejects pow there (X4532) rather than expanding it, and so do we.
  if (ctx.profile.IsPixel() && ctx.profile.major == 1) return false;
  bool changed = false;
  Forwarder fwd(f.insts.size());
  for (size_t i = 0; i < f.insts.size(); ++i) {
    if (f.insts[i].dead) continue;
    fwd.Resolve(f.insts[i]);
    if (f.insts[i].op != ir::Op::Pow) continue;
    const ir::Inst& e = f.insts[f.insts[i].args[1]];
    if (e.op != ir::Op::Const) continue;
    int k = ir::PowExpandExponent(e.f[0]);
    if (!k) continue;
    ir::ValueId x = f.insts[i].args[0];
    SourceLoc loc = f.insts[i].loc;
    bool partial = f.insts[i].partial;  // the expansion keeps the pow's precision (half: _pp)
    auto mark = [&](ir::ValueId v) {
      f.insts[v].partial = partial;
      return v;
    };
    if ((k & 1) && !NonNegative(f, x, ctx)) x = mark(AppendOp(f, ir::Op::Abs, 1, {x}, loc));
    auto mul = [&](ir::ValueId a, ir::ValueId b) { return mark(AppendOp(f, ir::Op::Mul, 1, {a, b}, loc)); };
    ir::ValueId result = 0, square = x;
    bool have = false;
    while (k) {  // the order ir::PowChain evaluates
      if (k & 1) {
        result = have ? mul(result, square) : square;
        have = true;
      }
      k >>= 1;
      if (k) square = mul(square, square);
    }
    fwd.Replace(ir::ValueId(i), result);
    f.insts[i].dead = true;
    changed = true;
  }
  fwd.Finish(f);
  if (changed) Reorder(f);
  return changed;
}

}  // namespace hlslc::opt
