// The pass pipeline: one ordered list, gated by optimisation level and profile, with the IR verifier after
// every pass that changed the IR. /Od runs only what code generation needs (legalisation, DCE).
// A pass that already ran on the current IR without changing it is not run again (passes are functions of the
// IR and the context).
#include <fmt/format.h>

#include <cmath>
#include <functional>
#include <iterator>

#include "compiler/opt/pass.h"

namespace hlslc::opt {

ir::ValueId Append(ir::Function& f, ir::Inst inst) {
  f.insts.push_back(std::move(inst));
  return ir::ValueId(f.insts.size() - 1);
}

ir::ValueId AppendOp(ir::Function& f, ir::Op op, int width, ir::ArgList args, const SourceLoc& loc) {
  ir::Inst in;
  in.op = op;
  in.width = uint8_t(width);
  in.args = std::move(args);
  in.loc = loc;
  return Append(f, std::move(in));
}

bool IsSplat(const ir::Function& f, ir::ValueId v, float value) {
  const ir::Inst& c = f.insts[v];
  if (c.op != ir::Op::Const) return false;
  for (int k = 0; k < c.width; ++k)
    if (c.f[size_t(k)] != value || std::signbit(c.f[size_t(k)]) != std::signbit(value)) return false;
  return true;
}

ir::EvalTarget EvalTargetOf(const PassContext& ctx) {
  if (ctx.evalSet) return ctx.eval;
  auto has = [&](isa::Opcode op) {
    const isa::OpInfo* info = isa::FindOp(uint16_t(op));
    return info && isa::Available(*info, ctx.version);
  };
  ir::EvalTarget t;
  t.slt = has(isa::Opcode::Slt);
  t.cmp = has(isa::Opcode::Cmp);
  t.nrm = has(isa::Opcode::Nrm);
  t.pow = has(isa::Opcode::Pow);
  t.abs = has(isa::Opcode::Abs);
  t.powExpand = !(ctx.profile.IsPixel() && ctx.profile.major == 1);  // as PowExpand
  t.selectExact = ctx.profile.IsPixel() && ctx.profile.major >= 2;    // as SelectFold
  return t;
}

namespace {

// Structured IR: the point before which an appended value `v` goes so that it dominates all its users: the first
// user lifted to the innermost block enclosing every user (a lifted Else stands for its If).
std::vector<int> PlacementPoints(const ir::Function& f) {
  size_t n = f.insts.size();
  ir::BlockMap bm = ir::MapBlocks(f);
  std::vector<int> firstUser(n, -1), lca(n, -2);  // lca: opening marker of the common block, -1 root, -2 none
  auto depthOf = [&](int marker) {
    int d = 0;
    for (int m = marker; m >= 0; m = bm.parent[size_t(m)]) ++d;
    return d;
  };
  auto common = [&](int a, int b) {
    int da = depthOf(a), db = depthOf(b);
    while (da > db) a = bm.parent[size_t(a)], --da;
    while (db > da) b = bm.parent[size_t(b)], --db;
    while (a != b) a = bm.parent[size_t(a)], b = bm.parent[size_t(b)];
    return a;
  };
  for (size_t u = 0; u < n; ++u) {
    const ir::Inst& in = f.insts[u];
    if (in.dead) continue;
    for (ir::ValueId a : in.args) {
      if (firstUser[a] < 0 || int(u) < firstUser[a]) firstUser[a] = int(u);
      lca[a] = lca[a] == -2 ? bm.parent[u] : common(lca[a], bm.parent[u]);
    }
  }
  std::vector<int> point(n, -1);
  for (size_t v = 0; v < n; ++v) {
    if (firstUser[v] < 0 || firstUser[v] > int(v)) continue;  // in place already
    int p = firstUser[v];
    while (bm.parent[size_t(p)] != lca[v] && bm.parent[size_t(p)] >= 0) p = bm.parent[size_t(p)];
    if (f.insts[size_t(p)].op == ir::Op::Else) p = bm.match[size_t(bm.match[size_t(p)])];  // Else -> EndIf -> If
    point[v] = p;
  }
  return point;
}

}  // namespace

void Reorder(ir::Function& f) {
  // Stable topological order: each instruction after its arguments, side effects in their original order.
  // Straight-line IR: an appended value goes before its first user. Structured IR: before its placement point.
  std::vector<int> point;
  std::vector<std::vector<ir::ValueId>> due;  // values to place before each instruction
  if (!ir::IsStraightLine(f)) {
    // A value nothing live reads (a pass expanded an instruction whose result is unused) has no placement point
    // and would land at the end, outside the block its arguments are in: it is dead, so it goes now.
    std::vector<bool> live(f.insts.size(), false);
    std::vector<ir::ValueId> work;
    for (size_t i = 0; i < f.insts.size(); ++i)
      if (!f.insts[i].dead && (!ir::HasValue(f.insts[i].op) || ir::HasSideEffect(f.insts[i].op))) {
        live[i] = true;
        work.push_back(ir::ValueId(i));
      }
    while (!work.empty()) {
      ir::ValueId v = work.back();
      work.pop_back();
      for (ir::ValueId a : f.insts[v].args)
        if (!live[a]) {
          live[a] = true;
          work.push_back(a);
        }
    }
    for (size_t i = 0; i < f.insts.size(); ++i)
      if (!live[i]) f.insts[i].dead = true;
    point = PlacementPoints(f);
    due.resize(f.insts.size());
    for (size_t v = 0; v < point.size(); ++v)
      if (point[v] >= 0) due[size_t(point[v])].push_back(ir::ValueId(v));
  }
  std::vector<int> state(f.insts.size(), 0);  // 0 new, 1 visiting, 2 placed
  std::vector<ir::ValueId> order;
  order.reserve(f.insts.size());
  std::vector<std::pair<ir::ValueId, size_t>> stack;
  auto place = [&](ir::ValueId root) {
    stack.push_back({root, 0});
    state[root] = 1;
    while (!stack.empty()) {
      auto& [v, next] = stack.back();
      const ir::Inst& in = f.insts[v];
      if (next < in.args.size()) {
        ir::ValueId a = in.args[next++];
        if (state[a] == 0) {
          state[a] = 1;
          stack.push_back({a, 0});
        }
        continue;
      }
      state[v] = 2;
      order.push_back(v);
      stack.pop_back();
    }
  };
  for (size_t root = 0; root < f.insts.size(); ++root) {
    if (!due.empty())
      for (ir::ValueId v : due[root])
        if (state[v] == 0 && !f.insts[v].dead) place(v);
    if (f.insts[root].dead || state[root]) continue;
    if (!point.empty() && point[root] >= 0) continue;  // placed at its point
    place(ir::ValueId(root));
  }
  std::vector<ir::ValueId> remap(f.insts.size(), 0);
  std::vector<ir::Inst> out;
  out.reserve(order.size());
  for (ir::ValueId v : order) {
    remap[v] = ir::ValueId(out.size());
    out.push_back(std::move(f.insts[v]));
  }
  for (ir::Inst& in : out)
    for (ir::ValueId& a : in.args) a = remap[a];
  f.insts = std::move(out);
}

bool RunPipeline(ir::Function& f, const PassContext& outer, int optLevel, std::string* trace, std::string& error) {
  PassContext ctx = outer;
  ctx.eval = EvalTargetOf(outer);
  ctx.evalSet = true;
  using Pass = bool (*)(ir::Function&, const PassContext&);
  struct Step {
    const char* name;
    Pass pass;
    bool always;
  };
  static constexpr Step kSteps[] = {
      {"unroll", Unroll, true},
      {"flatten", Flatten, true},
      {"promote", Promote, true},
      {"const-fold", ConstFold, false},     {"copy-prop", CopyProp, false}, {"cse", Cse, false},
      {"index-fold", IndexFold, false},
      {"swizzle-fold", SwizzleFold, false}, {"pow-expand", PowExpand, false}, {"legalize", Legalize, true},
      {"select-fold", SelectFold, true},    {"const-fold", ConstFold, false}, {"cse", Cse, false},
      {"swizzle-fold", SwizzleFold, false},
      {"copy-prop", CopyProp, false},       {"store-elim", StoreElim, false}, {"dce", Dce, true},
      {"mad-fusion", MadFusion, false},
      {"cse", Cse, false},                  {"dce", Dce, true},
  };
  if (!ir::Verify(f, error)) {
    error = "before the pipeline: " + error;
    return false;
  }
  if (trace) *trace += "; IR after lowering\n" + ir::Print(f);
  // The step that changed the IR last. When it runs again and changes nothing, every step has seen this IR since
  // and left it as it was (passes are functions of the IR): the rest of the round would change nothing either.
  int lastChange = -1;
  // The IR's version (counts the pass runs that changed it) and, per pass function, the version it last ran on
  // without a change: a pass that finds the IR it left alone would leave it alone again (cse, const-fold, dce
  // and others appear more than once in the list).
  uint32_t version = 0;
  std::pair<Pass, uint32_t> idle[std::size(kSteps)] = {};
  size_t idleCount = 0;
  auto idleSlot = [&](Pass pass) -> uint32_t* {
    for (size_t j = 0; j < idleCount; ++j)
      if (idle[j].first == pass) return &idle[j].second;
    idle[idleCount] = {pass, UINT32_MAX};
    return &idle[idleCount++].second;
  };
  for (int round = 0; round < 4; ++round) {
    bool any = false;
    for (int k = 0; k < int(std::size(kSteps)); ++k) {
      const Step& s = kSteps[k];
      if (optLevel == 0 && !s.always) continue;
      uint32_t* idleAt = idleSlot(s.pass);
      if (*idleAt == version) {  // as if it ran and changed nothing
        if (lastChange == k) return true;
        continue;
      }
      size_t before = f.insts.size();
      bool changed = s.pass(f, ctx);
      ir::Compact(f);
      // A pass that changed nothing (and left no instruction to compact away) leaves the IR the verifier passed
      // last time: verifying it again finds nothing. Most of the up to 56 pass runs are of that kind.
      if ((changed || f.insts.size() != before) && !ir::Verify(f, error)) {
        error = fmt::format("after {}: {}", s.name, error);
        return false;
      }
      if (changed && trace) *trace += fmt::format("; IR after {}\n{}", s.name, ir::Print(f));
      if (!changed && f.insts.size() == before && lastChange == k) return true;
      if (changed || f.insts.size() != before) {
        lastChange = k;
        ++version;
      } else {
        *idleAt = version;
      }
      any = any || changed;
    }
    if (!any) break;
  }
  return true;
}

}  // namespace hlslc::opt
