// A small reference interpreter of the IR for the unit tests (test_structured.cpp, test_flatten.cpp):
// structured blocks, variables, loops, Kill; independent of codegen and the VM.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "compiler/ir/ir.h"

namespace hlslc::interp {

using V4 = std::array<float, 4>;

// Runs the function: inputs by index, uniforms by name (register r of uniform u at uniforms[name][r]).
struct Interp {
  const ir::Function& f;
  std::vector<V4> inputs;
  std::map<std::string, std::vector<V4>> uniforms;
  std::vector<V4> outputs = std::vector<V4>(8, V4{});
  bool killed = false;  // a Kill saw a component below 0
  int steps = 0;

  V4 Uni(int u, int reg) {
    auto it = uniforms.find(f.uniforms[size_t(u)].name);
    if (it == uniforms.end() || reg < 0 || size_t(reg) >= it->second.size()) return {};
    return it->second[size_t(reg)];
  }
  void Run() {
    ir::BlockMap bm = ir::MapBlocks(f);
    std::vector<V4> val(f.insts.size());
    std::vector<std::vector<V4>> mem(f.vars.size());
    for (size_t v = 0; v < f.vars.size(); ++v) mem[v].assign(size_t(f.vars[v].elements), V4{});
    std::vector<int> iter(f.loops.size(), 0);
    auto at = [&](ir::ValueId a, int k) { return f.insts[a].width == 1 ? val[a][0] : val[a][size_t(k)]; };
    size_t pc = 0;
    while (pc < f.insts.size() && ++steps < 100000) {
      const ir::Inst& in = f.insts[pc];
      V4 r{};
      auto comp = [&](auto fn) {
        for (int k = 0; k < in.width; ++k) r[size_t(k)] = fn(k);
      };
      switch (in.op) {
        case ir::Op::Input: r = inputs[size_t(in.param)]; break;
        case ir::Op::Uniform: r = Uni(in.param, in.param2); break;
        case ir::Op::UniformIndexed: r = Uni(in.param, in.param2 + int(val[in.args[0]][0])); break;
        case ir::Op::Const: r = in.f; break;
        case ir::Op::Swizzle: comp([&](int k) { return val[in.args[0]][in.swz[size_t(k)]]; }); break;
        case ir::Op::Compose: {
          int o = 0;
          for (ir::ValueId a : in.args)
            for (int k = 0; k < f.insts[a].width; ++k) r[size_t(o++)] = val[a][size_t(k)];
          break;
        }
        case ir::Op::Neg: comp([&](int k) { return -at(in.args[0], k); }); break;
        case ir::Op::Abs: comp([&](int k) { return std::fabs(at(in.args[0], k)); }); break;
        case ir::Op::Sat: comp([&](int k) { return std::fmin(1.f, std::fmax(0.f, at(in.args[0], k))); }); break;
        case ir::Op::Rcp: r[0] = 1 / at(in.args[0], 0); break;
        case ir::Op::Frc: comp([&](int k) { float x = at(in.args[0], k); return x - std::floor(x); }); break;
        case ir::Op::Add: comp([&](int k) { return at(in.args[0], k) + at(in.args[1], k); }); break;
        case ir::Op::Mul: comp([&](int k) { return at(in.args[0], k) * at(in.args[1], k); }); break;
        case ir::Op::Min: comp([&](int k) { return std::fmin(at(in.args[0], k), at(in.args[1], k)); }); break;
        case ir::Op::Max: comp([&](int k) { return std::fmax(at(in.args[0], k), at(in.args[1], k)); }); break;
        case ir::Op::Slt: comp([&](int k) { return at(in.args[0], k) < at(in.args[1], k) ? 1.f : 0.f; }); break;
        case ir::Op::Sge: comp([&](int k) { return at(in.args[0], k) >= at(in.args[1], k) ? 1.f : 0.f; }); break;
        case ir::Op::Mad: comp([&](int k) { return at(in.args[0], k) * at(in.args[1], k) + at(in.args[2], k); }); break;
        case ir::Op::Lrp:
          comp([&](int k) { return at(in.args[0], k) * (at(in.args[1], k) - at(in.args[2], k)) + at(in.args[2], k); });
          break;
        case ir::Op::Cmp: comp([&](int k) { return at(in.args[0], k) >= 0 ? at(in.args[1], k) : at(in.args[2], k); }); break;
        case ir::Op::Dot: {
          float s = 0;
          for (int k = 0; k < f.insts[in.args[0]].width; ++k) s += at(in.args[0], k) * at(in.args[1], k);
          r[0] = s;
          break;
        }
        case ir::Op::Load: {
          int e = in.param2 + (in.args.empty() ? 0 : int(val[in.args[0]][0]));
          r = mem[size_t(in.param)][size_t(std::clamp(e, 0, f.vars[size_t(in.param)].elements - 1))];
          break;
        }
        case ir::Op::Store: {
          int e = in.param2 + (in.args.size() < 2 ? 0 : int(val[in.args[1]][0]));
          mem[size_t(in.param)][size_t(std::clamp(e, 0, f.vars[size_t(in.param)].elements - 1))] = val[in.args[0]];
          break;
        }
        case ir::Op::LoopIndex: {
          const ir::LoopInfo& l = f.loops[size_t(in.param)];
          r[0] = float(l.start + iter[size_t(in.param)] * l.step);
          break;
        }
        case ir::Op::Output: outputs[size_t(in.param)] = val[in.args[0]]; break;
        case ir::Op::Kill:
          for (int k = 0; k < f.insts[in.args[0]].width; ++k) killed = killed || at(in.args[0], k) < 0;
          break;
        case ir::Op::If:
          if (val[in.args[0]][0] == 0) {
            int e = bm.elseOf[pc];
            pc = size_t(e >= 0 ? e : bm.match[pc]) + 1;
            continue;
          }
          break;
        case ir::Op::Else: pc = size_t(bm.match[pc]) + 1; continue;  // end of the then-block
        case ir::Op::Loop: {
          const ir::LoopInfo& l = f.loops[size_t(in.param)];
          int trip = l.tripUniform >= 0 ? int(Uni(l.tripUniform, l.tripUniformReg)[0]) : l.trip;
          iter[size_t(in.param)] = 0;
          if (trip <= 0) {
            pc = size_t(bm.match[pc]) + 1;
            continue;
          }
          break;
        }
        case ir::Op::EndLoop: {
          int lp = bm.match[pc];
          const ir::LoopInfo& l = f.loops[size_t(f.insts[size_t(lp)].param)];
          int trip = l.tripUniform >= 0 ? int(Uni(l.tripUniform, l.tripUniformReg)[0]) : l.trip;
          if (++iter[size_t(f.insts[size_t(lp)].param)] < trip) {
            pc = size_t(lp) + 1;
            continue;
          }
          break;
        }
        case ir::Op::Break:
        case ir::Op::BreakIf: {
          if (in.op == ir::Op::BreakIf && val[in.args[0]][0] == 0) break;
          int p = bm.parent[pc];
          while (p >= 0 && f.insts[size_t(p)].op != ir::Op::Loop) p = bm.parent[size_t(p)];
          pc = size_t(bm.match[size_t(p)]) + 1;
          continue;
        }
        default: break;
      }
      val[pc] = r;
      ++pc;
    }
  }
};

}  // namespace hlslc::interp
