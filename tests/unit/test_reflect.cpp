// Reflection: the CTAB reader against the writer (compile, then read back), against hand-built tables (struct
// members, default values, malformed offsets), and the library's view of an effect's annotations and defaults.
#include <catch2/catch.hpp>
#include <climits>
#include <cstring>
#include <map>

#include "compiler/reflect/reflect.h"
#include "helpers.h"
#include "vm/isa/ctab.h"

using namespace hlslc;

namespace {

isa::Program DecodeOk(const std::vector<uint32_t>& tokens) {
  isa::DecodeError e;
  auto p = isa::Decode(tokens, e);
  INFO(e.message);
  REQUIRE(p);
  return *p;
}

// A little-endian table builder for hand-made constant tables.
struct Blob {
  std::vector<uint8_t> b;
  size_t Reserve(size_t n) {
    size_t at = b.size();
    b.resize(at + n, 0);
    return at;
  }
  void U16(size_t at, uint16_t v) { std::memcpy(&b[at], &v, 2); }
  void U32(size_t at, uint32_t v) { std::memcpy(&b[at], &v, 4); }
  uint32_t Str(const std::string& s) {
    size_t at = b.size();
    b.insert(b.end(), s.begin(), s.end());
    b.push_back(0);
    while (b.size() % 4) b.push_back(0);
    return uint32_t(at);
  }
  isa::Program Program() const {
    isa::Program p;
    p.version = {isa::ShaderType::Vertex, 2, 0};
    std::vector<uint32_t> words(1 + (b.size() + 3) / 4, 0);
    words[0] = 0x42415443u;
    std::memcpy(words.data() + 1, b.data(), b.size());
    p.comments.push_back(words);
    return p;
  }
};

}  // namespace

TEST_CASE("the CTAB reader reads back what the writer wrote") {
  const char* src =
      "float4x4 ViewProj;\n"
      "row_major float4x3 Palette[2] : register(c10);\n"
      "float3 Light;\n"
      "bool Fog;\n"
      "float4 main(float4 p : POSITION) : POSITION {\n"
      "  float3 q = mul(p, Palette[1]) + Light;\n"
      "  float4 o = mul(float4(q, 1), ViewProj);\n"
      "  return Fog ? o * 2 : o;\n"
      "}\n";
  auto c = test::CompileText(src, "vs_2_0", "main");
  INFO(c.diags);
  REQUIRE(c.result.ok);
  isa::Program p = DecodeOk(c.result.shaders[0].tokens);
  std::string error;
  auto t = isa::ReadConstantTable(p, error);
  INFO(error);
  REQUIRE(t);
  CHECK(t->target == "vs_2_0");
  CHECK(t->version == 0xFFFE0200u);
  CHECK(t->creator.rfind("hlslc", 0) == 0);
  std::map<std::string, isa::ConstantInfo> byName;
  for (const auto& k : t->constants) byName[k.name] = k;
  REQUIRE(byName.size() == 4);
  // Sorted by name, as the writer (and fxc) order them.
  CHECK(t->constants[0].name == "Fog");
  CHECK(t->constants[3].name == "ViewProj");
  const auto& vp = byName["ViewProj"];
  CHECK(vp.registerSet == 2);
  CHECK(vp.registerCount == 4);  // four columns
  CHECK(vp.cls == 3);            // D3DXPC_MATRIX_COLUMNS
  CHECK(vp.type == 3);           // D3DXPT_FLOAT
  CHECK((vp.rows == 4 && vp.columns == 4 && vp.elements == 1));
  const auto& pal = byName["Palette"];
  CHECK(pal.registerIndex == 10);
  CHECK(pal.cls == 2);  // D3DXPC_MATRIX_ROWS
  CHECK((pal.rows == 4 && pal.columns == 3 && pal.elements == 2));
  CHECK(pal.registerCount == 8);  // two elements of four rows
  const auto& fog = byName["Fog"];
  CHECK(fog.registerSet == 2);  // D3DXRS_FLOAT4: a bool read as a value lives in c# (as fxc places it), not in b#
  CHECK(fog.type == 1);
  CHECK(fog.cls == 0);
  CHECK((byName["Light"].cls == 1 && byName["Light"].columns == 3 && byName["Light"].registerCount == 1));
  // Every register range is disjoint within its set.
  for (const auto& a : t->constants)
    for (const auto& b : t->constants)
      if (&a != &b && a.registerSet == b.registerSet)
        CHECK((a.registerIndex + a.registerCount <= b.registerIndex || b.registerIndex + b.registerCount <= a.registerIndex));
  // The old interface gives the same constants.
  auto plain = isa::ReadConstantTable(p);
  REQUIRE(plain);
  CHECK(plain->size() == 4);
}

TEST_CASE("the CTAB reader reads back samplers and arrays") {
  const char* src =
      "sampler2D Base : register(s2);\n"
      "samplerCUBE Env;\n"
      "float4 Weights[3];\n"
      "float4 main(float2 uv : TEXCOORD0, float3 n : TEXCOORD1) : COLOR {\n"
      "  return tex2D(Base, uv) * Weights[0] + texCUBE(Env, n) * Weights[2];\n"
      "}\n";
  auto c = test::CompileText(src, "ps_2_0", "main");
  INFO(c.diags);
  REQUIRE(c.result.ok);
  std::string error;
  auto t = isa::ReadConstantTable(DecodeOk(c.result.shaders[0].tokens), error);
  REQUIRE(t);
  REQUIRE(t->constants.size() == 3);
  const auto& base = t->constants[0];
  CHECK(base.name == "Base");
  CHECK((base.registerSet == 3 && base.registerIndex == 2 && base.registerCount == 1));
  CHECK(base.type == 12);  // D3DXPT_SAMPLER2D
  CHECK(base.cls == 4);    // D3DXPC_OBJECT
  const auto& env = t->constants[1];
  CHECK((env.name == "Env" && env.registerSet == 3 && env.type == 14));  // D3DXPT_SAMPLERCUBE
  CHECK(env.registerIndex != 2);
  const auto& w = t->constants[2];
  CHECK((w.name == "Weights" && w.registerSet == 2 && w.elements == 3 && w.columns == 4));
  CHECK(w.registerCount == 3);
}

TEST_CASE("the CTAB reader reads struct members and default values") {
  Blob b;
  size_t header = b.Reserve(28);
  size_t info = b.Reserve(20);
  size_t type = b.Reserve(16), memberInfo = b.Reserve(16), posType = b.Reserve(16), rangeType = b.Reserve(16);
  size_t def = b.Reserve(8 * 4);
  b.U32(header, 28);
  b.U32(header + 8, 0xFFFE0200u);
  b.U32(header + 12, 1);
  b.U32(header + 16, uint32_t(info));
  b.U32(info + 4, 2 | (5u << 16));  // FLOAT4, register 5
  b.U16(info + 8, 2);               // two registers
  b.U32(info + 12, uint32_t(type));
  b.U32(info + 16, uint32_t(def));
  b.U16(type, 5);       // STRUCT
  b.U16(type + 2, 0);   // VOID
  b.U16(type + 4, 1);
  b.U16(type + 6, 4);
  b.U16(type + 8, 1);
  b.U16(type + 10, 2);  // two members
  b.U32(type + 12, uint32_t(memberInfo));
  b.U32(memberInfo + 4, uint32_t(posType));
  b.U32(memberInfo + 12, uint32_t(rangeType));
  b.U16(posType, 1);    // VECTOR float3
  b.U16(posType + 2, 3);
  b.U16(posType + 4, 1);
  b.U16(posType + 6, 3);
  b.U16(posType + 8, 1);
  b.U16(rangeType, 0);  // SCALAR float
  b.U16(rangeType + 2, 3);
  b.U16(rangeType + 4, 1);
  b.U16(rangeType + 6, 1);
  b.U16(rangeType + 8, 1);
  const float values[8] = {1, 2, 3, 0, 10, 0, 0, 0};
  std::memcpy(&b.b[def], values, sizeof values);
  b.U32(info, b.Str("Light"));
  b.U32(memberInfo, b.Str("Position"));
  b.U32(memberInfo + 8, b.Str("Range"));
  b.U32(header + 24, b.Str("vs_2_0"));
  b.U32(header + 4, b.Str("test"));

  std::string error;
  auto t = isa::ReadConstantTable(b.Program(), error);
  INFO(error);
  REQUIRE(t);
  CHECK(t->creator == "test");
  CHECK(t->target == "vs_2_0");
  REQUIRE(t->constants.size() == 1);
  const auto& k = t->constants[0];
  CHECK(k.name == "Light");
  CHECK((k.registerSet == 2 && k.registerIndex == 5 && k.registerCount == 2));
  CHECK(k.cls == 5);
  REQUIRE(k.members.size() == 2);
  CHECK(k.members[0].name == "Position");
  CHECK((k.members[0].cls == 1 && k.members[0].columns == 3));
  CHECK(k.members[1].name == "Range");
  CHECK(k.members[1].cls == 0);
  CHECK(k.defaultValue == std::vector<float>(values, values + 8));

  SECTION("reflected: the JSON names of class, type and register set") {
    reflect::Shader s = reflect::DescribeProgram(b.Program(), t);
    REQUIRE(s.constants.size() == 1);
    nlohmann::ordered_json j = reflect::ToJson(s.constants[0].type);
    CHECK(j["class"] == "struct");
    CHECK(j["members"][0]["type"]["class"] == "vector");
    CHECK(j["members"][1]["name"] == "Range");
    CHECK(s.constants[0].reg.Name() == "c5");
  }
  SECTION("a member type that points back at itself stops at the depth limit") {
    b.U32(memberInfo + 4, uint32_t(type));
    auto bad = isa::ReadConstantTable(b.Program(), error);
    CHECK(!bad);
    CHECK(error.find("nest deeper") != std::string::npos);
  }
  SECTION("a name without its terminating NUL inside the table") {
    Blob c = b;
    c.b.resize(c.b.size() + 4, 'x');
    c.U32(info, uint32_t(c.b.size() - 4));
    auto bad = isa::ReadConstantTable(c.Program(), error);
    CHECK(!bad);
    CHECK(error.find("does not end inside the table") != std::string::npos);
  }
  SECTION("a default value past the end") {
    b.U32(info + 16, uint32_t(b.b.size() - 4));
    auto bad = isa::ReadConstantTable(b.Program(), error);
    CHECK(!bad);
    CHECK(error.find("default value of 'Light'") != std::string::npos);
  }
  SECTION("a constant count past the end") {
    b.U32(header + 12, 0x10000000u);
    auto bad = isa::ReadConstantTable(b.Program(), error);
    CHECK(!bad);
    CHECK(error.find("do not fit") != std::string::npos);
  }
}

TEST_CASE("no constant table is not an error") {
  isa::Program p;
  p.version = {isa::ShaderType::Pixel, 2, 0};
  std::string error = "stale";
  CHECK(!isa::ReadConstantTable(p, error));
  CHECK(error.empty());
}

TEST_CASE("reflection of an effect: typed annotations, defaults, techniques and shaders") {
  const char* src =
      "float Gloss < string UIName = \"Gloss\"; string UIWidget = \"slider\"; float UIMin = 0; float UIMax = 2.5; > = 0.5;\n"
      "float3 Tint < bool UIVisible = true; float3 UIDefault = {1, 0.5, 0}; > = float3(1, -2, 3);\n"
      "bool Enabled = true;\n"
      "static float Hidden = 1;\n"
      "float4 PS() : COLOR { return Gloss * float4(Tint, 1); }\n"
      "technique T < int Order = 3; > { pass P < string Note = \"one\"; > { ZEnable = false; PixelShader = compile ps_2_0 PS(); } }\n";
  SourceManager sm;
  DiagEngine diags(sm);
  reflect::Options o;
  o.compile.file = "t.fx";
  auto r = reflect::FromSource(src, o, sm, diags);
  INFO(diags.FormatAll(DiagFormat::Fxc, false));
  REQUIRE(r);
  CHECK(r->kind == "effect");
  REQUIRE(r->parameters.size() == 3);  // the static one is not a parameter
  const reflect::Parameter& g = r->parameters[0];
  CHECK(g.name == "Gloss");
  REQUIRE(g.annotations.size() == 4);
  CHECK((g.annotations[1].value.kind == reflect::Value::Kind::String && g.annotations[1].value.text == "slider"));
  CHECK((g.annotations[3].value.kind == reflect::Value::Kind::Number && g.annotations[3].value.number == 2.5));
  REQUIRE(g.defaultValue);
  CHECK(g.defaultValue->number == 0.5);
  const reflect::Parameter& t = r->parameters[1];
  CHECK(t.annotations[0].value.kind == reflect::Value::Kind::Bool);
  CHECK((t.annotations[1].value.kind == reflect::Value::Kind::Vector &&
         t.annotations[1].value.vector == std::vector<double>{1, 0.5, 0}));
  CHECK(t.defaultValue->vector == std::vector<double>{1, -2, 3});
  CHECK((r->parameters[2].defaultValue->kind == reflect::Value::Kind::Bool && r->parameters[2].defaultValue->boolean));
  REQUIRE(r->techniques.size() == 1);
  const reflect::Pass& p = r->techniques[0].passes[0];
  CHECK(r->techniques[0].annotations[0].value.number == 3);
  CHECK(p.annotations[0].value.text == "one");
  REQUIRE(p.states.size() == 2);
  CHECK((p.states[0].name == "ZEnable" && p.states[0].value == "false"));
  CHECK(p.states[1].value == "compile ps_2_0 PS()");
  REQUIRE(p.shaders.size() == 1);
  CHECK(p.states[1].shader == 0);
  // Gloss and Tint both live in float4 registers; their bindings agree across the (one) shader.
  REQUIRE(g.reg);
  CHECK(g.reg->set == "float4");
  nlohmann::ordered_json j = reflect::ToJson(*r);
  CHECK(j["schema"] == "hlslc-reflect/1");
  CHECK(j["parameters"][0]["annotations"][3]["value"]["kind"] == "number");
  CHECK(j["techniques"][0]["passes"][0]["shaders"][0]["profile"] == "ps_2_0");
}

TEST_CASE("reflection reports compile errors as diagnostics") {
  SourceManager sm;
  DiagEngine diags(sm);
  reflect::Options o;
  o.compile.file = "t.hlsl";
  o.target = "ps_2_0";
  auto r = reflect::FromSource("float4 main() : COLOR { return missing; }\n", o, sm, diags);
  CHECK(!r);
  CHECK(diags.FormatAll(DiagFormat::Fxc, false).find("error X3004") != std::string::npos);
}

TEST_CASE("a constant table whose types fan out is bounded") {
  // One constant of a struct type with 1000 members, each of a struct type with 1000 float members: a million
  // type descriptions from a 16 KB table.
  Blob b;
  size_t header = b.Reserve(28), info = b.Reserve(20), outer = b.Reserve(16), inner = b.Reserve(16);
  size_t scalar = b.Reserve(16), outerMembers = b.Reserve(8 * 1000), innerMembers = b.Reserve(8 * 1000);
  uint32_t name = b.Str("m");
  b.U32(header, 28);
  b.U32(header + 12, 1);
  b.U32(header + 16, uint32_t(info));
  b.U32(info, name);
  b.U32(info + 12, uint32_t(outer));
  for (size_t t : {outer, inner}) {
    b.U16(t, 5);
    b.U16(t + 10, 1000);
  }
  b.U32(outer + 12, uint32_t(outerMembers));
  b.U32(inner + 12, uint32_t(innerMembers));
  b.U16(scalar + 2, 3);
  for (size_t m = 0; m < 1000; ++m) {
    b.U32(outerMembers + 8 * m, name);
    b.U32(outerMembers + 8 * m + 4, uint32_t(inner));
    b.U32(innerMembers + 8 * m, name);
    b.U32(innerMembers + 8 * m + 4, uint32_t(scalar));
  }
  std::string error;
  CHECK(!isa::ReadConstantTable(b.Program(), error));
  CHECK(error.find("more than 65536 type descriptions") != std::string::npos);
}

TEST_CASE("a struct that contains itself is described up to a bound, with a note") {
  SourceManager sm;
  DiagEngine diags(sm);
  reflect::Options o;
  o.compile.file = "t.fxh";
  auto r = reflect::FromSource("struct A { float x; A a, b; };\nA g;\nfloat4 after = 1;\n", o, sm, diags);
  INFO(diags.FormatAll(DiagFormat::Fxc, false));
  REQUIRE(r);
  CHECK(r->kind == "source");
  REQUIRE(r->parameters.size() == 2);
  CHECK(r->parameters[0].type.cls == "struct");
  REQUIRE(r->parameters[0].type.members.size() == 3);
  CHECK(r->parameters[0].type.members[1].type.cls == "struct");
  CHECK(r->parameters[0].type.members[1].type.members.empty());
  CHECK(r->parameters[1].name == "after");
  bool noted = false;
  for (const std::string& n : r->notes) noted = noted || n.find("contains itself") != std::string::npos;
  CHECK(noted);
}

TEST_CASE("structs of structs that fan out are described up to a bound, with a note") {
  // Each level has four members of the level below: 4^12 members in all from a dozen lines of source.
  std::string src = "struct S0 { float4 a, b, c, d; };\n";
  for (int i = 1; i <= 12; ++i)
    src += "struct S" + std::to_string(i) + " { S" + std::to_string(i - 1) + " a, b, c, d; };\n";
  src += "S12 big;\n";
  SourceManager sm;
  DiagEngine diags(sm);
  reflect::Options o;
  o.compile.file = "t.fxh";
  auto r = reflect::FromSource(src, o, sm, diags);
  REQUIRE(r);
  bool noted = false;
  for (const std::string& n : r->notes) noted = noted || n.find("struct members beyond the first 65536") != std::string::npos;
  CHECK(noted);
}

TEST_CASE("huge arrays and register numbers in a parameters-only source do not overflow") {
  SourceManager sm;
  DiagEngine diags(sm);
  reflect::Options o;
  o.compile.file = "t.fxh";
  auto r = reflect::FromSource(
      "struct S { float4 a[2000000000]; float4 b[2000000000]; };\nS s;\nfloat4 c : register(c99999999999999999999);\n", o, sm,
      diags);
  INFO(diags.FormatAll(DiagFormat::Fxc, false));
  REQUIRE(r);
  REQUIRE(r->parameters.size() == 2);
  CHECK(r->parameters[0].type.members[0].type.elements == 2000000000);
  CHECK(r->parameters[0].type.columns == INT_MAX);  // saturated
  REQUIRE(r->parameters[1].reg);
  CHECK(r->parameters[1].reg->index == 65535);
}

TEST_CASE("mutated bytecode is reflected or rejected, never read out of bounds") {
  auto c = test::CompileText("float4x4 M; float4 T[3]; sampler2D S;\n"
                             "float4 main(float2 uv : TEXCOORD0) : COLOR { return mul(T[1], M) + tex2D(S, uv) * T[2]; }\n",
                             "ps_2_0", "main");
  INFO(c.diags);
  REQUIRE(c.result.ok);
  const std::vector<uint32_t> base = c.result.shaders[0].tokens;
  size_t ctabWords = (base[1] >> 16) & 0x7FFF;
  REQUIRE(ctabWords > 8);
  uint32_t state = 12345;
  auto next = [&] { return state = state * 1103515245u + 12345u; };
  int reflected = 0, rejected = 0;
  for (int round = 0; round < 3000; ++round) {
    std::vector<uint32_t> t = base;
    int edits = 1 + int(next() >> 16) % 4;
    for (int e = 0; e < edits; ++e) {
      // Mostly inside the constant table (offsets, counts, strings), sometimes anywhere.
      size_t at = (next() >> 8) % 4 ? 2 + (next() >> 8) % ctabWords : (next() >> 8) % t.size();
      uint32_t v = next();
      switch ((next() >> 12) % 4) {
        case 0: t[at] = v; break;
        case 1: t[at] ^= 1u << (v % 32); break;
        case 2: t[at] = (t[at] & 0xFFFF0000u) | (v & 0xFFFF); break;
        default: t[at] = v % 256; break;
      }
    }
    if ((next() >> 8) % 8 == 0) t.resize(1 + (next() >> 8) % t.size());
    std::string error;
    auto r = reflect::FromBytecode(t, error);
    if (r) {
      ++reflected;
      CHECK(!reflect::ToJson(*r).dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace).empty());
    } else {
      ++rejected;
      CHECK(!error.empty());
    }
  }
  CHECK(reflected > 0);
  CHECK(rejected > 0);
}

TEST_CASE("many constants that share one long name are bounded") {
  // 5000 constants whose names all point at one 100,000-byte string: 500 MB of names from a 200 KB table.
  Blob b;
  const size_t n = 5000;
  size_t header = b.Reserve(28), info = b.Reserve(20 * n), type = b.Reserve(16);
  uint32_t name = b.Str(std::string(100000, 'x'));
  b.U32(header, 28);
  b.U32(header + 12, uint32_t(n));
  b.U32(header + 16, uint32_t(info));
  b.U16(type, 1);
  b.U16(type + 2, 3);
  for (size_t i = 0; i < n; ++i) {
    b.U32(info + 20 * i, name);
    b.U32(info + 20 * i + 12, uint32_t(type));
  }
  std::string error;
  CHECK(!isa::ReadConstantTable(b.Program(), error));
  CHECK(error.find("longer than 1048576 bytes in all") != std::string::npos);
}
