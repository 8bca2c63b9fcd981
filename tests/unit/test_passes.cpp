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
