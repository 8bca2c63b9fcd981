// Which ifs and loops stay D3D9 flow control (sema/flow_choice.cpp, docs/flow-control.md): the default compile,
// /Gfa and /Gfp, the attributes and their diagnostics, checked on the listing's instructions.
#include <catch2/catch.hpp>

#include <string>

#include "compiler/driver/driver.h"

using namespace hlslc;

namespace {

enum class Policy { Default, Avoid, Prefer };

struct Out {
  bool ok = false;
  std::string listing, diags;
};

Out Compile(const std::string& src, const std::string& target, Policy policy = Policy::Default) {
  SourceManager sm;
  DiagEngine diags(sm);
  driver::CompileOptions o;
  o.file = "t.hlsl";
  o.target = target;
  o.entry = "main";
  o.avoidFlowControl = policy == Policy::Avoid;
  o.preferFlowControl = policy == Policy::Prefer;
  driver::CompileResult r = driver::Compile(src, o, sm, diags);
  Out out;
  out.ok = r.ok;
  if (!r.shaders.empty()) out.listing = r.shaders[0].listing;
  out.diags = diags.FormatAll(DiagFormat::Fxc, false);
  return out;
}

bool Has(const std::string& listing, const std::string& instr) {
  return listing.find("\n    " + instr) != std::string::npos;
}

int Count(const std::string& listing, const std::string& instr) {
  int n = 0;
  for (size_t at = listing.find("\n    " + instr); at != std::string::npos; at = listing.find("\n    " + instr, at + 1))
    ++n;
  return n;
}

const char* kBoolIf = R"(
bool UseTint;
float4 Tint;
float4 main(float4 c : COLOR0) : COLOR {
  float4 r = c;
  if (UseTint) r *= Tint;
  return r;
})";

const char* kBoolIfVs = R"(
bool Animate;
float4 Wave;
float4 main(float4 p : POSITION) : POSITION {
  float4 r = p;
  if (Animate) r += Wave;
  return r;
})";

}  // namespace

TEST_CASE("flow choice: an if on a bool uniform is if b# by default in SM3, flattened with /Gfa") {
  Out d = Compile(kBoolIf, "ps_3_0");
  INFO(d.listing << d.diags);
  REQUIRE(d.ok);
  CHECK(Has(d.listing, "if b0"));
  Out a = Compile(kBoolIf, "ps_3_0", Policy::Avoid);
  INFO(a.listing);
  REQUIRE(a.ok);
  CHECK(!Has(a.listing, "if"));
  Out p = Compile(kBoolIf, "ps_3_0", Policy::Prefer);
  REQUIRE(p.ok);
  CHECK(Has(p.listing, "if b0"));
  Out v = Compile(kBoolIfVs, "vs_3_0");
  REQUIRE(v.ok);
  CHECK(Has(v.listing, "if b0"));
}

TEST_CASE("flow choice: vs_2_0 flattens an if on a bool uniform unless [branch], as fxc's BasicHLSL listing") {
  Out d = Compile(kBoolIfVs, "vs_2_0");
  INFO(d.listing << d.diags);
  REQUIRE(d.ok);
  CHECK(!Has(d.listing, "if"));
  std::string branch = kBoolIfVs;
  branch.replace(branch.find("if (Animate)"), 12, "[branch] if (Animate)");
  Out b = Compile(branch, "vs_2_0");
  INFO(b.listing << b.diags);
  REQUIRE(b.ok);
  CHECK(Has(b.listing, "if b0"));
  CHECK(b.diags.empty());
}

TEST_CASE("flow choice: a computed if is flattened by default, [branch] keeps it where the profile branches") {
  const char* src = R"(
float4 main(float2 uv : TEXCOORD0) : COLOR {
  float4 r = 0;
  if (uv.x > 0.5) r.x = uv.y;
  [branch] if (uv.y < 0.25) r.y = uv.x;
  return r;
})";
  Out d = Compile(src, "ps_3_0");
  INFO(d.listing << d.diags);
  REQUIRE(d.ok);
  CHECK(Count(d.listing, "if_") == 1);
  CHECK(Count(d.listing, "endif") == 1);
  Out p = Compile(src, "ps_3_0", Policy::Prefer);
  INFO(p.listing);
  CHECK(Count(p.listing, "if_") == 2);
  // ps_2_0 cannot branch: [branch] is flattened with the X3554 warning, at the attribute
  Out f = Compile(src, "ps_2_0");
  INFO(f.listing << f.diags);
  REQUIRE(f.ok);
  CHECK(!Has(f.listing, "if"));
  CHECK(f.diags.find("t.hlsl(5,3") != std::string::npos);
  CHECK(f.diags.find("warning X3554: unknown attribute branch, or attribute invalid for this statement") !=
        std::string::npos);
}

TEST_CASE("flow choice: only the loop that cannot be unrolled stays a loop; the shader's ifs are still chosen") {
  // an int-uniform trip count cannot be unrolled: rep i0; the computed if in the same shader stays flattened (the
  // driver's old retry compiled the whole shader as /Gfp, which made it an if_comp too)
  const char* src = R"(
int N;
float4 K;
float4 main(float2 uv : TEXCOORD0) : COLOR {
  float4 r = 0;
  for (int i = 0; i < N; i++) r += K;
  if (uv.x > 0.5) r.w = 1;
  for (int j = 0; j < 3; j++) r.z += uv.y;
  return r;
})";
  for (const char* profile : {"ps_3_0", "ps_2_a"}) {
    Out d = Compile(src, profile);
    INFO(profile << "\n" << d.listing << d.diags);
    REQUIRE(d.ok);
    CHECK(Count(d.listing, "rep i0") == 1);
    CHECK(!Has(d.listing, "if"));
    CHECK(d.diags.empty());
  }
  // no flow control: nothing can run it
  Out n = Compile(src, "ps_2_0");
  CHECK(!n.ok);
  CHECK(n.diags.find("error X3511") != std::string::npos);
}

TEST_CASE("flow choice: a loop kept in a function is kept in every inlined copy") {
  const char* src = R"(
int N;
float4 K;
float4 Sum(float4 k) { float4 s = 0; for (int i = 0; i < N; i++) s += k; return s; }
float4 main(float2 uv : TEXCOORD0) : COLOR { return Sum(K) + Sum(K * uv.x); })";
  Out d = Compile(src, "ps_3_0");
  INFO(d.listing << d.diags);
  REQUIRE(d.ok);
  CHECK(Count(d.listing, "rep i0") == 2);
}

TEST_CASE("flow choice: [loop] the profile cannot run is X3531; exclusive attributes are X3524") {
  const char* loop = R"(
float4 main(float4 c : COLOR0) : COLOR { float4 r = 0; [loop] for (int i = 0; i < 4; i++) r += c; return r; })";
  Out ps20 = Compile(loop, "ps_2_0");
  CHECK(!ps20.ok);
  CHECK(ps20.diags.find("t.hlsl(2,63") != std::string::npos);
  CHECK(ps20.diags.find("error X3531: can't unroll loops marked with loop attribute") != std::string::npos);
  Out ps30 = Compile(loop, "ps_3_0");
  INFO(ps30.listing << ps30.diags);
  REQUIRE(ps30.ok);
  CHECK(Has(ps30.listing, "rep i0"));
  Out both = Compile(R"(
float4 main(float4 c : COLOR0) : COLOR { float4 r = 0; [loop] [unroll] for (int i = 0; i < 4; i++) r += c; return r; })",
                     "ps_3_0");
  CHECK(!both.ok);
  CHECK(both.diags.find("error X3524: can't use loop and unroll attributes together") != std::string::npos);
  Out ifs = Compile(R"(
float4 main(float4 c : COLOR0) : COLOR { float4 r = c; [branch][flatten] if (c.x > 0) r = 1; return r; })", "ps_3_0");
  CHECK(!ifs.ok);
  CHECK(ifs.diags.find("error X3524: can't use branch and flatten attributes together") != std::string::npos);
}
