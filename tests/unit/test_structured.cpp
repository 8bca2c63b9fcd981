// The front end's structured IR (EntryRequest::keepFlowControl, ir.h "Structure"): shaders lowered with real
// If/Loop, checked by the verifier, run through the pass pipeline, and executed by a small reference interpreter
// of the IR written here (independent of codegen and the VM). Expected values worked out by hand.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <sstream>

#include "compiler/opt/pass.h"
#include "helpers.h"
#include "ir_interp.h"
#include "compiler/parse/parser.h"
#include "compiler/pp/preprocessor.h"
#include "compiler/sema/sema.h"

using namespace hlslc;

namespace {

using V4 = std::array<float, 4>;
using hlslc::interp::Interp;

struct Lowered {
  std::optional<ir::Function> f;
  std::string diags;
};

Lowered Lower(const std::string& src, bool keep = true, const char* profile = "ps_3_0", bool dynamicFlow = true) {
  SourceManager sm;
  DiagEngine diags(sm);
  Preprocessor pp(sm, diags, {});
  auto tokens = pp.Run("t.hlsl", src);
  ast::TranslationUnit unit = Parse(tokens, diags);
  const profiles::Profile& p = *profiles::FindProfile(profile);
  sema::EntryRequest req;
  req.name = "main";
  req.stage = p.stage;
  req.profile = p.name;
  req.shaderMajor = p.major;
  req.keepFlowControl = keep;
  req.dynamicFlow = dynamicFlow;
  Lowered out;
  if (!diags.HasErrors()) out.f = sema::LowerEntry(unit, req, diags);
  out.diags = diags.FormatAll(DiagFormat::Fxc, false);
  return out;
}

std::string Check(const ir::Function& f) {
  std::string e;
  return ir::Verify(f, e) ? std::string("ok") : e;
}

int Count(const ir::Function& f, ir::Op op) {
  int n = 0;
  for (const ir::Inst& in : f.insts) n += in.op == op && !in.dead;
  return n;
}

// lowers, verifies, runs the pipeline with flow control kept, verifies again
ir::Function Prepare(const std::string& src) {
  Lowered l = Lower(src);
  INFO(l.diags);
  REQUIRE(l.f);
  REQUIRE(Check(*l.f) == "ok");
  const profiles::Profile& p = *profiles::FindProfile("ps_3_0");
  opt::PassContext ctx{p, p.Version()};
  ctx.target.keepFlowControl = true;
  std::string error;
  INFO(ir::Print(*l.f));
  REQUIRE(opt::RunPipeline(*l.f, ctx, 3, nullptr, error));
  REQUIRE(Check(*l.f) == "ok");
  return std::move(*l.f);
}

}  // namespace

TEST_CASE("structured: a float4 if/else stays one branch with 4-wide values") {
  const char* src = R"(
float4 main(float2 uv : TEXCOORD0) : COLOR {
  float4 r;
  if (uv.x > 0.5) r = float4(1, 2, 3, 4); else r = float4(5, 6, 7, 8);
  return r;
})";
  ir::Function f = Prepare(src);
  CHECK(Count(f, ir::Op::If) == 1);
  CHECK(Count(f, ir::Op::Else) == 1);
  CHECK(Count(f, ir::Op::Lrp) == 0);
  for (const ir::Inst& in : f.insts)
    if (in.op == ir::Op::Store) CHECK(in.width == 4);
  for (float u : {0.25f, 0.75f}) {
    Interp it{f, {{u, 0, 0, 0}}, {}};
    it.Run();
    V4 want = u > 0.5f ? V4{1, 2, 3, 4} : V4{5, 6, 7, 8};
    CHECK(it.outputs[0] == want);
  }
}

TEST_CASE("structured: a loop over an int uniform is a counted loop with its index") {
  const char* src = R"(
int n;
float4 k[8];
float4 main() : COLOR {
  float4 s = 0;
  for (int i = 0; i < n; i++) s += k[i];
  return s;
})";
  ir::Function f = Prepare(src);
  REQUIRE(f.loops.size() == 1);
  CHECK(f.loops[0].tripUniform >= 0);
  CHECK(f.loops[0].usesIndex);
  CHECK(Count(f, ir::Op::LoopIndex) == 1);
  CHECK(Count(f, ir::Op::UniformIndexed) == 1);
  Interp it{f, {}, {}};
  it.uniforms["n"] = {{3, 0, 0, 0}};
  it.uniforms["k"] = {{1, 0, 0, 0}, {10, 0, 0, 0}, {100, 0, 0, 0}, {1000, 0, 0, 0}};
  it.Run();
  CHECK(it.outputs[0][0] == 111);
  it.uniforms["n"] = {{0, 0, 0, 0}};
  it.Run();
  CHECK(it.outputs[0][0] == 0);
}

TEST_CASE("structured: break and continue in a loop with a run-time condition") {
  const char* src = R"(
float4 c;
float4 main() : COLOR {
  float4 r = 0;
  float x = 0;
  while (x < c.x) {
    x += 1;
    if (x == c.y) continue;
    if (x > c.z) break;
    r.x += x;
  }
  r.y = x;
  return r;
})";
  ir::Function f = Prepare(src);
  CHECK(Count(f, ir::Op::Loop) == 1);
  CHECK(Count(f, ir::Op::If) >= 2);
  // c = (10, 2, 4): x = 1 (+1), 2 (skipped), 3 (+3), 4 (+4), 5 > 4 breaks -> r.x = 8, x = 5
  Interp it{f, {}, {}};
  it.uniforms["c"] = {{10, 2, 4, 0}};
  it.Run();
  CHECK(it.outputs[0][0] == 8);
  CHECK(it.outputs[0][1] == 5);
  // c = (3, 0, 100): 1 + 2 + 3, x = 3
  it.uniforms["c"] = {{3, 0, 100, 0}};
  it.Run();
  CHECK(it.outputs[0][0] == 6);
  CHECK(it.outputs[0][1] == 3);
}

TEST_CASE("structured: an early return inside a branch") {
  const char* src = R"(
float4 f(float u) {
  if (u < 0.5) return float4(1, 0, 0, 1);
  float4 r = float4(2, 0, 0, 1);
  r.y = u;
  return r;
}
float4 main(float2 uv : TEXCOORD0) : COLOR { return f(uv.x); })";
  ir::Function f = Prepare(src);
  CHECK(Count(f, ir::Op::If) >= 1);
  Interp a{f, {{0.25f, 0, 0, 0}}, {}};
  a.Run();
  CHECK(a.outputs[0] == V4{1, 0, 0, 1});
  Interp b{f, {{0.75f, 0, 0, 0}}, {}};
  b.Run();
  CHECK(b.outputs[0] == V4{2, 0.75f, 0, 1});
}

TEST_CASE("structured: constant loops are still unrolled, [loop] keeps them") {
  const char* unrolled = R"(
float4 main() : COLOR { float4 s = 0; for (int i = 0; i < 4; i++) s.x += i; return s; })";
  ir::Function f = Prepare(unrolled);
  CHECK(ir::IsStraightLine(f));
  const char* kept = R"(
float4 main() : COLOR { float4 s = 0; [loop] for (int i = 0; i < 4; i++) s.x += i; return s; })";
  ir::Function g = Prepare(kept);
  REQUIRE(g.loops.size() == 1);
  CHECK(g.loops[0].trip == 4);
  CHECK(g.loops[0].tripUniform < 0);
  Interp it{g, {}, {}};
  it.Run();
  CHECK(it.outputs[0][0] == 6);
}

TEST_CASE("structured: [flatten] and straight-line targets flatten; the flag off gives no markers") {
  const char* src = R"(
float4 main(float2 uv : TEXCOORD0) : COLOR {
  float4 r = 0;
  [flatten] if (uv.x > 0.5) r = 1;
  return r;
})";
  ir::Function f = Prepare(src);
  CHECK(ir::IsStraightLine(f));
  const char* loop = R"(
float4 c;
float4 main() : COLOR { float4 r = 0; for (int i = 0; i < 3; i++) { if (c.x > i) r += 1; } return r; })";
  Lowered l = Lower(loop, false, "ps_2_0");
  REQUIRE(l.f);
  // the front end leaves the flattened ifs as If [Flatten] markers; flatten and promote make it straight-line
  CHECK(!ir::IsStraightLine(*l.f));
  for (const ir::Inst& in : l.f->insts)
    if (in.op == ir::Op::If) CHECK(in.param == int(ir::FlowHint::Flatten));
  const profiles::Profile& p = *profiles::FindProfile("ps_2_0");
  opt::PassContext ctx{p, p.Version(), opt::TargetFor(p)};
  std::string error;
  REQUIRE(opt::RunPipeline(*l.f, ctx, 0, nullptr, error));
  CHECK(ir::IsStraightLine(*l.f));
}

TEST_CASE("flattened: a float4 if/else is one 4-wide cmp (select-fold), also at ps_3_0") {
  const char* src = R"(
float4 main(float2 uv : TEXCOORD0) : COLOR {
  float4 r;
  if (uv.x > 0.5) r = float4(uv, 1, 2); else r = float4(3, 5, uv.x, 4);
  return r;
})";
  for (const char* prof : {"ps_2_0", "ps_3_0"}) {
    auto c = test::CompileText(src, prof, "main");
    INFO(c.diags);
    REQUIRE(c.result.ok);
    const std::string& l = c.result.shaders[0].listing;
    INFO(l);
    size_t n = 0;
    for (size_t p = l.find("cmp r"); p != std::string::npos; p = l.find("cmp r", p + 1)) ++n;
    for (size_t p = l.find("cmp oC0"); p != std::string::npos; p = l.find("cmp oC0", p + 1)) ++n;
    CHECK(n == 1);                                  // the one select (the condition is folded into it)
    CHECK(l.find("lrp") == std::string::npos);
  }
}

TEST_CASE("half keeps _pp through dot, pow, step, lerp and the intrinsics' expansions") {
  const char* src = R"(
half4 main(half4 a : TEXCOORD0, half4 b : TEXCOORD1) : COLOR {
  half d = dot(a.xyz, b.xyz);
  half p = pow(a.w, b.w);
  half4 s = step(a, b);
  half4 l = lerp(a, b, 0.25);
  return s * d + p + l;
})";
  auto c = test::CompileText(src, "ps_2_0", "main");
  INFO(c.diags);
  REQUIRE(c.result.ok);
  const std::string& l = c.result.shaders[0].listing;
  INFO(l);
  CHECK(l.find("dp3_pp") != std::string::npos);
  // every instruction that computes something is partial precision
  std::istringstream in(l);
  std::string line;
  int computed = 0;
  while (std::getline(in, line)) {
    size_t p = line.find_first_not_of(' ');
    if (p == std::string::npos || line[p] == '/' || line.compare(p, 3, "ps_") == 0 || line.compare(p, 3, "def") == 0 ||
        line.compare(p, 3, "dcl") == 0 || line.find("oC0") != std::string::npos)
      continue;
    ++computed;
    CHECK(line.find("_pp") != std::string::npos);
  }
  CHECK(computed >= 4);
}

TEST_CASE("structured: nested ifs, a variable only the else writes, discard in a branch") {
  const char* src = R"(
float4 c;
float4 main() : COLOR {
  float a = 1, b = 2;
  if (c.x > 0) {
    if (c.y > 0) a = 10; else b = 20;
  } else {
    b = 30;
    if (c.z > 0) discard;
  }
  return float4(a, b, 0, 1);
})";
  ir::Function f = Prepare(src);
  CHECK(Count(f, ir::Op::If) == 3);
  CHECK(Count(f, ir::Op::Kill) == 1);
  auto run = [&](V4 cv) {
    Interp it{f, {}, {}};
    it.uniforms["c"] = {cv};
    it.Run();
    return it.outputs[0];
  };
  CHECK(run({1, 1, 0, 0}) == V4{10, 2, 0, 1});
  CHECK(run({1, -1, 0, 0}) == V4{1, 20, 0, 1});
  CHECK(run({-1, 0, -1, 0}) == V4{1, 30, 0, 1});
  CHECK(ir::Print(f).find("\n  ") != std::string::npos);  // the blocks are indented in the listing
}

TEST_CASE("structured: a return inside a loop of an inlined function") {
  const char* src = R"(
float4 c;
float first(float x) {
  for (int k = 0; k < 8; k++) { if (k * k > x) return k; }
  return -1;
}
float4 main() : COLOR { return float4(first(c.x), first(c.y), 0, 1); })";
  // the constant loop is unrolled by default; [loop] is not written, so check the flattened value and the
  // structured branches agree with the hand values
  ir::Function f = Prepare(src);
  Interp it{f, {}, {}};
  it.uniforms["c"] = {{8.5f, 100, 0, 0}};
  it.Run();
  CHECK(it.outputs[0] == V4{3, -1, 0, 1});
}

TEST_CASE("structured: a return inside a [loop] loop leaves the loop") {
  const char* src = R"(
float4 c;
float first(float x) {
  [loop] for (int k = 0; k < 8; k++) { if (k * k > x) return k; }
  return -1;
}
float4 main() : COLOR { return float4(first(c.x), first(c.y), 0, 1); })";
  ir::Function f = Prepare(src);
  CHECK(Count(f, ir::Op::Loop) == 2);
  CHECK(Count(f, ir::Op::LoopIndex) == 2);
  Interp it{f, {}, {}};
  it.uniforms["c"] = {{8.5f, 100, 0, 0}};
  it.Run();
  CHECK(it.outputs[0] == V4{3, -1, 0, 1});
  it.uniforms["c"] = {{-1, 0.5f, 0, 0}};
  it.Run();
  CHECK(it.outputs[0] == V4{0, 1, 0, 1});
}

TEST_CASE("structured: static flow control only (vs_2_0) keeps int-uniform loops and bool-uniform ifs") {
  const char* src = R"(
int n;
bool useB;
float4 k[8];
float4 b;
float4 main(float4 p : POSITION) : POSITION {
  float4 s = 0;
  for (int i = 0; i < n; i++) { s += k[i]; if (p.x > 0) s += 1; }
  if (useB) s += b;
  if (p.y > 0) s *= 2;
  return s;
})";
  Lowered l = Lower(src, true, "vs_2_0", false);
  INFO(l.diags);
  REQUIRE(l.f);
  REQUIRE(Check(*l.f) == "ok");
  CHECK(Count(*l.f, ir::Op::Loop) == 1);
  int kept = 0, flat = 0;
  for (const ir::Inst& in : l.f->insts)
    if (in.op == ir::Op::If) (in.param == int(ir::FlowHint::Flatten) ? flat : kept) += 1;
  CHECK(kept == 1);  // on the bool uniform; the computed conditions are If [Flatten] (opt::Flatten's)
  CHECK(flat == 2);
  CHECK(Count(*l.f, ir::Op::BreakIf) == 0);
  for (const ir::Inst& in : l.f->insts)
    if (in.op == ir::Op::If && in.param != int(ir::FlowHint::Flatten)) {
      ir::ValueId c = in.args[0];
      while (l.f->insts[c].op == ir::Op::Swizzle) c = l.f->insts[c].args[0];
      CHECK(l.f->insts[c].op == ir::Op::Uniform);
    }
}
