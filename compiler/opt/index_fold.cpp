// Index folding for relative addressing: a uniform array read at `base + k` with a constant integer k reads the
// register k further on. UniformIndexed(u, n, x + k) -> UniformIndexed(u, n + k, x), and for arrays of
// multi-register elements (the index is element * registers) (x + k) * s -> x * s with n + k * s, as does
// mad(x, s, k) -> x * s with n + k. fxc's `c[a0.x + 10]`, `c[a0.x + 11]`, `c[a0.x + 12]` for the rows of
// `Bones[b]`, `Bones[b + 1]`, `Bones[b + 2]`: one index value, so a0 is loaded once instead of once per row.
// Exact: the index is integer-valued (ir.h RELATIVE ADDRESSING), so a0's rounding of x + k is that of x plus k.
// Only while the new offset stays inside the uniform (the verifier's rule: 0 <= n < registers of the uniform).
#include <cmath>

#include "compiler/opt/pass.h"

namespace hlslc::opt {

namespace {

// An integer-valued scalar constant.
bool IntConst(const ir::Function& f, ir::ValueId v, int& out) {
  const ir::Inst& c = f.insts[v];
  if (c.op != ir::Op::Const || c.width != 1) return false;
  float x = c.f[0];
  if (!(std::fabs(x) < 65536.f) || std::floor(x) != x) return false;
  out = int(x);
  return true;
}

// a + k (either order): true with the other operand and k.
bool AddConst(const ir::Function& f, ir::ValueId v, ir::ValueId& x, int& k) {
  const ir::Inst& in = f.insts[v];
  if (in.op != ir::Op::Add || in.width != 1) return false;
  for (int s = 0; s < 2; ++s)
    if (IntConst(f, in.args[size_t(s)], k)) {
      x = in.args[size_t(1 - s)];
      return true;
    }
  return false;
}

}  // namespace

bool IndexFold(ir::Function& f, const PassContext&) {
  bool changed = false;
  const size_t n = f.insts.size();
  for (size_t i = 0; i < n; ++i) {
    if (f.insts[i].dead || f.insts[i].op != ir::Op::UniformIndexed) continue;
    const int regs = f.uniforms[size_t(f.insts[i].param)].regCount;
    // the constant terms of the index, (((x + k1) + k2) ...), then a scale (x * s, or mad(x, s, k)) under them
    ir::ValueId x = f.insts[i].args[0];
    int offset = 0, k = 0;
    ir::ValueId inner = 0;
    for (int depth = 0; depth < 16 && AddConst(f, x, inner, k); ++depth) offset += k, x = inner;
    ir::ValueId mulBy = 0;
    bool scaled = false;
    const ir::Inst& ix = f.insts[x];
    if (ix.op == ir::Op::Mul && ix.width == 1) {
      int s = 0;
      for (int a = 0; a < 2 && !scaled; ++a)
        if (IntConst(f, ix.args[size_t(a)], s) && AddConst(f, ix.args[size_t(1 - a)], inner, k)) {
          scaled = true;
          mulBy = ix.args[size_t(a)];
          offset += k * s;
          x = inner;
        }
    } else if (ix.op == ir::Op::Mad && ix.width == 1 && IntConst(f, ix.args[2], k) &&
               f.insts[ix.args[1]].op == ir::Op::Const && f.insts[ix.args[1]].width == 1) {
      scaled = true;
      mulBy = ix.args[1];
      offset += k;
      x = ix.args[0];
    }
    const int target = f.insts[i].param2 + offset;
    if (x == f.insts[i].args[0] || target < 0 || target >= regs) continue;
    ir::ValueId newIdx = scaled ? AppendOp(f, ir::Op::Mul, 1, {x, mulBy}, f.insts[x].loc) : x;
    ir::Inst& out = f.insts[i];  // Append may have reallocated
    out.param2 = target;
    out.args[0] = newIdx;
    changed = true;
  }
  if (changed) Reorder(f);
  return changed;
}

}  // namespace hlslc::opt
