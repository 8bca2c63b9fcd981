// Promote (mem2reg) for code without control flow (ir.h "Structure": VARIABLES). Once unrolling and flattening
// have removed every marker, each Load and Store runs exactly once, in list order, so a variable is just the
// value last stored into each of its elements:
//   - a Load of a constant element (param2, plus a constant index argument, clamped to the array as the VM and
//     the select chains clamp) reads the value last Stored there, or +0 when nothing was stored (ir.h: "A Load
//     of a never-stored element reads 0");
//   - a Load through a run-time index is fxc's select over the elements, the same chain the front end builds for
//     a temporary indexed at run time (sema DynamicIndex): r = e0, then r = lrp(idx >= j - 0.5, e_j, r);
//   - a Store through a run-time index writes every element j with lrp(eq_j, value, e_j), eq_j = s_j - s_j+1
//     (the reads' comparisons, so CSE shares them; out of range names the nearest element);
//   - every Store goes.
// The result is straight-line (ir::IsStraightLine), what code generation wants on every profile without flow
// control. Structured code is left alone: its Loads/Stores are codegen's temp registers.
#include "compiler/opt/pass.h"

#include <algorithm>
#include <cmath>

namespace hlslc::opt {

namespace {

constexpr ir::ValueId kUnset = ~ir::ValueId(0);

struct Promoter {
  ir::Function& f;
  Forwarder fw;
  std::vector<std::vector<ir::ValueId>> cur;  // per var, per element: the value it holds now

  explicit Promoter(ir::Function& fn) : f(fn), fw(fn.insts.size()) {
    cur.resize(f.vars.size());
    for (size_t v = 0; v < f.vars.size(); ++v) cur[v].assign(size_t(std::max(1, f.vars[v].elements)), kUnset);
  }

  ir::ValueId Op(ir::Op op, int width, ir::ArgList args, const ir::Inst& like) {
    ir::ValueId id = AppendOp(f, op, width, std::move(args), like.loc);
    f.insts[id].partial = like.partial;
    return id;
  }
  ir::ValueId Constant(float x, int width, const ir::Inst& like) {
    ir::Inst c;
    c.op = ir::Op::Const;
    c.width = uint8_t(width);
    for (int k = 0; k < width; ++k) c.f[size_t(k)] = x;
    c.loc = like.loc;
    c.partial = like.partial;
    return Append(f, std::move(c));
  }
  // The value element e of var holds (a +0 constant when never stored).
  ir::ValueId Element(int var, int e, const ir::Inst& like) {
    ir::ValueId& slot = cur[size_t(var)][size_t(e)];
    if (slot == kUnset) slot = Constant(0.0f, f.vars[size_t(var)].width, like);
    return slot;
  }
  // A constant element index, or -1 when the index is a run-time value.
  int ConstElement(const ir::Inst& in, size_t indexArg) {
    int elements = int(cur[size_t(in.param)].size());
    long e = in.param2;
    if (in.args.size() > indexArg) {
      const ir::Inst& ix = f.insts[in.args[indexArg]];
      if (ix.op != ir::Op::Const || !std::isfinite(ix.f[0])) return -1;
      e += std::lround(ix.f[0]);
    }
    return int(std::clamp<long>(e, 0, elements - 1));
  }
  // s_j = idx >= j - param2 - 0.5: the run-time index (relative to element param2) names element j or a later one.
  ir::ValueId AtLeast(ir::ValueId idx, int j, int param2, const ir::Inst& like) {
    return Op(ir::Op::Sge, 1, {idx, Constant(float(j - param2) - 0.5f, 1, like)}, like);
  }

  void Load(size_t i) {
    ir::Inst& in = f.insts[i];
    int var = in.param;
    int e = ConstElement(in, 0);
    ir::ValueId r;
    if (e >= 0) {
      r = Element(var, e, in);
    } else {
      const ir::Inst like = in;
      ir::ValueId idx = in.args[0];
      r = Element(var, 0, like);
      for (int j = 1; j < int(cur[size_t(var)].size()); ++j)
        r = Op(ir::Op::Lrp, like.width, {AtLeast(idx, j, like.param2, like), Element(var, j, like), r}, like);
    }
    f.insts[i].dead = true;
    fw.Replace(ir::ValueId(i), r);
  }

  void Store(size_t i) {
    const ir::Inst in = f.insts[i];
    int var = in.param;
    int e = ConstElement(in, 1);
    f.insts[i].dead = true;
    if (e >= 0) {
      cur[size_t(var)][size_t(e)] = in.args[0];
      return;
    }
    const int n = int(cur[size_t(var)].size());
    ir::ValueId idx = in.args[1];
    std::vector<ir::ValueId> s(size_t(n) + 1, kUnset);  // s_0 = 1 and s_n = 0: not computed
    for (int j = 1; j < n; ++j) s[size_t(j)] = AtLeast(idx, j, in.param2, in);
    for (int j = 0; j < n; ++j) {
      ir::ValueId eq;
      if (n == 1) eq = Constant(1.0f, 1, in);
      else if (j == 0) eq = Op(ir::Op::Add, 1, {Constant(1.0f, 1, in), Op(ir::Op::Neg, 1, {s[1]}, in)}, in);
      else if (j == n - 1) eq = s[size_t(j)];
      else eq = Op(ir::Op::Add, 1, {s[size_t(j)], Op(ir::Op::Neg, 1, {s[size_t(j) + 1]}, in)}, in);
      ir::ValueId old = Element(var, j, in);
      cur[size_t(var)][size_t(j)] = Op(ir::Op::Lrp, in.width, {eq, in.args[0], old}, in);
    }
  }
};

}  // namespace

bool Promote(ir::Function& f, const PassContext&) {
  bool any = false;
  for (const ir::Inst& in : f.insts) {
    if (in.dead) continue;
    if (ir::IsMarker(in.op) || in.op == ir::Op::LoopIndex) return false;  // structured: codegen's variables
    any = any || in.op == ir::Op::Load || in.op == ir::Op::Store;
  }
  if (!any) return false;
  Promoter p(f);
  const size_t n = f.insts.size();
  for (size_t i = 0; i < n; ++i) {
    if (f.insts[i].dead) continue;
    p.fw.Resolve(f.insts[i]);
    if (f.insts[i].op == ir::Op::Load) p.Load(i);
    else if (f.insts[i].op == ir::Op::Store) p.Store(i);
  }
  p.fw.Finish(f);
  Reorder(f);
  return true;
}

}  // namespace hlslc::opt
