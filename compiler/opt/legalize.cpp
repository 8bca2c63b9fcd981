// Profile legalisation: rewrite operations the target has no instruction for into ones it has.
//   lrp(a,b,c)  -> mad(a, b - c, c)            where lrp is missing (vs_1_1)
//   slt/sge     -> cmp(a - b, 0|1, 1|0)        where they are missing (pixel shaders), except a scalar comparison
//                                              that is only an If/BreakIf condition: code generation emits it
//                                              as the comparison of if_comp/break_comp/setp (fxc's if_lt a, b)
//   cmp(a,b,c)  -> lrp(sge(a, 0), b, c)        where cmp is missing (vertex shaders)
//   max(a,b)    -> cmp(a - b, a, b)            where max/min are missing but cmp is there (ps_1_2-ps_1_4; with
//   min(a,b)    -> cmp(a - b, b, a)            abs -> max below, abs too: MSDN lists abs/min/max for ps_1_4)
//   nrm(v)      -> v * rsq(dot(v, v))          where nrm is missing (vs_1_1, ps_1_x)
//   pow(a,b)    -> exp2(b * log2(a))           where pow is missing (vs_1_1)
//   abs(x)      -> max(x, -x)                  where abs is missing (vs_1_1)
//   cross(a,b)  -> a.yzx * b.zxy - a.zxy * b.yzx  where crs is missing (vs_1_1)
// What is still missing afterwards is reported by code generation as X4532 at the expression.
#include "compiler/opt/pass.h"

namespace hlslc::opt {

namespace {

bool Has(const PassContext& ctx, isa::Opcode op) {
  const isa::OpInfo* info = isa::FindOp(uint16_t(op));
  return info && isa::Available(*info, ctx.version);
}

struct Rewriter {
  ir::Function& f;
  SourceLoc loc;
  bool partial = false;  // the expanded instruction's precision, given to every instruction of the expansion
  ir::ValueId Make(ir::Op op, int width, ir::ArgList args) {
    ir::ValueId v = AppendOp(f, op, width, std::move(args), loc);
    f.insts[v].partial = partial;
    return v;
  }
  ir::ValueId Const(float v, int width) {
    ir::Inst in;
    in.op = ir::Op::Const;
    in.width = uint8_t(width);
    for (int k = 0; k < width; ++k) in.f[size_t(k)] = v;
    in.loc = loc;
    return Append(f, in);
  }
  ir::ValueId Swizzle(ir::ValueId v, std::array<uint8_t, 4> swz, int width) {
    ir::Inst in;
    in.op = ir::Op::Swizzle;
    in.width = uint8_t(width);
    in.swz = swz;
    in.args = {v};
    in.loc = loc;
    return Append(f, in);
  }
};

}  // namespace

bool Legalize(ir::Function& f, const PassContext& ctx) {
  bool changed = false;
  size_t n = f.insts.size();
  // Scalar comparisons whose one user is an If or BreakIf condition (codegen/flow.cpp ConditionOf folds them).
  std::vector<int> uses = ir::UseCounts(f);
  std::vector<bool> onlyCondition(n, false);
  for (size_t i = 0; i < n; ++i) {
    const ir::Inst& in = f.insts[i];
    if (in.dead || (in.op != ir::Op::If && in.op != ir::Op::BreakIf)) continue;
    if (uses[in.args[0]] == 1 && ir::IsBranchComparison(f, in.args[0])) onlyCondition[in.args[0]] = true;
  }
  Forwarder fwd(n);
  for (size_t i = 0; i < n; ++i) {
    if (f.insts[i].dead) continue;
    fwd.Resolve(f.insts[i]);
    const ir::Inst in = f.insts[i];
    Rewriter r{f, in.loc, in.partial};
    const int w = in.width;
    ir::ValueId result = 0;
    bool rewrite = true;
    switch (in.op) {
      case ir::Op::Lrp:
        if (Has(ctx, isa::Opcode::Lrp)) {
          rewrite = false;
          break;
        }
        {
          ir::ValueId diff = r.Make(ir::Op::Add, w, {in.args[1], r.Make(ir::Op::Neg, f.insts[in.args[2]].width, {in.args[2]})});
          result = r.Make(ir::Op::Mad, w, {in.args[0], diff, in.args[2]});
        }
        break;
      case ir::Op::Slt:
      case ir::Op::Sge:
        if (Has(ctx, isa::Opcode::Slt) || onlyCondition[i]) {
          rewrite = false;
          break;
        }
        {
          ir::ValueId d = r.Make(ir::Op::Add, w, {in.args[0], r.Make(ir::Op::Neg, f.insts[in.args[1]].width, {in.args[1]})});
          bool lt = in.op == ir::Op::Slt;
          result = r.Make(ir::Op::Cmp, w, {d, r.Const(lt ? 0.f : 1.f, 1), r.Const(lt ? 1.f : 0.f, 1)});
        }
        break;
      case ir::Op::Cmp:
        if (Has(ctx, isa::Opcode::Cmp)) {
          rewrite = false;
          break;
        }
        result = r.Make(ir::Op::Lrp, w, {r.Make(ir::Op::Sge, f.insts[in.args[0]].width, {in.args[0], r.Const(0, 1)}), in.args[1], in.args[2]});
        break;
      case ir::Op::Min:
      case ir::Op::Max:
        if (Has(ctx, isa::Opcode::Max) || !Has(ctx, isa::Opcode::Cmp)) {
          rewrite = false;
          break;
        }
        {
          ir::ValueId a = in.args[0], b = in.args[1];
          ir::ValueId d = r.Make(ir::Op::Add, w, {a, r.Make(ir::Op::Neg, f.insts[b].width, {b})});
          result = in.op == ir::Op::Max ? r.Make(ir::Op::Cmp, w, {d, a, b}) : r.Make(ir::Op::Cmp, w, {d, b, a});
        }
        break;
      case ir::Op::Nrm:
        if (Has(ctx, isa::Opcode::Nrm)) {
          rewrite = false;
          break;
        }
        {
          ir::ValueId d = r.Make(ir::Op::Dot, 1, {in.args[0], in.args[0]});
          result = r.Make(ir::Op::Mul, 3, {in.args[0], r.Make(ir::Op::Rsq, 1, {d})});
        }
        break;
      case ir::Op::Pow:
        if (Has(ctx, isa::Opcode::Pow)) {
          rewrite = false;
          break;
        }
        result = r.Make(ir::Op::Exp2, 1, {r.Make(ir::Op::Mul, 1, {in.args[1], r.Make(ir::Op::Log2, 1, {in.args[0]})})});
        break;
      case ir::Op::Abs:
        if (Has(ctx, isa::Opcode::Abs)) {
          rewrite = false;
          break;
        }
        result = r.Make(ir::Op::Max, w, {in.args[0], r.Make(ir::Op::Neg, w, {in.args[0]})});
        break;
      case ir::Op::Cross:
        if (Has(ctx, isa::Opcode::Crs)) {
          rewrite = false;
          break;
        }
        {
          ir::ValueId a = in.args[0], b = in.args[1];
          ir::ValueId p = r.Make(ir::Op::Mul, 3, {r.Swizzle(a, {2, 0, 1, 0}, 3), r.Swizzle(b, {1, 2, 0, 0}, 3)});
          result = r.Make(ir::Op::Mad, 3, {r.Swizzle(a, {1, 2, 0, 0}, 3), r.Swizzle(b, {2, 0, 1, 0}, 3),
                                           r.Make(ir::Op::Neg, 3, {p})});
        }
        break;
      default: rewrite = false; break;
    }
    if (!rewrite) continue;
    fwd.Replace(ir::ValueId(i), result);
    f.insts[i].dead = true;
    changed = true;
  }
  fwd.Finish(f);
  if (changed) Reorder(f);
  return changed;
}

}  // namespace hlslc::opt
