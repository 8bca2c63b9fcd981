// opt::Unroll on hand-built structured IR and on the front end's loops (EntryRequest::unrollPass): the unrolled
// function is run in the reference interpreter (ir_interp.h) against the looped one, and both against values
// worked out by hand.
#include <catch2/catch.hpp>

#include "compiler/driver/driver.h"
#include "compiler/opt/pass.h"
#include "compiler/parse/parser.h"
#include "compiler/pp/preprocessor.h"
#include "compiler/sema/sema.h"
#include "ir_builder.h"
#include "ir_interp.h"

using namespace hlslc;
using interp::Interp;
using interp::V4;
using test::Append;

namespace {

int Count(const ir::Function& f, ir::Op op) {
  int n = 0;
  for (const ir::Inst& in : f.insts) n += in.op == op && !in.dead;
  return n;
}

std::string Check(const ir::Function& f) {
  std::string e;
  return ir::Verify(f, e) ? std::string("ok") : e;
}

ir::Function Base() {
  ir::Function f;
  f.stage = isa::ShaderType::Pixel;
  ir::Uniform k;
  k.name = "K";
  k.elements = 4;
  k.regCount = 4;
  f.uniforms.push_back(k);
  f.outputs.push_back({"COLOR", 0, 4, {}});
  ir::VarInfo acc;
  acc.name = "acc";
  acc.width = 1;
  f.vars.push_back(acc);
  return f;
}

ir::ValueId Const1(ir::Function& f, float v) {
  ir::ValueId c = Append(f, ir::Op::Const, 1);
  f.insts[c].f = {v, 0, 0, 0};
  return c;
}

void OutputScalar(ir::Function& f, ir::ValueId r) {
  ir::ValueId v = Append(f, ir::Op::Compose, 4, {r, r, r, r});
  Append(f, ir::Op::Output, 4, {v}, 0);
}

// acc = 0; loop (i = start + k * step, trip times) { acc += K[i].x * i; if (i >= 2) acc += 100; } output acc
ir::Function CountedLoop(ir::FlowHint hint, int trip, int start = 0, int step = 1) {
  ir::Function f = Base();
  ir::LoopInfo l;
  l.trip = trip;
  l.start = start;
  l.step = step;
  l.usesIndex = true;
  l.hint = hint;
  f.loops.push_back(l);
  Append(f, ir::Op::Store, 1, {Const1(f, 0)}, 0);
  Append(f, ir::Op::Loop, 1, {}, 0);
  ir::ValueId i = Append(f, ir::Op::LoopIndex, 1, {}, 0);
  ir::ValueId u = Append(f, ir::Op::UniformIndexed, 4, {i}, 0, 0);
  ir::ValueId ux = Append(f, ir::Op::Swizzle, 1, {u});
  ir::ValueId a = Append(f, ir::Op::Load, 1, {}, 0);
  ir::ValueId m = Append(f, ir::Op::Mul, 1, {ux, i});
  Append(f, ir::Op::Store, 1, {Append(f, ir::Op::Add, 1, {a, m})}, 0);
  ir::ValueId c = Append(f, ir::Op::Sge, 1, {i, Const1(f, 2)});
  Append(f, ir::Op::If, 1, {c}, int(ir::FlowHint::Flatten));
  ir::ValueId b = Append(f, ir::Op::Load, 1, {}, 0);
  Append(f, ir::Op::Store, 1, {Append(f, ir::Op::Add, 1, {b, Const1(f, 100)})}, 0);
  Append(f, ir::Op::EndIf, 1);
  Append(f, ir::Op::EndLoop, 1);
  OutputScalar(f, Append(f, ir::Op::Load, 1, {}, 0));
  return f;
}

struct Ctx {
  SourceManager sm;
  DiagEngine diags{sm};
  const profiles::Profile& p;
  opt::PassContext ctx;
  explicit Ctx(const char* profile, bool keep)
      : p(*profiles::FindProfile(profile)), ctx{p, p.Version()} {
    ctx.target.keepFlowControl = keep;
    ctx.diags = &diags;
  }
};

struct Listing {
  bool ok = false;
  std::string text, diags;
  bool unrolledByPass = false;  // the lowering held a Loop with hint Unroll
};

Listing CompileWith(const std::string& src, const char* profile, bool unrollPass) {
  SourceManager sm;
  DiagEngine diags(sm);
  driver::CompileOptions o;
  o.file = "t.hlsl";
  o.target = profile;
  o.unrollPass = unrollPass;
  o.traceIr = true;
  driver::CompileResult r = driver::Compile(src, o, sm, diags);
  Listing l;
  l.ok = r.ok && !r.shaders.empty();
  if (l.ok) l.text = r.shaders[0].listing;
  l.diags = diags.FormatAll(DiagFormat::Fxc, false);
  size_t low = r.irTrace.find("; IR after lowering");
  size_t next = r.irTrace.find("; IR after ", low + 1);
  l.unrolledByPass = low != std::string::npos && r.irTrace.substr(low, next - low).find(" unroll\n") != std::string::npos;
  return l;
}

float RunK(const ir::Function& f) {
  Interp it{f, {}, {}};
  it.uniforms["K"] = {{1, 0, 0, 0}, {10, 0, 0, 0}, {1000, 0, 0, 0}, {100000, 0, 0, 0}};
  it.Run();
  return it.outputs[0][0];
}

}  // namespace

TEST_CASE("unroll: a counted loop becomes its copies, the counter constants, the folds sema's unrolling makes") {
  ir::Function looped = CountedLoop(ir::FlowHint::Unroll, 4);
  REQUIRE(Check(looped) == "ok");
  // by hand: K[i].x * i = 0, 10, 2000, 300000; i >= 2 twice: + 200
  CHECK(RunK(looped) == 302210.f);
  ir::Function f = looped;
  Ctx c("ps_3_0", true);
  REQUIRE(opt::Unroll(f, c.ctx));
  REQUIRE(Check(f) == "ok");
  CHECK(Count(f, ir::Op::Loop) == 0);
  CHECK(Count(f, ir::Op::LoopIndex) == 0);
  CHECK(Count(f, ir::Op::If) == 0);              // i >= 2 folded in every copy: two taken, two dropped
  CHECK(Count(f, ir::Op::UniformIndexed) == 0);  // K[0..3] are registers
  CHECK(Count(f, ir::Op::Uniform) == 4);
  CHECK(Count(f, ir::Op::Store) == 0);  // forwarded: one run of code without markers
  CHECK(Count(f, ir::Op::Load) == 0);
  CHECK(f.loops.empty());
  CHECK(RunK(f) == 302210.f);
  CHECK_FALSE(opt::Unroll(f, c.ctx));  // nothing left
}

TEST_CASE("unroll: start and step, a trip of zero, and which loops are left") {
  // i = 1, 3: K[1] * 1 + K[3] * 3 + 100 (i = 3 >= 2)
  ir::Function f = CountedLoop(ir::FlowHint::Unroll, 2, 1, 2);
  float want = 10.f * 1 + 100000.f * 3 + 100;
  CHECK(RunK(f) == want);
  Ctx c("ps_3_0", true);
  REQUIRE(opt::Unroll(f, c.ctx));
  CHECK(Check(f) == "ok");
  CHECK(RunK(f) == want);

  ir::Function zero = CountedLoop(ir::FlowHint::Unroll, 0);
  REQUIRE(opt::Unroll(zero, c.ctx));
  CHECK(Check(zero) == "ok");
  CHECK(RunK(zero) == 0.f);

  // without the hint a loop stays where the target keeps flow control; without flow control every counted loop goes
  ir::Function kept = CountedLoop(ir::FlowHint::None, 4);
  CHECK_FALSE(opt::Unroll(kept, c.ctx));
  Ctx straight("ps_2_0", false);
  REQUIRE(opt::Unroll(kept, straight.ctx));
  CHECK(Count(kept, ir::Op::Loop) == 0);
  CHECK(RunK(kept) == 302210.f);
}

TEST_CASE("unroll: a loop kept inside an unrolled one gets a LoopInfo per copy") {
  // acc = 0; unroll i in 0..2 { loop j in 0..3 { acc += K[j].x * i } }  = (1 + 10 + 1000) * (0 + 1 + 2)
  ir::Function f = Base();
  ir::LoopInfo outer;
  outer.trip = 3;
  outer.usesIndex = true;
  outer.hint = ir::FlowHint::Unroll;
  ir::LoopInfo inner;
  inner.trip = 3;
  inner.usesIndex = true;
  f.loops = {outer, inner};
  Append(f, ir::Op::Store, 1, {Const1(f, 0)}, 0);
  Append(f, ir::Op::Loop, 1, {}, 0);
  ir::ValueId i = Append(f, ir::Op::LoopIndex, 1, {}, 0);
  Append(f, ir::Op::Loop, 1, {}, 1);
  ir::ValueId j = Append(f, ir::Op::LoopIndex, 1, {}, 1);
  ir::ValueId u = Append(f, ir::Op::Swizzle, 1, {Append(f, ir::Op::UniformIndexed, 4, {j}, 0, 0)});
  ir::ValueId a = Append(f, ir::Op::Load, 1, {}, 0);
  Append(f, ir::Op::Store, 1, {Append(f, ir::Op::Mad, 1, {u, i, a})}, 0);
  Append(f, ir::Op::EndLoop, 1);
  Append(f, ir::Op::EndLoop, 1);
  OutputScalar(f, Append(f, ir::Op::Load, 1, {}, 0));
  REQUIRE(Check(f) == "ok");
  CHECK(RunK(f) == 1011.f * 3);
  Ctx c("ps_3_0", true);
  REQUIRE(opt::Unroll(f, c.ctx));
  REQUIRE(Check(f) == "ok");
  CHECK(Count(f, ir::Op::Loop) == 3);
  CHECK(f.loops.size() == 3);
  CHECK(Count(f, ir::Op::UniformIndexed) == 3);  // the inner counter is still a run-time index
  CHECK(RunK(f) == 1011.f * 3);
}

TEST_CASE("unroll: a break on a constant ends the copies, one on a run-time value guards them; past 1024 iterations, X3511") {
  ir::Function f = Base();
  ir::LoopInfo l;
  l.trip = 4;
  l.usesIndex = true;
  l.hint = ir::FlowHint::Unroll;
  f.loops.push_back(l);
  Append(f, ir::Op::Store, 1, {Const1(f, 0)}, 0);
  Append(f, ir::Op::Loop, 1, {}, 0);
  ir::ValueId i = Append(f, ir::Op::LoopIndex, 1, {}, 0);
  Append(f, ir::Op::Store, 1, {i}, 0);
  Append(f, ir::Op::BreakIf, 1, {Append(f, ir::Op::Sge, 1, {i, Const1(f, 1)})});
  Append(f, ir::Op::EndLoop, 1);
  OutputScalar(f, Append(f, ir::Op::Load, 1, {}, 0));
  REQUIRE(Check(f) == "ok");
  Ctx c("ps_3_0", true);
  ir::Function g = f;
  REQUIRE(opt::Unroll(g, c.ctx));  // breakif i >= 1 is constant in every copy: the copies end after i = 1
  REQUIRE(Check(g) == "ok");
  CHECK(Count(g, ir::Op::Loop) == 0);
  CHECK(RunK(f) == 1.f);
  CHECK(RunK(g) == 1.f);
  // the same break on a run-time value: left as a loop
  f.inputs.push_back({"TEXCOORD", 0, 4, {}});
  ir::Inst input;
  input.op = ir::Op::Input;
  input.width = 4;
  f.insts.insert(f.insts.begin(), input);
  for (size_t k = 1; k < f.insts.size(); ++k)
    for (ir::ValueId& a : f.insts[k].args) ++a;
  for (ir::Inst& in : f.insts)
    if (in.op == ir::Op::BreakIf) {
      ir::ValueId x = Append(f, ir::Op::Swizzle, 1, {0});
      in.args = {x};
    }
  opt::Reorder(f);
  REQUIRE(Check(f) == "ok");
  // the same break on a run-time value (breakif x: x != 0, not a 0/1 value): an exit flag, the copies guarded;
  // acc is the last i stored: x = 0 never breaks (3), x = 0.5 or -2 breaks in the first copy (0)
  auto runX = [](const ir::Function& fn, float x) {
    Interp it{fn, {{x, 0, 0, 0}}, {}};
    it.Run();
    return it.outputs[0][0];
  };
  for (float x : {0.f, 0.5f, -2.f}) CHECK(runX(f, x) == (x == 0 ? 3.f : 0.f));
  REQUIRE(opt::Unroll(f, c.ctx));
  REQUIRE(Check(f) == "ok");
  CHECK(Count(f, ir::Op::Loop) == 0);
  for (float x : {0.f, 0.5f, -2.f}) CHECK(runX(f, x) == (x == 0 ? 3.f : 0.f));
  opt::Flatten(f, c.ctx);
  REQUIRE(Check(f) == "ok");
  for (float x : {0.f, 0.5f, -2.f}) CHECK(runX(f, x) == (x == 0 ? 3.f : 0.f));

  ir::Function big = CountedLoop(ir::FlowHint::Unroll, 1025);
  CHECK_FALSE(opt::Unroll(big, c.ctx));
  CHECK(c.diags.FormatAll(DiagFormat::Fxc, false).find("X3511") != std::string::npos);
  Ctx d("ps_3_0", true);
  ir::Function limit = CountedLoop(ir::FlowHint::Unroll, 1024);
  CHECK(opt::Unroll(limit, d.ctx));
  CHECK_FALSE(d.diags.HasErrors());
}

namespace {

// acc = 0; loop (i = 0..3) { acc += K[i].x; if (t < acc) break; }   (t = input 0 .x; the break as a BreakIf on
// t < acc, or, with `keptIf`, a Break inside an If [Branch] on t < i placed before the add)
ir::Function RuntimeBreakLoop(bool keptIf) {
  ir::Function f = Base();
  f.inputs.push_back({"TEXCOORD", 0, 4, {}});
  ir::LoopInfo l;
  l.trip = 4;
  l.usesIndex = true;
  l.hint = ir::FlowHint::Unroll;
  f.loops.push_back(l);
  ir::ValueId t = Append(f, ir::Op::Swizzle, 1, {Append(f, ir::Op::Input, 4)});
  Append(f, ir::Op::Store, 1, {Const1(f, 0)}, 0);
  Append(f, ir::Op::Loop, 1, {}, 0);
  ir::ValueId i = Append(f, ir::Op::LoopIndex, 1, {}, 0);
  if (keptIf) {
    Append(f, ir::Op::If, 1, {Append(f, ir::Op::Slt, 1, {t, i})}, int(ir::FlowHint::Branch));
    Append(f, ir::Op::Break, 1);
    Append(f, ir::Op::EndIf, 1);
  }
  ir::ValueId u = Append(f, ir::Op::Swizzle, 1, {Append(f, ir::Op::UniformIndexed, 4, {i}, 0, 0)});
  ir::ValueId a = Append(f, ir::Op::Add, 1, {Append(f, ir::Op::Load, 1, {}, 0), u});
  Append(f, ir::Op::Store, 1, {a}, 0);
  if (!keptIf) Append(f, ir::Op::BreakIf, 1, {Append(f, ir::Op::Slt, 1, {t, a})});
  Append(f, ir::Op::EndLoop, 1);
  OutputScalar(f, Append(f, ir::Op::Load, 1, {}, 0));
  return f;
}

float RunKT(const ir::Function& f, float t) {
  Interp it{f, {{t, 0, 0, 0}}, {}};
  it.uniforms["K"] = {{1, 0, 0, 0}, {10, 0, 0, 0}, {1000, 0, 0, 0}, {100000, 0, 0, 0}};
  it.Run();
  return it.outputs[0][0];
}

}  // namespace

TEST_CASE("unroll: a break on a run-time value is an exit flag, the rest of the copies under its guard") {
  for (bool keptIf : {false, true}) {
    INFO("break in a kept if: " << keptIf);
    ir::Function looped = RuntimeBreakLoop(keptIf);
    REQUIRE(Check(looped) == "ok");
    // by hand, acc after each iteration: 1, 11, 1011, 101011
    //   BreakIf t < acc: t = 0.5 breaks after the first add (1), t = 5 after the second (11), t = 2e5 never
    //   If (t < i) break before the add: t = 0.5 breaks at i = 1 (1), t = 1.5 at i = 2 (11), t = 5 never
    const std::vector<std::pair<float, float>> want =
        keptIf ? std::vector<std::pair<float, float>>{{0.5f, 1}, {1.5f, 11}, {5, 101011}}
               : std::vector<std::pair<float, float>>{{0.5f, 1}, {5, 11}, {2e5f, 101011}};
    for (auto [t, r] : want) CHECK(RunKT(looped, t) == r);
    for (bool keep : {true, false}) {
      INFO("keepFlowControl " << keep);
      ir::Function f = looped;
      Ctx c(keep ? "ps_3_0" : "ps_2_0", keep);
      REQUIRE(opt::Unroll(f, c.ctx));
      REQUIRE(Check(f) == "ok");
      CHECK(Count(f, ir::Op::Loop) == 0);
      CHECK(Count(f, ir::Op::Break) == 0);
      CHECK(Count(f, ir::Op::BreakIf) == 0);
      CHECK(f.loops.empty());
      CHECK_FALSE(c.diags.HasErrors());
      for (auto [t, r] : want) CHECK(RunKT(f, t) == r);
      // and flattened: straight-line where the target has no flow control
      opt::Flatten(f, c.ctx);
      REQUIRE(Check(f) == "ok");
      if (!keep) {
        opt::Promote(f, c.ctx);
        ir::Compact(f);
        REQUIRE(Check(f) == "ok");
        CHECK(ir::IsStraightLine(f));
      }
      for (auto [t, r] : want) CHECK(RunKT(f, t) == r);
    }
  }
}

TEST_CASE("unroll: a copy's Load of what an earlier copy stored is that value, so a break on it folds") {
  // acc = 0; loop (4) { acc += 1.5; breakif acc >= 4; }: 1.5, 3, 4.5 -> the third copy breaks, no guard
  ir::Function f = Base();
  ir::LoopInfo l;
  l.trip = 4;
  l.hint = ir::FlowHint::Unroll;
  f.loops.push_back(l);
  Append(f, ir::Op::Store, 1, {Const1(f, 0)}, 0);
  Append(f, ir::Op::Loop, 1, {}, 0);
  ir::ValueId a = Append(f, ir::Op::Add, 1, {Append(f, ir::Op::Load, 1, {}, 0), Const1(f, 1.5f)});
  Append(f, ir::Op::Store, 1, {a}, 0);
  Append(f, ir::Op::BreakIf, 1, {Append(f, ir::Op::Sge, 1, {a, Const1(f, 4)})});
  Append(f, ir::Op::EndLoop, 1);
  OutputScalar(f, Append(f, ir::Op::Load, 1, {}, 0));
  REQUIRE(Check(f) == "ok");
  CHECK(RunK(f) == 4.5f);
  Ctx c("ps_3_0", true);
  REQUIRE(opt::Unroll(f, c.ctx));
  REQUIRE(Check(f) == "ok");
  CHECK(Count(f, ir::Op::Loop) == 0);
  CHECK(Count(f, ir::Op::If) == 0);  // the break was constant in every copy
  CHECK(Count(f, ir::Op::BreakIf) == 0);
  CHECK(Count(f, ir::Op::Add) == 0);  // folded: 4.5 is a literal
  CHECK(RunK(f) == 4.5f);
}

TEST_CASE("unroll: nested loops whose copies pass the instruction limit are X3511 at the outer loop, quickly") {
  // loop i (1024) { loop j (1024) { acc += K[0].x * j } }: 1M copies of the inner body
  ir::Function f = Base();
  ir::LoopInfo outer;
  outer.trip = 1024;
  outer.usesIndex = true;
  outer.hint = ir::FlowHint::Unroll;
  outer.loc.line = 3;
  ir::LoopInfo inner = outer;
  inner.loc.line = 4;
  f.loops = {outer, inner};
  Append(f, ir::Op::Store, 1, {Const1(f, 0)}, 0);
  Append(f, ir::Op::Loop, 1, {}, 0);
  Append(f, ir::Op::Loop, 1, {}, 1);
  ir::ValueId j = Append(f, ir::Op::LoopIndex, 1, {}, 1);
  ir::ValueId u = Append(f, ir::Op::Swizzle, 1, {Append(f, ir::Op::Uniform, 4, {}, 0, 0)});
  ir::ValueId a = Append(f, ir::Op::Load, 1, {}, 0);
  Append(f, ir::Op::Store, 1, {Append(f, ir::Op::Mad, 1, {u, j, a})}, 0);
  Append(f, ir::Op::EndLoop, 1);
  Append(f, ir::Op::EndLoop, 1);
  OutputScalar(f, Append(f, ir::Op::Load, 1, {}, 0));
  REQUIRE(Check(f) == "ok");
  Ctx c("ps_3_0", true);
  opt::Unroll(f, c.ctx);
  REQUIRE(Check(f) == "ok");
  REQUIRE(c.diags.All().size() == 1);
  const Diagnostic& d = c.diags.All()[0];
  CHECK(d.code == 3511);
  CHECK(d.message.find("too large") != std::string::npos);
  CHECK(d.loc.line == 3);  // at the outer loop
  CHECK(f.insts.size() < 1000);                // the copies are gone
}

TEST_CASE("unroll: marked selects pick, constant indices name the element (also in const-fold)") {
  // a[4] (float) written at LoopIndex, read back with a select on the counter
  ir::Function f = Base();
  f.vars[0].elements = 4;
  ir::LoopInfo l;
  l.trip = 4;
  l.usesIndex = true;
  l.hint = ir::FlowHint::Unroll;
  f.loops.push_back(l);
  ir::ValueId big = Const1(f, 1e30f);
  ir::ValueId tiny = Const1(f, 1.f);
  Append(f, ir::Op::Loop, 1, {}, 0);
  ir::ValueId i = Append(f, ir::Op::LoopIndex, 1, {}, 0);
  ir::ValueId w = Append(f, ir::Op::Sge, 1, {i, Const1(f, 1.5f)});       // i >= 2
  ir::ValueId pick = Append(f, ir::Op::Lrp, 1, {w, big, tiny}, ir::kLrpPick);
  ir::ValueId v = Append(f, ir::Op::Add, 1, {pick, i});
  Append(f, ir::Op::Store, 1, {v, i}, 0);  // a[i] = (i >= 2 ? 1e30 : 1) + i
  Append(f, ir::Op::EndLoop, 1);
  ir::Inst ld;
  ld.op = ir::Op::Load;
  ld.width = 1;
  ld.param2 = 1;  // a[1]
  ir::ValueId a1 = ir::ValueId(f.insts.size());
  f.insts.push_back(ld);
  OutputScalar(f, a1);
  REQUIRE(Check(f) == "ok");
  Ctx c("vs_2_0", true);
  REQUIRE(opt::Unroll(f, c.ctx));
  REQUIRE(Check(f) == "ok");
  CHECK(Count(f, ir::Op::Lrp) == 0);  // the arithmetic lrp would give 1e30 * 0 + ... = not the exact pick
  for (const ir::Inst& in : f.insts)
    if (in.op == ir::Op::Store) CHECK(in.args.size() == 1);
  CHECK(RunK(f) == 2.f);  // a[1] = 1 + 1

  // const-fold: the same folds on IR whose weights and indices became constants later
  ir::Function g = Base();
  g.vars[0].elements = 2;
  ir::ValueId one = Const1(g, 1);
  ir::ValueId x = Append(g, ir::Op::Swizzle, 1, {Append(g, ir::Op::Uniform, 4, {}, 0, 1)});
  ir::ValueId y = Append(g, ir::Op::Swizzle, 1, {Append(g, ir::Op::UniformIndexed, 4, {one}, 0, 2)});  // K[3]
  ir::ValueId s = Append(g, ir::Op::Lrp, 1, {one, x, y}, ir::kLrpSelect);
  Append(g, ir::Op::Store, 1, {s, one}, 0);
  ir::ValueId back = Append(g, ir::Op::Load, 1, {}, 0, 1);
  OutputScalar(g, back);
  REQUIRE(Check(g) == "ok");
  REQUIRE(opt::ConstFold(g, c.ctx));
  ir::Compact(g);
  REQUIRE(Check(g) == "ok");
  CHECK(Count(g, ir::Op::Lrp) == 0);
  CHECK(Count(g, ir::Op::UniformIndexed) == 0);
  CHECK(RunK(g) == 10.f);  // the select picks K[1].x
}

TEST_CASE("unroll: the pass gives the listings the front end's unrolling gives") {
  struct Case {
    const char* src;
    std::vector<const char*> profiles;
  };
  const Case cases[] = {
      // a constant array walked by the counter, an if and a ?: on the counter
      {R"(float4 K[4];
float4 main(float2 uv : TEXCOORD0) : COLOR {
  float4 r = 0;
  for (int i = 0; i < 4; i++) {
    r += K[i] * uv.x;
    if (i == 2) r.y += 1;
    r.z += i < 2 ? uv.y : 3;
  }
  return r;
})",
       {"ps_2_0", "ps_3_0"}},
      // a local array written and read at the counter, a static const bound, a step of 2
      {R"(static const int N = 4;
float4 main(float2 uv : TEXCOORD0) : COLOR {
  float a[N];
  for (int i = 0; i < N; i++) a[i] = uv.x * i + uv.y;
  float s = 0;
  for (int j = 0; j < N; j += 2) s += a[N - 1 - j] * (j + 1);
  return float4(s, a[1], 0, 1);
})",
       {"ps_2_0", "ps_3_0"}},
      // breaks on the counters: the copies end there (j >= i: a triangle of the nested loop)
      {R"(float4 K[8];
float4 main(float2 uv : TEXCOORD0) : COLOR {
  float4 r = 0;
  for (int i = 0; i < 8; i++) {
    r.x += uv.x;
    if (i == 3) break;
    r += K[i];
    for (int j = 0; j < 4; j++) {
      if (j >= i) break;
      r.y += K[j].y * uv.y;
    }
  }
  return r;
})",
       {"ps_2_0", "ps_3_0"}},
      // nested loops over a uniform array in a vertex shader, [unroll(n)]
      {R"(float4 M[6];
float4 main(float4 p : POSITION) : POSITION {
  float4 r = 0;
  [unroll(3)] for (int i = 0; i < 3; i++)
    for (int j = 0; j < 2; j++) r += M[i * 2 + j] * p[j];
  return r;
})",
       {"vs_1_1", "vs_2_0", "vs_3_0"}},
      // continue, a break and a return under run-time conditions: exit flags, the copies under guards
      {R"(float4 K[4];
float4 main(float2 uv : TEXCOORD0) : COLOR {
  float4 r = 0;
  for (int i = 0; i < 4; i++) {
    r.z += 1;
    if (i > uv.x * 4 - 0.5) continue;
    r += K[i] * uv.y;
  }
  return r;
})",
       {"ps_2_0", "ps_3_0"}},
      {R"(float4 K[4];
float4 main(float2 uv : TEXCOORD0) : COLOR {
  float4 r = 0;
  for (int i = 0; i < 4; i++) {
    if (uv.x * 4 < i) break;
    r += K[i];
  }
  return r;
})",
       {"ps_2_0", "ps_3_0"}},
      {R"(float4 main(float2 uv : TEXCOORD0) : COLOR {
  float4 r = 0;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      if (j > uv.x * 4 - i - 0.5) break;
      r.x += 1;
    }
  return r;
})",
       {"ps_2_0", "ps_3_0"}},
      // ifs on values the loop carries: the pass forwards the copies' Stores to their Loads while copying, so a
      // break on a constant one ends the copies (s = 1.5, 3, 4.5: two copies), a run-time one guards them
      {R"(float4 K[4];
float4 main(float2 uv : TEXCOORD0) : COLOR {
  float4 r = 0;
  float s = 0;
  for (int i = 0; i < 4; i++) { s += 1.5; if (s > 4) break; r += K[i] * s; }
  return r;
})",
       {"ps_2_0", "ps_3_0"}},
      {R"(float4 K[4];
float4 main(float2 uv : TEXCOORD0) : COLOR {
  float4 r = 0;
  for (int i = 0; i < 4; i++) { if (r.x > uv.x) break; r += K[i]; }
  return r;
})",
       {"ps_2_0", "ps_3_0"}},
      {R"(float find(float x) {
  for (int i = 0; i < 4; i++)
    if (x < i * 0.25 + 0.1) return i;
  return 9;
}
float4 main(float2 uv : TEXCOORD0) : COLOR { return float4(find(uv.x), find(uv.y), 0, 1); })",
       {"ps_2_0", "ps_3_0"}},
  };
  for (const Case& c : cases)
    for (const char* profile : c.profiles) {
      INFO(profile << "\n" << c.src);
      Listing pass = CompileWith(c.src, profile, true);
      Listing sema = CompileWith(c.src, profile, false);
      INFO(pass.diags << sema.diags);
      REQUIRE(pass.ok);
      REQUIRE(sema.ok);
      CHECK(pass.unrolledByPass);
      CHECK_FALSE(sema.unrolledByPass);
      CHECK(pass.text == sema.text);
    }
}

TEST_CASE("unroll: continue and return on run-time values in a vertex shader: the front end's slot counts") {
  // the copies' merges come in another order than sema's unrolling emits them (and one slt gets its _sat): the
  // same instructions
  const char* src = R"(float4 M[4];
float t;
float4 main(float4 p : POSITION) : POSITION {
  float4 r = 0;
  for (int i = 0; i < 4; i++) {
    if (i > t) continue;
    r += M[i] * p.x;
    if (p.y > i) return r;
  }
  return r * 2;
})";
  auto slots = [](const std::string& l) {
    size_t at = l.find("approximately ");
    return at == std::string::npos ? -1 : std::stoi(l.substr(at + 14));
  };
  for (const char* profile : {"vs_1_1", "vs_2_0", "vs_3_0"}) {
    INFO(profile);
    Listing pass = CompileWith(src, profile, true);
    Listing sema = CompileWith(src, profile, false);
    REQUIRE(pass.ok);
    REQUIRE(sema.ok);
    CHECK(pass.unrolledByPass);
    CHECK(slots(pass.text) > 0);
    CHECK(slots(pass.text) == slots(sema.text));
  }
}

TEST_CASE("unroll: loops the pass cannot take stay sema's, with sema's diagnostics") {
  // an array of arrays, an index out of bounds in some iteration (X3504), too many iterations
  // an array of arrays read at a counter (a[k][0]): sema's select (the pass's form cost a mov more)
  const char* nested = R"(float4 K[6];
float4 main(float2 uv : TEXCOORD0) : COLOR {
  float a[3][2];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 2; j++) a[i][j] = K[i * 2 + j].x * uv.x + j;
  float4 r = 0;
  for (int k = 0; k < 3; k++) r += float4(a[k][0], a[k][1], a[2 - k][1], 1);
  return r;
})";
  Listing na = CompileWith(nested, "ps_2_0", true);
  Listing nb = CompileWith(nested, "ps_2_0", false);
  CHECK(na.ok);
  CHECK_FALSE(na.unrolledByPass);
  CHECK(na.text == nb.text);
  const char* oob = R"(float4 K[4];
float4 main() : COLOR {
  float4 r = 0;
  for (int i = 0; i < 5; i++) r += K[i];
  return r;
})";
  Listing a = CompileWith(oob, "ps_2_0", true);
  Listing b = CompileWith(oob, "ps_2_0", false);
  CHECK_FALSE(a.ok);
  CHECK(a.diags.find("X3504") != std::string::npos);
  CHECK(a.diags == b.diags);
  const char* many = R"(float4 K[4];
float4 main() : COLOR {
  float4 r = 0;
  [unroll(4)] for (int i = 0; i < 8; i++) r += K[i % 4];
  return r;
})";
  Listing m = CompileWith(many, "ps_2_0", true);
  Listing n = CompileWith(many, "ps_2_0", false);
  CHECK_FALSE(m.ok);
  CHECK(m.diags.find("X3511") != std::string::npos);
  CHECK(m.diags == n.diags);
}

TEST_CASE("swizzle-fold: adjacent compose parts of one value are one swizzle of it") {
  ir::Function f;
  f.inputs.push_back({"TEXCOORD", 0, 4, {}});
  f.outputs.push_back({"COLOR", 0, 4, {}});
  ir::ValueId in = Append(f, ir::Op::Input, 4);
  ir::ValueId x = Append(f, ir::Op::Swizzle, 1, {in});
  ir::ValueId y = Append(f, ir::Op::Swizzle, 1, {in});
  f.insts[y].swz = {1, 0, 0, 0};
  ir::ValueId m = Append(f, ir::Op::Mul, 2, {in, in});
  ir::ValueId c = Append(f, ir::Op::Compose, 4, {x, y, m});  // compose(in.x, in.y, m) -> compose(in.xy, m)
  Append(f, ir::Op::Output, 4, {c}, 0);
  f.insts[m].width = 2;
  ir::ValueId mx = Append(f, ir::Op::Swizzle, 2, {in});
  f.insts[m].args = {mx, mx};
  opt::Reorder(f);
  REQUIRE(Check(f) == "ok");
  const profiles::Profile& p = *profiles::FindProfile("ps_2_0");
  opt::PassContext ctx{p, p.Version()};
  REQUIRE(opt::SwizzleFold(f, ctx));
  opt::Dce(f, ctx);
  ir::Compact(f);
  REQUIRE(Check(f) == "ok");
  std::string text = ir::Print(f);
  CHECK(text.find("swizzle %0.xy\n") != std::string::npos);
  CHECK(Count(f, ir::Op::Compose) == 1);
  for (const ir::Inst& i : f.insts)
    if (i.op == ir::Op::Compose) CHECK(i.args.size() == 2);
}

TEST_CASE("swizzle-fold: a scalar repeated in a compose is one replicate swizzle (as the front end composes it)") {
  ir::Function f;
  f.inputs.push_back({"TEXCOORD", 0, 4, {}});
  f.outputs.push_back({"COLOR", 0, 4, {}});
  ir::ValueId in = Append(f, ir::Op::Input, 4);
  ir::ValueId x = Append(f, ir::Op::Swizzle, 1, {in});
  ir::ValueId y = Append(f, ir::Op::Swizzle, 1, {in});
  f.insts[y].swz = {1, 0, 0, 0};
  ir::ValueId s = Append(f, ir::Op::Add, 1, {x, y});
  ir::ValueId c = Append(f, ir::Op::Compose, 4, {x, s, s, y});
  Append(f, ir::Op::Output, 4, {c}, 0);
  REQUIRE(Check(f) == "ok");
  const profiles::Profile& p = *profiles::FindProfile("ps_2_0");
  opt::PassContext ctx{p, p.Version()};
  REQUIRE(opt::SwizzleFold(f, ctx));
  ir::Compact(f);
  REQUIRE(Check(f) == "ok");
  CHECK(ir::Print(f) ==
        "%0:4 = input TEXCOORD0\n%1:1 = swizzle %0.x\n%2:1 = swizzle %0.y\n%3:1 = add %1, %2\n"
        "%4:2 = swizzle %3.xx\n%5:4 = compose %1, %4, %2\noutput COLOR0, %5\n");
}

TEST_CASE("swizzle-fold: a compose of a compose is one compose of the parts") {
  ir::Function f;
  f.inputs.push_back({"TEXCOORD", 0, 4, {}});
  f.outputs.push_back({"COLOR", 0, 4, {}});
  ir::ValueId in = Append(f, ir::Op::Input, 4);
  ir::ValueId x = Append(f, ir::Op::Swizzle, 1, {in});
  ir::ValueId s = Append(f, ir::Op::Add, 1, {x, x});
  ir::ValueId m = Append(f, ir::Op::Mul, 1, {x, x});
  ir::ValueId zw = Append(f, ir::Op::Swizzle, 2, {in});
  f.insts[zw].swz = {2, 3, 0, 0};
  ir::ValueId inner = Append(f, ir::Op::Compose, 3, {m, zw});
  ir::ValueId c = Append(f, ir::Op::Compose, 4, {s, inner});
  Append(f, ir::Op::Output, 4, {c}, 0);
  REQUIRE(Check(f) == "ok");
  const profiles::Profile& p = *profiles::FindProfile("ps_2_0");
  opt::PassContext ctx{p, p.Version()};
  REQUIRE(opt::SwizzleFold(f, ctx));
  opt::Dce(f, ctx);
  ir::Compact(f);
  REQUIRE(Check(f) == "ok");
  CHECK(ir::Print(f) ==
        "%0:4 = input TEXCOORD0\n%1:1 = swizzle %0.x\n%2:1 = add %1, %1\n%3:1 = mul %1, %1\n%4:2 = swizzle %0.zw\n"
        "%5:4 = compose %2, %3, %4\noutput COLOR0, %5\n");
}

TEST_CASE("swizzle-fold: a swizzle of a compose taking part of a constant part is a compose with that part's components") {
  // compose(x, y, const(0, 5)).xyz -> compose(x, y, const(0, 5).x): the swizzle is gone, the constant part one wide
  ir::Function f;
  f.inputs.push_back({"TEXCOORD", 0, 4, {}});
  f.outputs.push_back({"COLOR", 0, 4, {}});
  ir::ValueId in = Append(f, ir::Op::Input, 4);
  ir::ValueId x = Append(f, ir::Op::Swizzle, 1, {in});
  ir::ValueId y = Append(f, ir::Op::Swizzle, 1, {in});
  f.insts[y].swz = {1, 0, 0, 0};
  ir::ValueId k = Append(f, ir::Op::Const, 2);
  f.insts[k].f = {0, 5, 0, 0};
  ir::ValueId c = Append(f, ir::Op::Compose, 4, {x, y, k});
  ir::ValueId s = Append(f, ir::Op::Swizzle, 3, {c});
  f.insts[s].swz = {0, 1, 2, 0};
  ir::ValueId w = Append(f, ir::Op::Swizzle, 1, {in});
  f.insts[w].swz = {3, 0, 0, 0};
  Append(f, ir::Op::Output, 4, {Append(f, ir::Op::Compose, 4, {s, w})}, 0);
  REQUIRE(Check(f) == "ok");
  ir::Function before = f;
  const profiles::Profile& p = *profiles::FindProfile("ps_2_0");
  opt::PassContext ctx{p, p.Version()};
  REQUIRE(opt::SwizzleFold(f, ctx));
  opt::Dce(f, ctx);
  ir::Compact(f);
  REQUIRE(Check(f) == "ok");
  for (const ir::Inst& i : f.insts)
    if (i.op == ir::Op::Swizzle) CHECK(f.insts[i.args[0]].op != ir::Op::Compose);
  // by hand: (u, v, 0, w) for the input (u, v, 7, w)
  for (const ir::Function* g : {&before, &f}) {
    Interp it{*g, {{0.25f, 0.5f, 7, 0.75f}}, {}};
    it.Run();
    CHECK(it.outputs[0] == V4{0.25f, 0.5f, 0, 0.75f});
  }
}
