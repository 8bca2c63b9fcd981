// The IR verifier: every rule of "Structure" in ir.h plus each op's width rules, in one forward walk with a
// stack of open blocks (linear in the instructions).
#include <fmt/format.h>

#include "compiler/ir/ir.h"

namespace hlslc::ir {

namespace {

struct Open {
  int marker;      // instruction that opened the block (If, Else or Loop)
  uint32_t block;  // block id
  bool sawElse;    // an If block whose Else was seen (the current block is then the else-block)
};

}  // namespace

bool IsBranchComparison(const Function& f, ValueId v) {
  const Inst& in = f.insts[v];
  return (in.op == Op::Slt || in.op == Op::Sge) && in.width == 1 && f.insts[in.args[0]].width == 1 &&
         f.insts[in.args[1]].width == 1;
}

bool IsStraightLine(const Function& f) {
  for (const Inst& in : f.insts) {
    if (in.dead) continue;
    if (IsMarker(in.op) || in.op == Op::Load || in.op == Op::Store || in.op == Op::LoopIndex) return false;
  }
  return true;
}

BlockMap MapBlocks(const Function& f) {
  BlockMap m;
  size_t n = f.insts.size();
  m.parent.assign(n, -1);
  m.match.assign(n, -1);
  m.elseOf.assign(n, -1);
  std::vector<int> stack;  // opening If/Else/Loop markers
  std::vector<int> ifs;    // the If of each open If/Else entry (or the Loop)
  for (size_t i = 0; i < n; ++i) {
    const Inst& in = f.insts[i];
    if (in.dead) continue;
    if (in.op == Op::EndIf || in.op == Op::EndLoop || in.op == Op::Else) {
      if (stack.empty()) continue;  // unbalanced: Verify reports it
      int open = ifs.back();
      stack.pop_back();
      ifs.pop_back();
      m.parent[i] = stack.empty() ? -1 : stack.back();
      if (in.op == Op::Else) {
        m.elseOf[size_t(open)] = int(i);
        stack.push_back(int(i));
        ifs.push_back(open);
        continue;
      }
      m.match[size_t(open)] = int(i);
      m.match[i] = open;
      if (m.elseOf[size_t(open)] >= 0) m.match[size_t(m.elseOf[size_t(open)])] = int(i);
      continue;
    }
    m.parent[i] = stack.empty() ? -1 : stack.back();
    if (in.op == Op::If || in.op == Op::Loop) {
      stack.push_back(int(i));
      ifs.push_back(int(i));
    }
  }
  return m;
}

bool Verify(const Function& f, std::string& error) {
  // blockOf[v]: the block where value v is defined; open[b]: block b is open (enclosing the current point).
  std::vector<uint32_t> blockOf(f.insts.size(), 0);
  std::vector<bool> open(1, true);  // block 0 = root
  std::vector<Open> stack;
  std::vector<int> loopMarker(f.loops.size(), -1);
  std::vector<int> openLoops;  // loop ids of the open loops, innermost last
  uint32_t current = 0;
  auto newBlock = [&] {
    open.push_back(true);
    return uint32_t(open.size() - 1);
  };
  for (size_t i = 0; i < f.insts.size(); ++i) {
    const Inst& in = f.insts[i];
    if (in.dead) continue;
    auto fail = [&](std::string m) {
      error = fmt::format("%{} ({}): {}", i, OpName(in.op), m);
      return false;
    };
    int arity = OpArity(in.op);
    if (arity >= 0 && int(in.args.size()) != arity) return fail("wrong number of arguments");
    if (in.width < 1 || in.width > 4) return fail("width out of range");
    for (ValueId a : in.args) {
      if (a >= i) return fail(fmt::format("argument %{} is not defined before use", a));
      if (f.insts[a].dead) return fail(fmt::format("argument %{} is dead", a));
      if (!HasValue(f.insts[a].op)) return fail(fmt::format("argument %{} has no value", a));
      if (!open[blockOf[a]]) return fail(fmt::format("argument %{} is defined in a block that does not enclose this use", a));
    }
    blockOf[i] = current;
    auto w = [&](size_t n) { return int(f.insts[in.args[n]].width); };
    auto scalarIndex = [&](size_t n) { return n < in.args.size() && w(n) != 1; };
    switch (in.op) {
      case Op::Swizzle:
        for (int k = 0; k < in.width; ++k)
          if (in.swz[size_t(k)] >= w(0)) return fail("swizzle selects a component the argument lacks");
        break;
      case Op::Compose: {
        int total = 0;
        for (size_t n = 0; n < in.args.size(); ++n) total += w(n);
        if (total != in.width) return fail("compose width differs from the sum of its parts");
        break;
      }
      case Op::Dot:
        if (in.width != 1 || w(0) != w(1) || w(0) < 2) return fail("dot needs two equal vectors and width 1");
        break;
      case Op::Rcp:
      case Op::Rsq:
      case Op::Exp2:
      case Op::Log2:
      case Op::Pow:
        if (in.width != 1) return fail("scalar operation with width > 1");
        for (size_t n = 0; n < in.args.size(); ++n)
          if (w(n) != 1) return fail("scalar operation with a vector argument");
        break;
      case Op::Sincos:
        if (in.width != 2) return fail("sincos produces 2 components (cos, sin)");
        if (in.args.size() != 1 && in.args.size() != 3) return fail("sincos takes a value and 0 or 2 constants");
        if (w(0) != 1) return fail("sincos of a vector");
        for (size_t n = 1; n < in.args.size(); ++n)
          if (w(n) != 4 || f.insts[in.args[n]].op != Op::Const) return fail("sincos constants must be float4 constants");
        break;
      case Op::Nrm:
      case Op::Cross:
        if (in.width != 3) return fail("nrm/cross produce 3 components");
        break;
      case Op::Input:
        if (in.param < 0 || size_t(in.param) >= f.inputs.size()) return fail("input index out of range");
        break;
      case Op::Output:
        if (in.param < 0 || size_t(in.param) >= f.outputs.size()) return fail("output index out of range");
        if (!stack.empty()) return fail("output inside control flow (outputs belong to the root block)");
        break;
      case Op::Uniform:
      case Op::Tex:
      case Op::TexGrad:
        if (in.op == Op::TexGrad && (w(1) != w(0) || w(2) != w(0))) return fail("texgrad gradients differ from the coordinate's width");
        if (in.param < 0 || size_t(in.param) >= f.uniforms.size()) return fail("uniform index out of range");
        break;
      case Op::UniformIndexed:
        if (in.param < 0 || size_t(in.param) >= f.uniforms.size()) return fail("uniform index out of range");
        if (in.param2 < 0 || in.param2 >= f.uniforms[size_t(in.param)].regCount) return fail("register offset out of range");
        if (w(0) != 1) return fail("the index must be a scalar");
        if (in.width != 4) return fail("an indexed uniform register has width 4");
        break;
      case Op::Const:
      case Op::Kill: break;
      case Op::Load:
      case Op::Store: {
        if (in.param < 0 || size_t(in.param) >= f.vars.size()) return fail("variable index out of range");
        const VarInfo& v = f.vars[size_t(in.param)];
        if (in.param2 < 0 || in.param2 >= v.elements) return fail("constant element out of range");
        if (in.op == Op::Load) {
          if (in.args.size() > 1) return fail("load takes at most an index");
          if (scalarIndex(0)) return fail("the index must be a scalar");
          if (in.width != v.width) return fail("load width differs from the variable's");
        } else {
          if (in.args.empty() || in.args.size() > 2) return fail("store takes a value and an optional index");
          if (w(0) != v.width) return fail("stored value's width differs from the variable's");
          if (scalarIndex(1)) return fail("the index must be a scalar");
        }
        break;
      }
      case Op::LoopIndex: {
        if (in.width != 1) return fail("loopindex is a scalar");
        bool enclosed = false;
        for (int l : openLoops) enclosed = enclosed || l == in.param;
        if (!enclosed) return fail("loopindex outside its loop");
        break;
      }
      case Op::If:
        if (w(0) != 1) return fail("if condition must be a scalar");
        stack.push_back({int(i), current = newBlock(), false});
        break;
      case Op::Else:
        if (stack.empty() || f.insts[size_t(stack.back().marker)].op != Op::If || stack.back().sawElse)
          return fail("else without an open if");
        open[stack.back().block] = false;
        stack.back().block = current = newBlock();
        stack.back().sawElse = true;
        break;
      case Op::EndIf:
      case Op::EndLoop: {
        Op want = in.op == Op::EndIf ? Op::If : Op::Loop;
        if (stack.empty() || f.insts[size_t(stack.back().marker)].op != want)
          return fail(in.op == Op::EndIf ? "endif without an open if" : "endloop without an open loop");
        open[stack.back().block] = false;
        if (want == Op::Loop) openLoops.pop_back();
        stack.pop_back();
        current = 0;
        for (auto it = stack.rbegin(); it != stack.rend(); ++it) {
          current = it->block;
          break;
        }
        break;
      }
      case Op::Loop: {
        if (in.param < 0 || size_t(in.param) >= f.loops.size()) return fail("loop index out of range");
        if (loopMarker[size_t(in.param)] >= 0) return fail("loop info used by two loops");
        loopMarker[size_t(in.param)] = int(i);
        const LoopInfo& l = f.loops[size_t(in.param)];
        if (l.tripUniform >= 0 && size_t(l.tripUniform) >= f.uniforms.size()) return fail("trip-count uniform out of range");
        if (l.tripUniform < 0 && l.trip < 0) return fail("negative trip count");
        openLoops.push_back(in.param);
        stack.push_back({int(i), current = newBlock(), false});
        break;
      }
      case Op::Break:
      case Op::BreakIf:
        if (openLoops.empty()) return fail("break outside a loop");
        if (in.op == Op::BreakIf && w(0) != 1) return fail("breakif condition must be a scalar");
        break;
      default:
        // component-wise: every argument is as wide as the result or a scalar
        for (size_t n = 0; n < in.args.size(); ++n)
          if (w(n) != in.width && w(n) != 1) return fail("component-wise operation with mismatched widths");
        break;
    }
    if (IsMarker(in.op) && in.width != 1) return fail("markers have width 1");
  }
  if (!stack.empty()) {
    error = fmt::format("%{} ({}): block not closed", stack.back().marker, OpName(f.insts[size_t(stack.back().marker)].op));
    return false;
  }
  return true;
}

}  // namespace hlslc::ir
