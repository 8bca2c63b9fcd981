// The pass pipeline: one ordered list, gated by optimisation level and profile, with the IR verifier after
// every pass. /Od runs only what code generation needs (legalisation, DCE).
#include <fmt/format.h>

#include <functional>

#include "compiler/opt/pass.h"

namespace hlslc::opt {

ir::ValueId Append(ir::Function& f, ir::Inst inst) {
  f.insts.push_back(std::move(inst));
  return ir::ValueId(f.insts.size() - 1);
}

ir::ValueId AppendOp(ir::Function& f, ir::Op op, int width, std::vector<ir::ValueId> args, const SourceLoc& loc) {
  ir::Inst in;
  in.op = op;
  in.width = uint8_t(width);
  in.args = std::move(args);
  in.loc = loc;
  return Append(f, std::move(in));
}

ir::EvalTarget EvalTargetOf(const PassContext& ctx) {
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
  return t;
}

void Reorder(ir::Function& f) {
  // Stable topological order: each instruction after its arguments, side effects in their original order.
  std::vector<int> state(f.insts.size(), 0);  // 0 new, 1 visiting, 2 placed
  std::vector<ir::ValueId> order;
  order.reserve(f.insts.size());
  std::vector<std::pair<ir::ValueId, size_t>> stack;
  for (size_t root = 0; root < f.insts.size(); ++root) {
    if (f.insts[root].dead || state[root]) continue;
    stack.push_back({ir::ValueId(root), 0});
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

bool RunPipeline(ir::Function& f, const PassContext& ctx, int optLevel, std::string* trace, std::string& error) {
  using Pass = bool (*)(ir::Function&, const PassContext&);
  struct Step {
    const char* name;
    Pass pass;
    bool always;
  };
  static constexpr Step kSteps[] = {
      {"const-fold", ConstFold, false},     {"copy-prop", CopyProp, false}, {"cse", Cse, false},
      {"swizzle-fold", SwizzleFold, false}, {"pow-expand", PowExpand, false}, {"legalize", Legalize, true},
      {"const-fold", ConstFold, false},     {"cse", Cse, false},            {"swizzle-fold", SwizzleFold, false},
      {"copy-prop", CopyProp, false},       {"dce", Dce, true},             {"mad-fusion", MadFusion, false},
      {"cse", Cse, false},                  {"dce", Dce, true},
  };
  if (!ir::Verify(f, error)) {
    error = "before the pipeline: " + error;
    return false;
  }
  if (trace) *trace += "; IR after lowering\n" + ir::Print(f);
  for (int round = 0; round < 4; ++round) {
    bool any = false;
    for (const Step& s : kSteps) {
      if (optLevel == 0 && !s.always) continue;
      bool changed = s.pass(f, ctx);
      ir::Compact(f);
      if (!ir::Verify(f, error)) {
        error = fmt::format("after {}: {}", s.name, error);
        return false;
      }
      if (changed && trace) *trace += fmt::format("; IR after {}\n{}", s.name, ir::Print(f));
      any = any || changed;
    }
    if (!any) break;
  }
  return true;
}

}  // namespace hlslc::opt
