// Flow-control planning (see flow.h). Rules, from ../shared/reference/flow-control-and-effects.md (MSDocs flow
// control pages) and fxc:
//   - an If on a bool uniform that is read only as conditions is `if b#` in every profile with flow control;
//     any other condition is `if_comp` where the profile has dynamic flow control, else predication (setp +
//     (p0)) for branches without nested flow control or discard, else it cannot be expressed;
//   - a Loop is `rep i#`, or `loop aL, i#` when a constant array is indexed by its counter (vertex shaders: c# is
//     relatively addressable; pixel shaders index only v#); a constant trip count lives in a `defi`, a run-time
//     one is the int uniform's i# register (.x = the count; .y/.z = 0/1 as D3DX sets them, for loop aL);
//   - a gradient texture read (texld) with a computed coordinate inside divergent flow control (a dynamic or
//     predicated if, a loop with a break) is moved before the outermost divergent construct when its coordinate
//     is computed before it (warning X4121, as fxc), else it is an error.
#include <span>
#include "compiler/codegen/flow.h"

#include <fmt/format.h>

namespace hlslc::codegen {

using ir::Op;

namespace {

// The uniform a value reads through swizzles of component 0 only, or -1.
int BoolUniformOf(const ir::Function& f, ir::ValueId v) {
  while (f.insts[v].op == Op::Swizzle) {
    const ir::Inst& s = f.insts[v];
    for (int k = 0; k < s.width; ++k)
      if (s.swz[size_t(k)] != 0) return -1;
    v = s.args[0];
  }
  const ir::Inst& in = f.insts[v];
  if (in.op != Op::Uniform || in.param2 != 0) return -1;
  if (f.uniforms[size_t(in.param)].kind != ir::Uniform::Kind::Bool) return -1;
  return in.param;
}

const char* Stage(const profiles::Profile& p) { return p.IsPixel() ? "pixel" : "vertex"; }

}  // namespace

Comparison ConditionOf(const ir::Function& f, ir::ValueId cond) {
  Comparison c;
  c.a = cond;
  const ir::Inst& in = f.insts[cond];
  if (ir::IsBranchComparison(f, cond)) {
    c.control = in.op == Op::Slt ? 4 : 3;
    c.a = in.args[0];
    c.b = in.args[1];
    c.againstNeg = false;
  }
  return c;
}

bool PlanFlow(const ir::Function& f, const profiles::Profile& p, DiagEngine& diags, FlowPlan& plan) {
  const size_t n = f.insts.size();
  plan.ifKind.assign(n, IfKind::Dynamic);
  plan.ifBool.assign(n, -1);
  plan.loopOf.assign(n, -1);
  plan.blockOf.assign(n, -1);
  plan.outerOf.assign(n, -1);
  plan.indexAL.assign(n, false);
  plan.hoistTo.assign(n, -1);
  plan.loopAL.assign(f.loops.size(), false);
  plan.loopShadow.assign(f.loops.size(), false);
  plan.intUniform.assign(f.uniforms.size(), false);
  plan.boolUniform.assign(f.uniforms.size(), false);
  bool ok = true;

  // Users of each value, in instruction order: users(v) = userList[userStart[v] .. userStart[v + 1]) (two arrays,
  // not a vector per value).
  std::vector<uint32_t> userStart(n + 1, 0);
  for (size_t i = 0; i < n; ++i) {
    if (f.insts[i].dead) continue;
    for (ir::ValueId a : f.insts[i].args) ++userStart[a + 1];
  }
  for (size_t v = 0; v < n; ++v) userStart[v + 1] += userStart[v];
  std::vector<ir::ValueId> userList(userStart[n]);
  {
    std::vector<uint32_t> fill(userStart.begin(), userStart.end() - 1);
    for (size_t i = 0; i < n; ++i) {
      if (f.insts[i].dead) continue;
      for (ir::ValueId a : f.insts[i].args) userList[fill[a]++] = ir::ValueId(i);
    }
  }
  auto users = [&](ir::ValueId v) {
    return std::span<const ir::ValueId>(userList.data() + userStart[v], userStart[v + 1] - userStart[v]);
  };
  // The open markers at each instruction: plan.blockOf chains them (the innermost first; a marker's own blockOf
  // is the marker enclosing it), so no list per instruction.
  std::vector<int> stack;
  std::vector<int> matchOf(n, -1);         // If/Loop -> EndIf/EndLoop
  for (size_t i = 0; i < n; ++i) {
    const ir::Inst& in = f.insts[i];
    if (in.dead) continue;
    if (in.op == Op::EndIf || in.op == Op::EndLoop) {
      if (!stack.empty()) {
        matchOf[size_t(stack.back())] = int(i);
        stack.pop_back();
      }
    }
    if (!stack.empty()) plan.blockOf[i] = stack.back(), plan.outerOf[i] = stack.front();
    for (auto it = stack.rbegin(); it != stack.rend(); ++it)
      if (f.insts[size_t(*it)].op == Op::Loop) {
        plan.loopOf[i] = *it;
        break;
      }
    if (in.op == Op::If || in.op == Op::Loop) stack.push_back(int(i));
    if (ir::IsMarker(in.op) || in.op == Op::Load || in.op == Op::Store || in.op == Op::LoopIndex) plan.any = true;
  }

  // Bool uniforms read only as If conditions go to b#.
  std::vector<bool> boolOnlyCond(f.uniforms.size(), true), boolSeen(f.uniforms.size(), false);
  for (size_t i = 0; i < n; ++i) {
    const ir::Inst& in = f.insts[i];
    if (in.dead || in.op != Op::Uniform || f.uniforms[size_t(in.param)].kind != ir::Uniform::Kind::Bool) continue;
    boolSeen[size_t(in.param)] = true;
    // every user chain must end in If conditions through component-0 swizzles
    std::vector<ir::ValueId> work{ir::ValueId(i)};
    while (!work.empty()) {
      ir::ValueId v = work.back();
      work.pop_back();
      for (ir::ValueId u : users(v)) {
        const ir::Inst& ui = f.insts[u];
        if (ui.op == Op::If) continue;
        if (ui.op == Op::Swizzle && BoolUniformOf(f, u) == in.param) {
          work.push_back(u);
          continue;
        }
        boolOnlyCond[size_t(in.param)] = false;
      }
    }
  }

  // Ifs.
  for (size_t i = 0; i < n; ++i) {
    const ir::Inst& in = f.insts[i];
    if (in.dead || in.op != Op::If) continue;
    int u = BoolUniformOf(f, in.args[0]);
    if (u >= 0 && boolOnlyCond[size_t(u)] && boolSeen[size_t(u)] && p.flow >= 1 && p.boolConsts > 0) {
      plan.ifKind[i] = IfKind::Static;
      plan.ifBool[i] = u;
      plan.boolUniform[size_t(u)] = true;
      continue;
    }
    if (p.flow >= 2) {
      plan.ifKind[i] = IfKind::Dynamic;
      continue;
    }
    // predication: the branches hold no flow control and no discard
    bool simple = matchOf[i] > 0;
    for (int k = int(i) + 1; simple && k < matchOf[i]; ++k) {
      Op op = f.insts[size_t(k)].op;
      if (f.insts[size_t(k)].dead) continue;
      if ((ir::IsMarker(op) && op != Op::Else) || op == Op::Kill) simple = false;
    }
    if (p.predication && simple) {
      plan.ifKind[i] = IfKind::Predicated;
      continue;
    }
    diags.Error(in.loc, 4532, fmt::format("cannot map expression to {} shader instruction set: {} cannot branch on a computed "
                                          "condition ({}); use [flatten]", Stage(p), p.name,
                                          p.predication ? "predication only covers branches without nested flow control or discard"
                                                        : "no dynamic flow control or predication"));
    ok = false;
  }

  // Loops: trip counts, counters, breaks.
  for (size_t i = 0; i < n; ++i) {
    const ir::Inst& in = f.insts[i];
    if (in.dead) continue;
    if (in.op == Op::Loop) {
      const ir::LoopInfo& li = f.loops[size_t(in.param)];
      if (li.tripUniform >= 0) {
        plan.intUniform[size_t(li.tripUniform)] = true;
      } else if (li.trip > 255) {
        diags.Error(in.loc, 3511, fmt::format("unable to unroll loop, loop does not appear to terminate in a timely manner "
                                              "({} iterations) or unrolled loop is too large, and rep/loop count at most 255 "
                                              "iterations; use the [unroll(n)] attribute to force an exact higher number", li.trip));
        ok = false;
      }
    }
    if ((in.op == Op::Break || in.op == Op::BreakIf) && p.flow < 2) {
      diags.Error(in.loc, 4532, fmt::format("cannot map expression to {} shader instruction set: break needs dynamic flow control, "
                                            "which {} does not have", Stage(p), p.name));
      ok = false;
    }
    if (in.op == Op::LoopIndex) {
      const ir::LoopInfo& li = f.loops[size_t(in.param)];
      // loop aL, i# takes start and step from i#.y/.z: a constant trip count has them in the defi hlslc writes;
      // a run-time count (always start 0, step 1) is a scalar int uniform's own i#, which D3DX sets to
      // (n, 0, 1, 0) (ID3DXConstantTable fills the components a parameter does not cover with 0, 0, 1, 0), so
      // its .y/.z are the start and step, as fxc's `loop aL, i#` over an int uniform assumes
      bool alRange = li.start >= 0 && li.start <= 255 && li.step >= -128 && li.step <= 127 &&
                     (li.tripUniform < 0 || (li.start == 0 && li.step == 1));
      for (ir::ValueId u : users(ir::ValueId(i))) {
        const ir::Inst& ui = f.insts[u];
        // aL addresses c# in vertex shaders, inside its own loop only (aL is the innermost loop's counter)
        bool viaAL = ui.op == Op::UniformIndexed && ui.args[0] == ir::ValueId(i) && !p.IsPixel() && p.major >= 2 &&
                     alRange && plan.loopOf[u] >= 0 && f.insts[size_t(plan.loopOf[u])].param == in.param;
        if (viaAL) {
          plan.indexAL[u] = true;
          plan.loopAL[size_t(in.param)] = true;
        } else {
          plan.loopShadow[size_t(in.param)] = true;
        }
      }
    }
    if (in.op == Op::UniformIndexed && p.IsPixel()) {
      diags.Error(in.loc, 4511, "relative addressing not allowed for pixel shaders");
      ok = false;
    }
  }
  // A loop aL that also needs its counter as a value keeps both (aL for the indexing, a temporary for the rest).
  for (size_t k = 0; k < f.loops.size(); ++k)
    if (plan.loopAL[k] && p.IsPixel()) plan.loopAL[k] = false;

  // Divergent constructs: dynamic/predicated ifs, loops holding a break of their own.
  std::vector<bool> divergent(n, false);
  for (size_t i = 0; i < n; ++i) {
    const ir::Inst& in = f.insts[i];
    if (in.dead) continue;
    if (in.op == Op::If && plan.ifKind[i] != IfKind::Static) divergent[i] = true;
    if ((in.op == Op::Break || in.op == Op::BreakIf) && plan.loopOf[i] >= 0) divergent[size_t(plan.loopOf[i])] = true;
  }
  if (p.IsPixel() && p.major >= 2)
    for (size_t i = 0; i < n; ++i) {
      const ir::Inst& in = f.insts[i];
      // texld/texldp/texldb and dsx/dsy take gradients from the 2x2 quad; texldl and texldd (explicit) do not
      bool gradient = (in.op == Op::Tex && !ir::TexExplicitLod(in.param2)) || in.op == Op::Dsx || in.op == Op::Dsy;
      if (in.dead || !gradient) continue;
      int outer = -1;  // the outermost divergent marker enclosing i
      for (int m = plan.blockOf[i]; m >= 0; m = plan.blockOf[size_t(m)])
        if (divergent[size_t(m)]) outer = m;
      if (outer < 0) continue;
      ir::ValueId c = in.args[0];
      bool identity = true;
      while (f.insts[c].op == Op::Swizzle) {
        for (int k = 0; k < f.insts[c].width; ++k) identity = identity && f.insts[c].swz[size_t(k)] == k;
        c = f.insts[c].args[0];
      }
      if (f.insts[c].op == Op::Input && identity) continue;  // an interpolated coordinate: allowed anywhere
      if (in.args[0] < ir::ValueId(outer)) {
        plan.hoistTo[i] = outer;
        diags.Warning(in.loc, 4121, "gradient-based operations must be moved out of flow control to prevent divergence. "
                                    "Performance may improve by using a non-gradient operation");
        continue;
      }
      if (f.insts[size_t(outer)].op == Op::Loop)
        diags.Error(in.loc, 4014, "cannot have gradient operations inside loops with divergent flow control");
      else
        diags.Error(in.loc, 4121, "gradient-based operations must be moved out of flow control to prevent divergence; "
                                  "the coordinate is computed inside it (use tex2Dlod or tex2Dgrad)");
      ok = false;
    }
  return ok;
}

}  // namespace hlslc::codegen
