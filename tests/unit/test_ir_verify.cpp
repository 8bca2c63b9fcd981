// The structured IR's verifier rules (ir.h "Structure") and the passes' structure awareness (CSE scoping,
// Reorder placement), on IR built by hand.
#include <catch2/catch.hpp>
#include <cmath>

#include "compiler/opt/pass.h"
#include "ir_builder.h"

using namespace hlslc;

namespace {
struct S {
  ir::Function f;
  const profiles::Profile& p = *profiles::FindProfile("ps_3_0");
  opt::PassContext ctx{p, p.Version()};
  S() {
    f.inputs.push_back({"TEXCOORD", 0, 4, {}});
    f.outputs.push_back({"COLOR", 0, 4, {}});
    f.vars.push_back({"r", 4, 1, false, ir::ValueKind::Float, {}});
    f.vars.push_back({"a[]", 4, 3, false, ir::ValueKind::Float, {}});
    ir::LoopInfo l;
    l.trip = 4;
    l.usesIndex = true;
    f.loops.push_back(l);
  }
  ir::ValueId Add(ir::Op op, int width, std::vector<ir::ValueId> args = {}, int param = 0, int param2 = 0) {
    return test::Append(f, op, width, std::move(args), param, param2);
  }
  ir::ValueId Marker(ir::Op op, std::vector<ir::ValueId> args = {}, int param = 0) { return Add(op, 1, std::move(args), param); }
  std::string Check() {
    std::string e;
    return ir::Verify(f, e) ? std::string("ok") : e;
  }
};
}  // namespace

TEST_CASE("verify: a well-formed if/else and loop with loads, stores and a loop index") {
  S s;
  auto x = s.Add(ir::Op::Input, 4);
  auto c = s.Add(ir::Op::Swizzle, 1, {x});
  s.Add(ir::Op::Store, 4, {x}, 0);
  s.Marker(ir::Op::If, {c});
  auto y = s.Add(ir::Op::Add, 4, {x, x});
  s.Add(ir::Op::Store, 4, {y}, 0);
  s.Marker(ir::Op::Else);
  s.Add(ir::Op::Store, 4, {x}, 0);
  s.Marker(ir::Op::EndIf);
  s.Marker(ir::Op::Loop, {}, 0);
  auto i = s.Add(ir::Op::LoopIndex, 1, {}, 0);
  s.Marker(ir::Op::BreakIf, {c});
  s.Add(ir::Op::Store, 4, {x, i}, 1);
  auto e = s.Add(ir::Op::Load, 4, {i}, 1);
  s.Add(ir::Op::Store, 4, {e}, 0);
  s.Marker(ir::Op::EndLoop);
  auto r = s.Add(ir::Op::Load, 4, {}, 0);
  s.Add(ir::Op::Output, 4, {r}, 0);
  CHECK(s.Check() == "ok");
  CHECK_FALSE(ir::IsStraightLine(s.f));
  ir::BlockMap bm = ir::MapBlocks(s.f);
  CHECK(bm.match[3] == 8);   // if -> endif
  CHECK(bm.elseOf[3] == 6);
  CHECK(bm.match[6] == 8);   // else -> endif
  CHECK(bm.match[9] == 15);  // loop -> endloop
  CHECK(bm.parent[4] == 3);  // then-block
  CHECK(bm.parent[7] == 6);  // else-block
  CHECK(bm.parent[8] == -1);
  CHECK(bm.parent[11] == 9);
  // printed with the loop's trip count and counter
  CHECK(ir::Print(s.f).find("loop #0 trip=4 index=0+k*1") != std::string::npos);
}

TEST_CASE("verify: a then-block value is not visible in the else-block or after endif") {
  S s;
  auto x = s.Add(ir::Op::Input, 4);
  auto c = s.Add(ir::Op::Swizzle, 1, {x});
  s.Marker(ir::Op::If, {c});
  auto y = s.Add(ir::Op::Add, 4, {x, x});
  s.Marker(ir::Op::Else);
  s.Add(ir::Op::Add, 4, {y, x});
  s.Marker(ir::Op::EndIf);
  CHECK(s.Check().find("does not enclose") != std::string::npos);
  S t;
  x = t.Add(ir::Op::Input, 4);
  c = t.Add(ir::Op::Swizzle, 1, {x});
  t.Marker(ir::Op::If, {c});
  y = t.Add(ir::Op::Add, 4, {x, x});
  t.Marker(ir::Op::EndIf);
  t.Add(ir::Op::Output, 4, {y}, 0);
  CHECK(t.Check().find("does not enclose") != std::string::npos);
}

TEST_CASE("verify: structural errors") {
  {
    S s;
    s.Marker(ir::Op::Else);
    CHECK(s.Check().find("else without an open if") != std::string::npos);
  }
  {
    S s;
    s.Marker(ir::Op::Break);
    CHECK(s.Check().find("break outside a loop") != std::string::npos);
  }
  {
    S s;
    s.Add(ir::Op::LoopIndex, 1, {}, 0);
    CHECK(s.Check().find("loopindex outside its loop") != std::string::npos);
  }
  {
    S s;
    s.Marker(ir::Op::Loop, {}, 0);
    CHECK(s.Check().find("block not closed") != std::string::npos);
  }
  {
    S s;
    s.Marker(ir::Op::Loop, {}, 0);
    s.Marker(ir::Op::EndIf);
    CHECK(s.Check().find("endif without an open if") != std::string::npos);
  }
  {
    S s;
    auto x = s.Add(ir::Op::Input, 4);
    auto c = s.Add(ir::Op::Swizzle, 1, {x});
    s.Marker(ir::Op::If, {c});
    s.Add(ir::Op::Output, 4, {x}, 0);
    s.Marker(ir::Op::EndIf);
    CHECK(s.Check().find("output inside control flow") != std::string::npos);
  }
  {
    S s;
    auto x = s.Add(ir::Op::Input, 4);
    s.Marker(ir::Op::If, {x});
    s.Marker(ir::Op::EndIf);
    CHECK(s.Check().find("if condition must be a scalar") != std::string::npos);
  }
  {
    S s;
    auto x = s.Add(ir::Op::Input, 4);
    s.Add(ir::Op::Store, 4, {x}, 1, 3);  // a[3] of a 3-element array
    CHECK(s.Check().find("constant element out of range") != std::string::npos);
    s.f.insts.back().param2 = 2;
    CHECK(s.Check() == "ok");
    s.Add(ir::Op::Load, 3, {}, 1);
    CHECK(s.Check().find("load width") != std::string::npos);
  }
}

TEST_CASE("cse: a value is not reused outside the block that defines it") {
  S s;
  auto x = s.Add(ir::Op::Input, 4);
  auto c = s.Add(ir::Op::Swizzle, 1, {x});
  s.Marker(ir::Op::If, {c});
  auto y1 = s.Add(ir::Op::Add, 4, {x, x});
  s.Add(ir::Op::Store, 4, {y1}, 0);
  s.Marker(ir::Op::EndIf);
  auto y2 = s.Add(ir::Op::Add, 4, {x, x});  // same expression after endif: must stay
  auto y3 = s.Add(ir::Op::Add, 4, {x, x});  // same as y2 in the same block: merged
  auto l1 = s.Add(ir::Op::Load, 4, {}, 0);
  auto l2 = s.Add(ir::Op::Load, 4, {}, 0);  // loads are never merged
  auto m = s.Add(ir::Op::Mul, 4, {y2, y3});
  auto n = s.Add(ir::Op::Add, 4, {l1, l2});
  s.Add(ir::Op::Output, 4, {s.Add(ir::Op::Add, 4, {m, n})}, 0);
  REQUIRE(s.Check() == "ok");
  CHECK(opt::Cse(s.f, s.ctx));
  CHECK_FALSE(s.f.insts[y2].dead);
  CHECK(s.f.insts[y3].dead);
  CHECK_FALSE(s.f.insts[l2].dead);
  CHECK(s.f.insts[m].args[1] == y2);
  ir::Compact(s.f);
  CHECK(s.Check() == "ok");
}

TEST_CASE("reorder: an appended value used inside and after an if goes before the if") {
  S s;
  auto x = s.Add(ir::Op::Input, 4);
  auto c = s.Add(ir::Op::Swizzle, 1, {x});
  auto ifm = s.Marker(ir::Op::If, {c});
  auto u1 = s.Add(ir::Op::Add, 4, {x, x});
  s.Add(ir::Op::Store, 4, {u1}, 0);
  s.Marker(ir::Op::EndIf);
  auto u2 = s.Add(ir::Op::Mul, 4, {x, x});
  s.Add(ir::Op::Output, 4, {u2}, 0);
  // a pass appends v = neg(x) and makes both users read it
  auto v = opt::AppendOp(s.f, ir::Op::Neg, 4, {x}, {});
  s.f.insts[u1].args[1] = v;
  s.f.insts[u2].args[1] = v;
  opt::Reorder(s.f);
  REQUIRE(s.Check() == "ok");
  // neg now sits right before the if (index of the old if marker)
  CHECK(s.f.insts[ifm].op == ir::Op::Neg);
  CHECK(s.f.insts[ifm + 1].op == ir::Op::If);
}

TEST_CASE("verify and evaluate: sincos is (cos, sin) of a scalar, with 0 or 2 float4 constants") {
  S s;
  auto x = s.Add(ir::Op::Input, 4);
  auto a = s.Add(ir::Op::Swizzle, 1, {x});
  auto k1 = s.Add(ir::Op::Const, 4);
  auto k2 = s.Add(ir::Op::Const, 4);
  auto sc = s.Add(ir::Op::Sincos, 2, {a, k1, k2});
  s.Add(ir::Op::Sincos, 2, {a});
  CHECK(s.Check() == "ok");
  s.f.insts[sc].width = 4;
  CHECK(s.Check().find("2 components") != std::string::npos);
  s.f.insts[sc].width = 2;
  s.f.insts[sc].args = {a, k1};
  CHECK(s.Check().find("0 or 2 constants") != std::string::npos);
  s.f.insts[sc].args = {x};
  CHECK(s.Check().find("of a vector") != std::string::npos);
  s.f.insts[sc].args = {a, k1, x};
  CHECK(s.Check().find("float4 constants") != std::string::npos);
  // folding: cos and sin in float (the VM's rule), whatever the macro constants
  auto c = s.Add(ir::Op::Const, 1);
  s.f.insts[c].f = {0.5f, 0, 0, 0};
  ir::Inst fold;
  fold.op = ir::Op::Sincos;
  fold.width = 2;
  fold.args = {c, k1, k2};
  auto r = ir::Evaluate(s.f, fold);
  REQUIRE(r);
  CHECK((*r)[0] == std::cos(0.5f));
  CHECK((*r)[1] == std::sin(0.5f));
  fold.args = {a};
  CHECK_FALSE(ir::Evaluate(s.f, fold));
}

TEST_CASE("ir::ArgList: in place up to four values, on the heap beyond, with std::vector's semantics") {
  ir::ArgList a{7, 8};
  REQUIRE(a.size() == 2);
  CHECK(a[0] == 7);
  CHECK(a[1] == 8);
  a.push_back(9);
  a.push_back(10);
  a.push_back(11);  // the fifth value moves the list to the heap
  a.push_back(12);
  REQUIRE(a.size() == 6);
  std::vector<ir::ValueId> seen(a.begin(), a.end());
  CHECK(seen == std::vector<ir::ValueId>{7, 8, 9, 10, 11, 12});
  ir::ArgList copy = a;  // a copy owns its own storage
  copy[0] = 1;
  CHECK(a[0] == 7);
  CHECK(copy == ir::ArgList{1, 8, 9, 10, 11, 12});
  ir::ArgList moved = std::move(a);
  CHECK(a.empty());  // NOLINT(bugprone-use-after-move): moved-from is empty, as the passes expect
  CHECK(moved.size() == 6);
  moved.erase(moved.begin() + 1, moved.begin() + 4);  // drop 8, 9, 10
  CHECK(moved == ir::ArgList{7, 11, 12});
  moved.erase(moved.begin());
  CHECK(moved == ir::ArgList{11, 12});
  moved = std::vector<ir::ValueId>{3, 2, 1};
  CHECK(moved.back() == 1);
  ir::ArgList small{5};
  ir::ArgList small2 = std::move(small);  // in-place values are copied over
  CHECK(small2 == ir::ArgList{5});
  CHECK(small.empty());  // NOLINT(bugprone-use-after-move)
  const ir::ArgList& alias = small2;
  small2 = alias;  // self-assignment keeps the values
  CHECK(small2.size() == 1);
  small2.clear();
  CHECK(small2.empty());
}
