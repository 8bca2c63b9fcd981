#include <catch2/catch.hpp>

#include "compiler/parse/parser.h"
#include "compiler/pp/preprocessor.h"

using namespace hlslc;

static ast::TranslationUnit P(const std::string& src, int* errors = nullptr) {
  SourceManager sm;
  DiagEngine d(sm);
  Preprocessor pp(sm, d, {});
  auto toks = pp.Run("t.hlsl", src);
  auto unit = Parse(toks, d);
  if (errors) *errors = d.ErrorCount();
  return unit;
}

TEST_CASE("globals, structs, functions and techniques parse") {
  int errors = 0;
  auto u = P(R"(
    float4x4 m : WORLDVIEWPROJECTION < string UIName = "M"; >;
    struct O { float4 p : POSITION; float2 t : TEXCOORD0; };
    texture T;
    sampler S = sampler_state { Texture = <T>; MinFilter = Linear; };
    O VS(float4 p : POSITION) { O o = (O)0; o.p = mul(p, m); return o; }
    TECHNIQUE t0 { Pass p0 { VertexShader = compile vs_1_1 VS(); ZEnable = true; ZEnable = false; } }
  )", &errors);
  CHECK(errors == 0);
  REQUIRE(u.vars.size() == 3);
  CHECK(u.vars[0].semantic == "WORLDVIEWPROJECTION");
  CHECK(u.vars[0].annotations.size() == 1);
  CHECK(u.vars[2].samplerState);
  REQUIRE(u.techniques.size() == 1);
  REQUIRE(u.techniques[0].passes.size() == 1);
  // the last assignment to a state wins
  CHECK(u.techniques[0].passes[0].states.size() == 2);
  CHECK(u.techniques[0].passes[0].states[0].isCompile);
}

TEST_CASE("error recovery reports several errors") {
  int errors = 0;
  P("float a = ;\nfloat b = 1;\nfloat c = );\n", &errors);
  CHECK(errors == 2);
}

TEST_CASE("vector<> and matrix<> templates") {
  auto u = P("vector<float, 3> a; matrix<float, 3, 4> b;");
  REQUIRE(u.vars.size() == 2);
  CHECK(u.vars[0].typeName == "float3");
  CHECK(u.vars[1].typeName == "float3x4");
}
