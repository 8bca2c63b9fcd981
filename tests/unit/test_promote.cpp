// opt::Promote (mem2reg for code without control flow): hand-built IR with Loads and Stores of constant and
// run-time elements, promoted, verified straight-line, and evaluated by a small evaluator written here. The
// expected values follow from the stores by hand.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>

#include "compiler/opt/pass.h"
#include "ir_builder.h"

using namespace hlslc;

namespace {

struct P {
  ir::Function f;
  const profiles::Profile& p = *profiles::FindProfile("ps_2_0");
  opt::PassContext ctx{p, p.Version()};
  P() {
    f.inputs.push_back({"TEXCOORD", 0, 4, {}});
    f.outputs.push_back({"COLOR", 0, 4, {}});
    f.vars.push_back({"a[]", 1, 3, false, ir::ValueKind::Float, {}});  // float a[3]
    f.vars.push_back({"v", 4, 1, false, ir::ValueKind::Float, {}});    // float4 v
  }
  ir::ValueId Add(ir::Op op, int width, std::vector<ir::ValueId> args = {}, int param = 0, int param2 = 0) {
    return test::Append(f, op, width, std::move(args), param, param2);
  }
  ir::ValueId K(float x, int width = 1) {
    ir::ValueId id = Add(ir::Op::Const, width);
    for (int k = 0; k < width; ++k) f.insts[id].f[size_t(k)] = x;
    return id;
  }
  // Evaluates the straight-line result for one input and returns output 0.
  std::array<float, 4> Run(std::array<float, 4> input) const {
    std::vector<std::array<float, 4>> val(f.insts.size());
    std::array<float, 4> out{};
    auto at = [&](ir::ValueId a, int k) { return f.insts[a].width == 1 ? val[a][0] : val[a][size_t(k)]; };
    for (size_t i = 0; i < f.insts.size(); ++i) {
      const ir::Inst& in = f.insts[i];
      if (in.dead) continue;
      std::array<float, 4> r{};
      for (int k = 0; k < in.width; ++k) {
        switch (in.op) {
          case ir::Op::Input: r[size_t(k)] = input[size_t(k)]; break;
          case ir::Op::Const: r[size_t(k)] = in.f[size_t(k)]; break;
          case ir::Op::Swizzle: r[size_t(k)] = val[in.args[0]][in.swz[size_t(k)]]; break;
          case ir::Op::Neg: r[size_t(k)] = -at(in.args[0], k); break;
          case ir::Op::Add: r[size_t(k)] = at(in.args[0], k) + at(in.args[1], k); break;
          case ir::Op::Sge: r[size_t(k)] = at(in.args[0], k) >= at(in.args[1], k) ? 1.f : 0.f; break;
          case ir::Op::Lrp: {
            float w = at(in.args[0], k), a = at(in.args[1], k), b = at(in.args[2], k);
            r[size_t(k)] = w * (a - b) + b;
            break;
          }
          case ir::Op::Output: out[size_t(k)] = at(in.args[0], k); break;
          default: FAIL("unexpected op " << ir::OpName(in.op));
        }
      }
      val[i] = r;
    }
    return out;
  }
};

}  // namespace

TEST_CASE("promote: constant elements, a never-stored element, the last store wins") {
  P s;
  auto x = s.Add(ir::Op::Input, 4);
  s.Add(ir::Op::Store, 1, {s.K(5)}, 0, 0);    // a[0] = 5
  s.Add(ir::Op::Store, 1, {s.K(7)}, 0, 2);    // a[2] = 7
  s.Add(ir::Op::Store, 1, {s.K(9)}, 0, 2);    // a[2] = 9
  s.Add(ir::Op::Store, 4, {x}, 1, 0);         // v = input
  auto a0 = s.Add(ir::Op::Load, 1, {}, 0, 0);
  auto a1 = s.Add(ir::Op::Load, 1, {}, 0, 1);  // never stored: 0
  auto a2 = s.Add(ir::Op::Load, 1, {}, 0, 0);
  auto two = s.K(2);
  auto a2b = s.Add(ir::Op::Load, 1, {two}, 0, 0);  // constant index argument: a[0 + 2]
  auto v = s.Add(ir::Op::Load, 4, {}, 1, 0);
  auto sum = s.Add(ir::Op::Add, 1, {a0, a1});
  auto sum2 = s.Add(ir::Op::Add, 1, {sum, a2b});
  auto sum3 = s.Add(ir::Op::Add, 1, {sum2, a2});
  auto out = s.Add(ir::Op::Add, 4, {v, sum3});
  s.Add(ir::Op::Output, 4, {out}, 0);
  std::string err;
  REQUIRE(ir::Verify(s.f, err));
  REQUIRE(opt::Promote(s.f, s.ctx));
  ir::Compact(s.f);
  REQUIRE(ir::Verify(s.f, err));
  CHECK(ir::IsStraightLine(s.f));
  auto r = s.Run({1, 2, 3, 4});
  CHECK(r == std::array<float, 4>{20, 21, 22, 23});  // 5 + 0 + 9 + 5 = 19, plus the input
  CHECK_FALSE(opt::Promote(s.f, s.ctx));  // nothing left to promote
}

TEST_CASE("promote: run-time index reads and writes select over the elements, clamped") {
  // a[0] = 10, a[1] = 20, a[2] = 30; a[i] = 99 with i = input.x; the output reads a[which], or a[input.y] for
  // which = 3. Out of range, the write and the read name the nearest element.
  for (float i : {-2.f, 0.f, 1.f, 2.f, 5.f}) {
    for (float j : {-1.f, 0.f, 1.f, 2.f, 3.f}) {
      for (int which = 0; which < 4; ++which) {
        P s;
        auto x = s.Add(ir::Op::Input, 4);
        auto ix = s.Add(ir::Op::Swizzle, 1, {x});
        s.f.insts[ix].swz = {0, 0, 0, 0};
        auto jx = s.Add(ir::Op::Swizzle, 1, {x});
        s.f.insts[jx].swz = {1, 0, 0, 0};
        s.Add(ir::Op::Store, 1, {s.K(10)}, 0, 0);
        s.Add(ir::Op::Store, 1, {s.K(20)}, 0, 1);
        s.Add(ir::Op::Store, 1, {s.K(30)}, 0, 2);
        s.Add(ir::Op::Store, 1, {s.K(99), ix}, 0, 0);
        auto e = which < 3 ? s.Add(ir::Op::Load, 1, {}, 0, which) : s.Add(ir::Op::Load, 1, {jx}, 0, 0);
        s.Add(ir::Op::Output, 1, {e}, 0);
        std::string err;
        REQUIRE(ir::Verify(s.f, err));
        REQUIRE(opt::Promote(s.f, s.ctx));
        ir::Compact(s.f);
        REQUIRE(ir::Verify(s.f, err));
        REQUIRE(ir::IsStraightLine(s.f));
        float a[3] = {10, 20, 30};
        a[int(std::fmax(0.f, std::fmin(2.f, i)))] = 99;
        float expect = which < 3 ? a[which] : a[int(std::fmax(0.f, std::fmin(2.f, j)))];
        INFO("i = " << i << ", j = " << j << ", which = " << which);
        CHECK(s.Run({i, j, 0, 0})[0] == expect);
      }
    }
  }
}

TEST_CASE("promote: structured code is left to code generation") {
  P s;
  auto x = s.Add(ir::Op::Input, 4);
  auto c = s.Add(ir::Op::Swizzle, 1, {x});
  s.Add(ir::Op::Store, 4, {x}, 1, 0);
  s.Add(ir::Op::If, 1, {c});
  s.Add(ir::Op::Store, 4, {s.K(1, 4)}, 1, 0);
  s.Add(ir::Op::EndIf, 1);
  auto v = s.Add(ir::Op::Load, 4, {}, 1, 0);
  s.Add(ir::Op::Output, 4, {v}, 0);
  std::string err;
  REQUIRE(ir::Verify(s.f, err));
  CHECK_FALSE(opt::Promote(s.f, s.ctx));
}
