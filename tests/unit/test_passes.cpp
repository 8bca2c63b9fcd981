#include <catch2/catch.hpp>

#include "compiler/opt/pass.h"

using namespace hlslc;

namespace {
struct Fixture {
  ir::Function f;
  ir::Builder b{f};
  const profiles::Profile& p = *profiles::FindProfile("ps_2_0");
  opt::PassContext ctx{p, p.Version()};
  Fixture() {
    f.inputs.push_back({"TEXCOORD", 0, 4, {}});
    f.outputs.push_back({"COLOR", 0, 4, {}});
  }
  ir::ValueId In() {
    ir::Inst i;
    i.op = ir::Op::Input;
    i.param = 0;
    return b.Add(i);
  }
  void Out(ir::ValueId v) {
    ir::Inst o;
    o.op = ir::Op::Output;
    o.width = 4;
    o.args = {v};
    b.Add(o);
  }
};
}  // namespace

TEST_CASE("const-fold: identities and x*2 -> x+x") {
  Fixture t;
  ir::ValueId x = t.In();
  ir::ValueId two = t.b.Const({2, 2, 2, 2}, 4, {});
  t.Out(t.b.Binary(ir::Op::Mul, x, two, 4, {}));
  CHECK(opt::ConstFold(t.f, t.ctx));
  ir::Compact(t.f);
  opt::Dce(t.f, t.ctx);
  ir::Compact(t.f);
  CHECK(ir::Print(t.f) == "%0:4 = input TEXCOORD0\n%1:4 = add %0, %0\noutput COLOR0, %1\n");
}

TEST_CASE("const-fold: exact identities (x*1, x + -0), x + 0 as fxc folds it; not x*0") {
  Fixture t;
  ir::ValueId x = t.In();
  ir::ValueId one = t.b.Const({1, 1, 1, 1}, 4, {});
  ir::ValueId zero = t.b.Const({0, 0, 0, 0}, 4, {});
  ir::ValueId negZero = t.b.Const({-0.f, -0.f, -0.f, -0.f}, 4, {});
  ir::ValueId a = t.b.Binary(ir::Op::Mul, x, one, 4, {});        // x
  ir::ValueId b = t.b.Binary(ir::Op::Add, a, negZero, 4, {});    // x
  ir::ValueId c = t.b.Binary(ir::Op::Mul, b, zero, 4, {});       // stays: inf * 0 is NaN, -1 * 0 is -0
  t.Out(t.b.Binary(ir::Op::Add, c, zero, 4, {}));                // folds (fxc): only -0 + 0 = +0 changes
  CHECK(opt::ConstFold(t.f, t.ctx));
  ir::Compact(t.f);
  opt::Dce(t.f, t.ctx);
  ir::Compact(t.f);
  CHECK(ir::Print(t.f) == "%0:4 = input TEXCOORD0\n%1:4 = const 0, 0, 0, 0\n%2:4 = mul %0, %1\noutput COLOR0, %2\n");
}

TEST_CASE("const-fold: a long chain of replaced values resolves in one pass") {
  Fixture t;
  ir::ValueId x = t.In();
  ir::ValueId one = t.b.Const({1, 1, 1, 1}, 4, {});
  ir::ValueId v = x;
  for (int i = 0; i < 10000; ++i) v = t.b.Binary(ir::Op::Mul, v, one, 4, {});
  t.Out(v);
  CHECK(opt::ConstFold(t.f, t.ctx));
  opt::Dce(t.f, t.ctx);
  ir::Compact(t.f);
  CHECK(ir::Print(t.f) == "%0:4 = input TEXCOORD0\noutput COLOR0, %0\n");
}

TEST_CASE("const-fold: pow of a literal folds as the emitted code computes it") {
  // pow(-2, 3) is 8 everywhere (pow is |x|^y; pow-expand multiplies |x|); pow(1.7, 3) depends on the profile
  Fixture t;
  ir::ValueId p = t.b.Binary(ir::Op::Pow, t.b.Const({-2, 0, 0, 0}, 1, {}), t.b.Const({3, 0, 0, 0}, 1, {}), 1, {});
  CHECK(t.f.insts[p].op == ir::Op::Const);  // every profile agrees: folded by the builder
  CHECK(t.f.insts[p].f[0] == 8.0f);
  ir::ValueId q = t.b.Binary(ir::Op::Pow, t.b.Const({1.7f, 0, 0, 0}, 1, {}), t.b.Const({3, 0, 0, 0}, 1, {}), 1, {});
  CHECK(t.f.insts[q].op == ir::Op::Pow);  // x*x*x and powf(x, 3) round differently: left to the pass
  t.Out(t.b.Swizzle(q, {0, 0, 0, 0}, {}));
  CHECK(opt::ConstFold(t.f, t.ctx));
  CHECK(t.f.insts[q].op == ir::Op::Const);
  CHECK(t.f.insts[q].f[0] == ir::PowChain(1.7f, 3));  // 4.91300011, powf gives 4.91300058
}

TEST_CASE("mad-fusion: a*b + c") {
  Fixture t;
  ir::ValueId x = t.In();
  ir::ValueId m = t.b.Binary(ir::Op::Mul, x, x, 4, {});
  t.Out(t.b.Binary(ir::Op::Add, m, x, 4, {}));
  CHECK(opt::MadFusion(t.f, t.ctx));
  ir::Compact(t.f);
  std::string err;
  CHECK(ir::Verify(t.f, err));
  CHECK(ir::Print(t.f) == "%0:4 = input TEXCOORD0\n%1:4 = mad %0, %0, %0\noutput COLOR0, %1\n");
}

TEST_CASE("mad-fusion: c + compose(a*b, 0) is compose(mad(a, b, c.x), c.y)") {
  // a blur tap's coordinate, uv + float2(k * texel.x, 0)
  Fixture t;
  ir::ValueId x = t.In();
  ir::ValueId uv = t.b.Swizzle(x, {0, 1}, {});
  ir::ValueId m = t.b.Binary(ir::Op::Mul, t.b.Swizzle(x, {2}, {}), t.b.Swizzle(x, {3}, {}), 1, {});
  ir::ValueId zero = t.b.Const({0, 0, 0, 0}, 1, {});
  ir::ValueId c = t.b.Binary(ir::Op::Add, uv, t.b.Compose({m, zero}, {}), 2, {});
  t.Out(t.b.Swizzle(c, {0, 1, 1, 1}, {}));
  CHECK(opt::MadFusion(t.f, t.ctx));
  opt::Dce(t.f, t.ctx);
  ir::Compact(t.f);
  std::string err;
  CHECK(ir::Verify(t.f, err));
  const std::string ir = ir::Print(t.f);
  INFO(ir);
  CHECK(ir.find("= mad ") != std::string::npos);
  CHECK(ir.find("= add ") == std::string::npos);
  CHECK(ir.find("= mul ") == std::string::npos);
  // two products are not fused (two adds would replace one)
  Fixture u;
  ir::ValueId y = u.In();
  ir::ValueId m1 = u.b.Binary(ir::Op::Mul, u.b.Swizzle(y, {2}, {}), u.b.Swizzle(y, {3}, {}), 1, {});
  ir::ValueId m2 = u.b.Binary(ir::Op::Mul, u.b.Swizzle(y, {1}, {}), u.b.Swizzle(y, {3}, {}), 1, {});
  u.Out(u.b.Swizzle(u.b.Binary(ir::Op::Add, u.b.Swizzle(y, {0, 1}, {}), u.b.Compose({m1, m2}, {}), 2, {}), {0, 1, 1, 1}, {}));
  CHECK(!opt::MadFusion(u.f, u.ctx));
}

TEST_CASE("pow-expand: x^8 is three multiplications") {
  Fixture t;
  ir::ValueId x = t.b.Swizzle(t.In(), {0}, {});
  ir::ValueId e = t.b.Const({8, 0, 0, 0}, 1, {});
  ir::ValueId p = t.b.Binary(ir::Op::Pow, x, e, 1, {});
  t.Out(t.b.Swizzle(p, {0, 0, 0, 0}, {}));
  CHECK(opt::PowExpand(t.f, t.ctx));
  opt::Dce(t.f, t.ctx);
  ir::Compact(t.f);
  int muls = 0;
  for (auto& in : t.f.insts) muls += in.op == ir::Op::Mul;
  CHECK(muls == 3);
  std::string err;
  CHECK(ir::Verify(t.f, err));
}

TEST_CASE("pow-expand: an odd power multiplies |x| unless x is not negative") {
  Fixture t;
  ir::ValueId x = t.b.Swizzle(t.In(), {0}, {});
  ir::ValueId three = t.b.Const({3, 0, 0, 0}, 1, {});
  ir::ValueId p = t.b.Binary(ir::Op::Pow, x, three, 1, {});
  ir::ValueId q = t.b.Binary(ir::Op::Pow, t.b.Unary(ir::Op::Sat, x, 1, {}), three, 1, {});
  t.Out(t.b.Compose({p, q, p, q}, {}));
  CHECK(opt::PowExpand(t.f, t.ctx));
  opt::Dce(t.f, t.ctx);
  ir::Compact(t.f);
  int abs = 0, muls = 0;
  for (auto& in : t.f.insts) abs += in.op == ir::Op::Abs, muls += in.op == ir::Op::Mul;
  CHECK(abs == 1);   // pow(x, 3) on |x|; pow(saturate(x), 3) needs none
  CHECK(muls == 4);
  std::string err;
  CHECK(ir::Verify(t.f, err));
}

TEST_CASE("cse: constants by bits, min/max not commutative") {
  Fixture t;
  ir::ValueId x = t.In();
  ir::ValueId pz = t.b.Const({0, 0, 0, 0}, 4, {});
  ir::ValueId nz = t.b.Const({-0.f, -0.f, -0.f, -0.f}, 4, {});
  ir::ValueId a = t.b.Binary(ir::Op::Min, x, pz, 4, {});
  ir::ValueId b = t.b.Binary(ir::Op::Min, nz, x, 4, {});
  ir::ValueId c = t.b.Binary(ir::Op::Min, pz, x, 4, {});  // min(+0, x) differs from min(x, +0) for x = -0 or NaN
  t.Out(t.b.Ternary(ir::Op::Mad, a, b, c, 4, {}));
  CHECK_FALSE(opt::Cse(t.f, t.ctx));
}

TEST_CASE("cse and dce") {
  Fixture t;
  ir::ValueId x = t.In();
  ir::ValueId a = t.b.Binary(ir::Op::Add, x, x, 4, {});
  ir::ValueId b2 = t.b.Binary(ir::Op::Add, x, x, 4, {});
  t.b.Binary(ir::Op::Mul, x, x, 4, {});  // dead
  t.Out(t.b.Binary(ir::Op::Mul, a, b2, 4, {}));
  CHECK(opt::Cse(t.f, t.ctx));
  CHECK(opt::Dce(t.f, t.ctx));
  ir::Compact(t.f);
  CHECK(ir::Print(t.f) == "%0:4 = input TEXCOORD0\n%1:4 = add %0, %0\n%2:4 = mul %1, %1\noutput COLOR0, %2\n");
}

TEST_CASE("legalize: nrm where the profile lacks it (vs_1_1)") {
  Fixture t;
  const profiles::Profile& vs = *profiles::FindProfile("vs_1_1");
  opt::PassContext ctx{vs, vs.Version()};
  ir::ValueId v = t.b.Swizzle(t.In(), {0, 1, 2}, {});
  ir::ValueId n = t.b.Unary(ir::Op::Nrm, v, 3, {});
  t.Out(t.b.Swizzle(n, {0, 1, 2, 2}, {}));
  CHECK(opt::Legalize(t.f, ctx));
  opt::Dce(t.f, ctx);
  ir::Compact(t.f);
  std::string err;
  CHECK(ir::Verify(t.f, err));
  CHECK(ir::Print(t.f).find("nrm") == std::string::npos);
  CHECK(ir::Print(t.f).find("rsq") != std::string::npos);
}

TEST_CASE("the verifier rejects use before definition") {
  Fixture t;
  ir::Inst bad;
  bad.op = ir::Op::Neg;
  bad.width = 4;
  bad.args = {5};
  t.f.insts.push_back(bad);
  std::string err;
  CHECK_FALSE(ir::Verify(t.f, err));
}

TEST_CASE("store-elim: stores after a break, of the value just loaded, and loads of an only-zero flag") {
  Fixture t;
  t.f.vars.push_back({"flag", 1, 1, false, ir::ValueKind::Bool, {}});
  t.f.vars.push_back({"sum", 4, 1, false, ir::ValueKind::Float, {}});
  t.f.loops.push_back({});
  t.f.loops[0].trip = 4;
  auto marker = [&](ir::Op op, std::vector<ir::ValueId> args = {}, int param = 0) {
    ir::Inst m;
    m.op = op;
    m.width = 1;
    m.args = std::move(args);
    m.param = param;
    return t.b.Add(m);
  };
  auto store = [&](int var, ir::ValueId v) { return marker(ir::Op::Store, {v}, var); };
  auto load = [&](int var, int width) {
    ir::Inst l;
    l.op = ir::Op::Load;
    l.width = uint8_t(width);
    l.param = var;
    return t.b.Add(l);
  };
  ir::ValueId x = t.In();
  ir::ValueId zero = t.b.Const({0, 0, 0, 0}, 1, {});
  store(0, zero);                                 // flag = 0
  store(1, x);                                    // sum = x
  marker(ir::Op::Loop, {}, 0);
  ir::ValueId s = load(1, 4);
  store(1, s);                                    // sum = sum: removed
  ir::ValueId c = t.b.Binary(ir::Op::Slt, t.b.Swizzle(s, {3}, {}), zero, 1, {});
  marker(ir::Op::If, {c});
  marker(ir::Op::Break);
  store(0, t.b.Const({1, 1, 1, 1}, 1, {}));      // flag = 1 after the break: never runs
  marker(ir::Op::EndIf);
  store(1, t.b.Binary(ir::Op::Add, s, s, 4, {}));
  marker(ir::Op::BreakIf, {load(0, 1)});          // flag only ever 0: the load is the constant 0
  marker(ir::Op::EndLoop);
  t.Out(load(1, 4));
  std::string err;
  REQUIRE(ir::Verify(t.f, err));
  CHECK(opt::StoreElim(t.f, t.ctx));
  ir::Compact(t.f);
  REQUIRE(ir::Verify(t.f, err));
  CHECK(opt::ConstFold(t.f, t.ctx));  // breakif 0 goes
  ir::Compact(t.f);
  CHECK(opt::StoreElim(t.f, t.ctx));  // flag is never loaded now: its store goes
  opt::Dce(t.f, t.ctx);
  ir::Compact(t.f);
  REQUIRE(ir::Verify(t.f, err));
  std::string ir = ir::Print(t.f);
  INFO(ir);
  CHECK(ir.find("store flag") == std::string::npos);
  CHECK(ir.find("load flag") == std::string::npos);
  CHECK(ir.find("breakif") == std::string::npos);
  CHECK(ir.find("break\n") != std::string::npos);
  // sum: stored before the loop and after the if; the load inside and the one after the loop stay
  size_t stores = 0;
  for (size_t at = ir.find("store sum"); at != std::string::npos; at = ir.find("store sum", at + 1)) ++stores;
  CHECK(stores == 2);
}

TEST_CASE("select-fold: lrp of a 0/1 cmp weight becomes cmp (ps_2_0+), both weight orders; not at ps_1_4 or vs") {
  Fixture t;
  ir::ValueId x = t.In();
  ir::ValueId d = t.b.Swizzle(x, {0}, {});
  ir::ValueId a = t.b.Swizzle(x, {1, 1, 1, 1}, {});
  ir::ValueId bb = t.b.Swizzle(x, {2, 2, 2, 2}, {});
  ir::ValueId zero = t.b.Const({0, 0, 0, 0}, 1, {}), one = t.b.Const({1, 0, 0, 0}, 1, {});
  ir::ValueId w01 = t.b.Ternary(ir::Op::Cmp, d, zero, one, 1, {});  // d >= 0 ? 0 : 1
  ir::ValueId w10 = t.b.Ternary(ir::Op::Cmp, d, one, zero, 1, {});  // d >= 0 ? 1 : 0
  ir::ValueId l1 = t.b.Ternary(ir::Op::Lrp, w01, a, bb, 4, {});     // d >= 0 ? bb : a
  ir::ValueId l2 = t.b.Ternary(ir::Op::Lrp, w10, a, bb, 4, {});     // d >= 0 ? a : bb
  t.Out(t.b.Binary(ir::Op::Add, l1, l2, 4, {}));
  ir::Function before = t.f;
  CHECK(opt::SelectFold(t.f, t.ctx));
  opt::Dce(t.f, t.ctx);
  ir::Compact(t.f);
  std::string err;
  REQUIRE(ir::Verify(t.f, err));
  std::string ir = ir::Print(t.f);
  INFO(ir);
  CHECK(ir.find("lrp") == std::string::npos);
  CHECK(ir.find("const") == std::string::npos);  // the 0/1 weights died with their lrps
  CHECK(ir.find("= cmp %1, %3, %2") != std::string::npos);  // d >= 0 ? bb : a
  CHECK(ir.find("= cmp %1, %2, %3") != std::string::npos);  // d >= 0 ? a : bb
  for (const char* name : {"ps_1_4", "vs_2_0"}) {
    const profiles::Profile& p = *profiles::FindProfile(name);
    opt::PassContext ctx{p, p.Version()};
    ir::Function g = before;
    CHECK_FALSE(opt::SelectFold(g, ctx));
  }
}

TEST_CASE("index-fold: constant terms of a relative index move into the register offset") {
  Fixture t;
  ir::Uniform u;
  u.name = "Bones";
  u.regCount = 12;
  u.elements = 3;
  t.f.uniforms.push_back(u);
  ir::ValueId x = t.b.Swizzle(t.In(), {0}, {});
  auto indexed = [&](ir::ValueId idx) {
    ir::Inst in;
    in.op = ir::Op::UniformIndexed;
    in.width = 4;
    in.param = 0;
    in.args = {idx};
    return t.b.Add(in);
  };
  auto k = [&](float v) { return t.b.Const({v, v, v, v}, 1, {}); };
  ir::ValueId r1 = indexed(t.b.Binary(ir::Op::Add, x, k(2), 1, {}));                                   // x + 2
  ir::ValueId r2 = indexed(t.b.Binary(ir::Op::Mul, t.b.Binary(ir::Op::Add, x, k(1), 1, {}), k(4), 1, {}));  // (x + 1) * 4
  ir::ValueId r3 = indexed(t.b.Binary(ir::Op::Add, t.b.Binary(ir::Op::Add, x, k(3), 1, {}), k(-1), 1, {}));  // x + 3 - 1
  ir::ValueId r4 = indexed(t.b.Binary(ir::Op::Add, x, k(12), 1, {}));  // out of the uniform: stays
  t.Out(t.b.Binary(ir::Op::Add, t.b.Binary(ir::Op::Add, r1, r2, 4, {}), t.b.Binary(ir::Op::Add, r3, r4, 4, {}), 4, {}));
  CHECK(opt::IndexFold(t.f, t.ctx));
  opt::Cse(t.f, t.ctx);
  opt::Dce(t.f, t.ctx);
  ir::Compact(t.f);
  std::string err;
  REQUIRE(ir::Verify(t.f, err));
  std::vector<std::pair<int, ir::Op>> got;  // (offset, op of the index)
  for (const ir::Inst& in : t.f.insts)
    if (in.op == ir::Op::UniformIndexed) got.push_back({in.param2, t.f.insts[in.args[0]].op});
  INFO(ir::Print(t.f));
  REQUIRE(got.size() == 3);                        // x + 2 and x + 3 - 1 became the same read (CSE)
  CHECK(got[0] == std::pair{2, ir::Op::Swizzle});  // x, offset 2
  CHECK(got[1] == std::pair{4, ir::Op::Mul});      // x * 4, offset 4
  CHECK(got[2] == std::pair{0, ir::Op::Add});      // x + 12 kept: offset 12 is outside the 12 registers
}

TEST_CASE("mad-fusion: (x + x) + c is mad(x, 2, c), but not at ps_1_x (constants in [-1, 1])") {
  for (const char* name : {"ps_2_0", "ps_1_4"}) {
    Fixture t;
    const profiles::Profile& p = *profiles::FindProfile(name);
    opt::PassContext ctx{p, p.Version()};
    ir::ValueId x = t.In();
    ir::ValueId d = t.b.Binary(ir::Op::Add, x, x, 4, {});
    t.Out(t.b.Binary(ir::Op::Add, d, t.b.Const({-1, -1, -1, -1}, 4, {}), 4, {}));
    bool ps1 = std::string(name) == "ps_1_4";
    CHECK(opt::MadFusion(t.f, ctx) == !ps1);
    ir::Compact(t.f);
    std::string err;
    REQUIRE(ir::Verify(t.f, err));
    std::string ir = ir::Print(t.f);
    INFO(ir);
    CHECK((ir.find("mad %0, %") != std::string::npos) == !ps1);
  }
}

TEST_CASE("select-fold: a weight 1 - cmp(d, 1, 0) (a negated guard) is cmp(d, 0, 1)") {
  Fixture t;
  ir::ValueId x = t.In();
  ir::ValueId d = t.b.Swizzle(x, {0}, {});
  ir::ValueId a = t.b.Swizzle(x, {1, 1, 1, 1}, {});
  ir::ValueId bb = t.b.Swizzle(x, {2, 2, 2, 2}, {});
  ir::ValueId zero = t.b.Const({0, 0, 0, 0}, 1, {}), one = t.b.Const({1, 0, 0, 0}, 1, {});
  ir::ValueId s = t.b.Ternary(ir::Op::Cmp, d, one, zero, 1, {});                                   // d >= 0 ? 1 : 0
  ir::ValueId w = t.b.Binary(ir::Op::Add, one, t.b.Unary(ir::Op::Neg, s, 1, {}), 1, {});          // d >= 0 ? 0 : 1
  t.Out(t.b.Ternary(ir::Op::Lrp, w, a, bb, 4, {}));                                               // d >= 0 ? bb : a
  CHECK(opt::SelectFold(t.f, t.ctx));
  opt::Dce(t.f, t.ctx);
  ir::Compact(t.f);
  std::string err;
  REQUIRE(ir::Verify(t.f, err));
  std::string ir = ir::Print(t.f);
  INFO(ir);
  CHECK(ir.find("lrp") == std::string::npos);
  CHECK(ir.find("= cmp %1, %3, %2") != std::string::npos);
}
