// Multiply-add fusion: add(mul(a, b), c) -> mad(a, b, c) when the product has no other use;
// add(neg(mul(a, b)), c) -> mad(neg(a), b, c); add(add(a, a), c) -> mad(a, 2, c) (const-fold's x * 2);
// add(compose(.., mul(a, b), .., 0, ..), c) -> compose(.., mad(a, b, c.part), .., c.rest, ..) when every other
// part is a literal zero (`uv + float2(k * texel.x, 0)`, a blur tap's coordinate: one mad and a mov instead of a
// mul, a mov and an add; c.rest + 0 is c.rest as const-fold's x + 0 -> x).
#include <algorithm>

#include "compiler/opt/pass.h"

namespace hlslc::opt {

namespace {

// Whether one more literal register surely fits the profile's float constants: an upper bound of the registers
// in use (every numeric uniform's registers, plus the end of the highest explicit register(c#), plus one per
// literal constant, as if none shared a `def`) leaves one free. x + x needs no constant register, mad(x, 2, c)
// does: a shader whose uniforms and literals fill c# keeps the adds (else /O fails with X4559 where /Od
// compiles).
bool LiteralRegisterFree(const ir::Function& f, const profiles::Profile& p) {
  long used = 0, explicitEnd = 0;
  for (const ir::Uniform& u : f.uniforms) {
    if (u.cls == ir::Uniform::Class::Object) continue;
    used += u.regCount;
    if (u.explicitReg >= 0) explicitEnd = std::max(explicitEnd, long(u.explicitReg) + u.regCount);
  }
  used += explicitEnd;
  for (const ir::Inst& in : f.insts)
    if (!in.dead && in.op == ir::Op::Const) ++used;
  return used + 1 <= long(p.floatConsts);
}

}  // namespace

bool MadFusion(ir::Function& f, const PassContext& ctx) {
  // ps_1_x constants lie in [-1, 1]: no 2 there (x + x stays an add); nor where c# may be full
  const bool ps1 = ctx.profile.IsPixel() && ctx.profile.major == 1;
  int twoFree = -1;  // LiteralRegisterFree, computed at the first x + x candidate (a scan of the function)
  auto twoOk = [&] {
    if (twoFree < 0) twoFree = !ps1 && LiteralRegisterFree(f, ctx.profile) ? 1 : 0;
    return twoFree == 1;
  };
  bool changed = false;
  std::vector<int> uses = ir::UseCounts(f);
  auto isZero = [&](ir::ValueId v) {
    const ir::Inst& z = f.insts[v];
    if (z.op != ir::Op::Const) return false;
    for (int q = 0; q < std::max<int>(1, z.width) && q < 4; ++q)
      if (z.f[size_t(q)] != 0.0f) return false;
    return true;
  };
  // add(compose(.., mul, .., zeros), c): the compose's index of its one product, or -1
  auto composedProduct = [&](ir::ValueId m) {
    const ir::Inst& comp = f.insts[m];
    if (comp.op != ir::Op::Compose || uses[m] != 1) return -1;
    int product = -1;
    for (size_t j = 0; j < comp.args.size(); ++j) {
      ir::ValueId part = comp.args[j];
      if (isZero(part)) continue;
      if (product >= 0 || f.insts[part].op != ir::Op::Mul || uses[part] != 1) return -1;
      product = int(j);
    }
    return product;
  };
  auto swizzleOf = [&](ir::ValueId v, int from, int width, const SourceLoc& loc) {
    ir::Inst sw;
    sw.op = ir::Op::Swizzle;
    sw.width = uint8_t(width);
    const bool scalar = f.insts[v].width == 1;
    for (int q = 0; q < width; ++q) sw.swz[size_t(q)] = uint8_t(scalar ? 0 : from + q);
    sw.args = {v};
    sw.loc = loc;
    return Append(f, sw);
  };
  for (size_t i = 0; i < f.insts.size(); ++i) {
    ir::Inst& in = f.insts[i];
    if (in.dead || in.op != ir::Op::Add) continue;
    bool fusedPart = false;
    for (int k = 0; k < 2 && !fusedPart; ++k) {
      const ir::ValueId m = in.args[size_t(k)], c = in.args[size_t(1 - k)];
      const int product = composedProduct(m);
      if (product < 0 || f.insts[m].width != in.width) continue;
      const SourceLoc loc = in.loc;
      const bool partial = in.partial;
      const ir::ArgList parts = f.insts[m].args;
      std::vector<ir::ValueId> out;
      int at = 0;
      for (size_t j = 0; j < parts.size(); ++j) {
        const int w = f.insts[parts[j]].width;
        ir::ValueId piece = swizzleOf(c, at, w, loc);
        if (int(j) == product) {
          const ir::ValueId pm = parts[j];
          ir::Inst mad;
          mad.op = ir::Op::Mad;
          mad.width = uint8_t(w);
          mad.args = {f.insts[pm].args[0], f.insts[pm].args[1], piece};
          mad.loc = f.insts[pm].loc;
          mad.partial = partial;
          piece = Append(f, mad);
          f.insts[pm].dead = true;
        }
        out.push_back(piece);
        at += w;
      }
      ir::Inst& add = f.insts[i];  // Append may have reallocated
      add.op = ir::Op::Compose;
      add.args = out;
      f.insts[m].dead = true;
      changed = fusedPart = true;
    }
    if (fusedPart) continue;
    for (int k = 0; k < 2; ++k) {
      ir::ValueId m = in.args[size_t(k)], c = in.args[size_t(1 - k)];
      bool negated = false;
      if (f.insts[m].op == ir::Op::Neg && uses[m] == 1) {
        negated = true;
        m = f.insts[m].args[0];
      }
      const ir::Inst& mul = f.insts[m];
      // x + x is const-fold's form of x * 2 (no constant register needed): (x + x) + c is mad(x, 2, c), exactly
      // (the doubling is exact, so the one rounding is the same)
      const bool doubled = mul.op == ir::Op::Add && mul.args[0] == mul.args[1] && uses[m] == 1 &&
                           mul.width == in.width && twoOk();
      if ((mul.op != ir::Op::Mul && !doubled) || uses[m] != 1 || mul.width != in.width) continue;
      ir::ValueId a = mul.args[0], b = mul.args[1];
      if (doubled) {
        ir::Inst two;
        two.op = ir::Op::Const;
        two.width = 1;
        two.f = {2, 2, 2, 2};
        two.loc = mul.loc;
        b = Append(f, two);
      }
      if (negated) {
        a = AppendOp(f, ir::Op::Neg, f.insts[a].width, {a}, mul.loc);
      }
      ir::Inst& add = f.insts[i];  // Append may have reallocated
      if (negated) f.insts[add.args[size_t(k)]].dead = true;
      add.op = ir::Op::Mad;
      add.args = {a, b, c};
      f.insts[m].dead = true;
      changed = true;
      break;
    }
  }
  if (changed) Reorder(f);
  return changed;
}

}  // namespace hlslc::opt
