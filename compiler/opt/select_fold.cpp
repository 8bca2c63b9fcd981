// Select folding: `lrp(cmp(d, 0, 1), a, b)` -> `cmp(d, b, a)` (and `lrp(cmp(d, 1, 0), a, b)` -> `cmp(d, a, b)`;
// a weight `1 - cmp(d, x, y)` is `cmp(d, 1 - x, 1 - y)`).
// A flattened if/else, a `?:` and a comparison the profile has no slt/sge for all reach the pixel shader as a 0/1
// weight from `cmp` that an `lrp` then applies. `cmp` selects directly: one instruction fewer when the weight has
// no other user, and an exact selection either way (lrp's `b + w * (a - b)` at w = 1 rounds a, and an infinite or
// NaN operand on the side not taken leaks through 0 * inf). The value is the one HLSL defines for the if/else.
// Runs after legalize (which builds those cmps) on pixel shaders from ps_2_0 (cmp costs one slot there; vertex
// shaders have no cmp; ps_1_x's cmp/cnd have their own slot and range rules).
#include "compiler/opt/pass.h"

namespace hlslc::opt {

namespace {

// A constant +0 or 1 in every component: its value in `out`.
bool ZeroOne(const ir::Function& f, ir::ValueId v, float& out) {
  if (IsSplat(f, v, 0.f)) out = 0.f;
  else if (IsSplat(f, v, 1.f)) out = 1.f;
  else return false;
  return true;
}

}  // namespace

bool SelectFold(ir::Function& f, const PassContext& ctx) {
  if (!ctx.profile.IsPixel() || ctx.profile.major < 2) return false;
  bool changed = false;
  for (ir::Inst& in : f.insts) {
    if (in.dead || in.op != ir::Op::Lrp) continue;
    // the weight: cmp(d, ge, lt), or 1 - cmp(d, ge, lt) (a negated condition: the "no exit yet" guard of a
    // flattened break or return), which is cmp(d, 1 - ge, 1 - lt)
    const ir::Inst* wp = &f.insts[in.args[0]];
    bool inverted = false;
    if (wp->op == ir::Op::Add) {
      for (int k = 0; k < 2 && !inverted; ++k) {
        const ir::Inst& neg = f.insts[wp->args[size_t(1 - k)]];
        if (IsSplat(f, wp->args[size_t(k)], 1.f) && neg.op == ir::Op::Neg &&
            f.insts[neg.args[0]].op == ir::Op::Cmp && f.insts[neg.args[0]].width == wp->width) {
          wp = &f.insts[neg.args[0]];
          inverted = true;
        }
      }
    }
    const ir::Inst& w = *wp;
    if (w.dead || w.op != ir::Op::Cmp) continue;
    float ge = 0, lt = 0;  // the weight where d >= 0, and where d < 0 (or NaN)
    if (!ZeroOne(f, w.args[1], ge) || !ZeroOne(f, w.args[2], lt) || ge == lt) continue;
    if (inverted) ge = 1.f - ge, lt = 1.f - lt;  // 1 - 1 = +0: no signed zeros
    const ir::ValueId d = w.args[0];
    const int dw = f.insts[d].width;
    if (dw != 1 && dw != in.width) continue;  // component-wise: d as wide as the result or a scalar
    const ir::ValueId a = in.args[1], b = in.args[2];
    if (ge == 0.f) in.args = {d, b, a};  // d >= 0 picks b (weight 0)
    else in.args = {d, a, b};
    in.op = ir::Op::Cmp;
    changed = true;
  }
  return changed;
}

}  // namespace hlslc::opt
