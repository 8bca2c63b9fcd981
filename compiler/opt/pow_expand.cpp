// pow(x, n) for a small integer literal n becomes a chain of multiplications (binary exponentiation):
// x^8 = ((x^2)^2)^2, three mul instead of pow's three slots (or log/mul/exp where pow is missing).
#include <cmath>

#include "compiler/opt/pass.h"

namespace hlslc::opt {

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
    float n = e.f[0];
    if (n != std::floor(n) || n < 1 || n > 16) continue;
    ir::ValueId x = f.insts[i].args[0];
    SourceLoc loc = f.insts[i].loc;
    auto mul = [&](ir::ValueId a, ir::ValueId b) { return AppendOp(f, ir::Op::Mul, 1, {a, b}, loc); };
    int k = int(n);
    ir::ValueId result = 0, square = x;
    bool have = false;
    while (k) {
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
