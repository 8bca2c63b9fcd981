// The effect binary's states beyond literal render states: transforms, shader constants, Sampler[n], NULL and
// asm shaders, parameter references and FXLC expressions. The expected layouts are written from the format
// description (docs/effects.md, which follows Wine's d3dx9 effect.c and preshader.c readers); the expressions
// are run by a small evaluator of that format written here (sharing no code with the writer) and compared with
// values computed by hand.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include "compiler/effect/effect.h"
#include "compiler/effect/fxlc.h"

using namespace hlslc;

namespace {

struct Written {
  std::optional<std::string> bin;
  std::string diags;
};

Written Write(const std::string& src) {
  SourceManager sm;
  DiagEngine diags(sm);
  driver::CompileOptions o;
  o.file = "t.fx";
  o.target = "fx_2_0";
  o.readFile = [](const std::string&) -> std::optional<std::string> { return std::nullopt; };
  Written w;
  w.bin = effect::WriteEffect(src, o, sm, diags);
  w.diags = diags.FormatAll(DiagFormat::Fxc, false);
  return w;
}

effect::Binary ReadOk(const std::string& bin) {
  std::string error;
  auto b = effect::ReadEffect({reinterpret_cast<const uint8_t*>(bin.data()), bin.size()}, error);
  INFO(error);
  REQUIRE(b);
  return *b;
}

uint32_t F(float f) {
  uint32_t u;
  std::memcpy(&u, &f, 4);
  return u;
}

const effect::Resource* ResourceOf(const effect::Binary& b, uint32_t tech, uint32_t pass, uint32_t state) {
  for (const effect::Resource& r : b.resources)
    if (r.technique == tech && r.index == pass && r.state == state) return &r;
  return nullptr;
}

std::vector<uint32_t> Words(const std::string& bytes) {
  std::vector<uint32_t> w(bytes.size() / 4);
  if (!w.empty()) std::memcpy(w.data(), bytes.data(), w.size() * 4);
  return w;
}

// An evaluator of the expression format as d3dx9 reads it: the version token, comment sections (0xFFFE | size
// << 16, fourcc), the end token; CTAB inputs in float registers, CLIT doubles, FXLC instructions (opcode << 20
// | components, input count, operands of 3 dwords: relative flag, table, component offset; the output last);
// tables 1 literals, 2 inputs, 4 outputs, 7 temporaries. Returns the output components.
std::vector<double> Run(const std::vector<uint32_t>& w, const std::map<std::string, std::vector<double>>& params) {
  REQUIRE(w.size() >= 2);
  CHECK(w[0] == 0x46580200u);
  CHECK(w.back() == 0x0000FFFFu);
  std::map<uint32_t, std::pair<size_t, size_t>> sections;  // fourcc -> (first dword after it, dwords)
  size_t at = 1;
  while (at + 1 < w.size() && (w[at] & 0xFFFF) == 0xFFFE) {
    size_t n = w[at] >> 16;
    REQUIRE(at + 1 + n <= w.size());
    sections[w[at + 1]] = {at + 2, n - 1};
    at += 1 + n;
  }
  CHECK(at + 1 == w.size());
  REQUIRE(sections.count(0x42415443u));  // CTAB
  REQUIRE(sections.count(0x54494C43u));  // CLIT
  REQUIRE(sections.count(0x434C5846u));  // FXLC
  std::map<uint32_t, std::map<uint32_t, double>> tab;
  // CTAB: constants at the header's offset, 20 bytes each: name, register set (u16), index, count, ..., type info
  {
    auto [c, n] = sections[0x42415443u];
    const uint8_t* base = reinterpret_cast<const uint8_t*>(&w[c]);
    auto u32 = [&](size_t o) {
      uint32_t v;
      std::memcpy(&v, base + o, 4);
      return v;
    };
    auto u16 = [&](size_t o) { return uint32_t(base[o] | base[o + 1] << 8); };
    CHECK(u32(0) == 28);
    for (uint32_t i = 0; i < u32(12); ++i) {
      size_t ci = u32(16) + 20 * i;
      std::string name(reinterpret_cast<const char*>(base + u32(ci)));
      CHECK(u16(ci + 4) == 2);  // float registers
      uint32_t reg = u16(ci + 6), regs = u16(ci + 8);
      size_t t = u32(ci + 12);
      uint32_t cls = u16(t), rows = u16(t + 4), cols = u16(t + 6);
      INFO(name);
      REQUIRE(params.count(name));
      const std::vector<double>& v = params.at(name);
      REQUIRE(v.size() == size_t(rows) * cols);
      CHECK(regs == (cls == 2 ? rows : 1));
      for (uint32_t r = 0; r < rows; ++r)
        for (uint32_t k = 0; k < cols; ++k) tab[2][(reg + r) * 4 + k] = v[r * cols + k];
    }
  }
  {
    auto [c, n] = sections[0x54494C43u];
    REQUIRE(n >= 1);
    CHECK(w[c] % 4 == 0);
    REQUIRE(2 * size_t(w[c]) + 1 <= n);
    for (uint32_t i = 0; i < w[c]; ++i) {
      double d;
      std::memcpy(&d, &w[c + 1 + 2 * i], 8);
      tab[1][i] = d;
    }
  }
  auto [c, n] = sections[0x434C5846u];
  size_t p = c + 1, end = c + n;
  for (uint32_t i = 0; i < w[c]; ++i) {
    REQUIRE(p + 2 <= end);
    uint32_t op = (w[p] >> 20) & 0x7FF, comps = w[p] & 0xFFFF, inputs = w[p + 1];
    p += 2;
    auto operand = [&]() {
      REQUIRE(p + 3 <= end);
      CHECK(w[p] == 0);
      std::pair<uint32_t, uint32_t> o{w[p + 1], w[p + 2]};
      p += 3;
      return o;
    };
    std::vector<std::pair<uint32_t, uint32_t>> in;
    for (uint32_t k = 0; k < inputs; ++k) in.push_back(operand());
    auto out = operand();
    for (uint32_t j = 0; j < comps; ++j) {
      std::vector<double> a;
      for (auto [t, o] : in) {
        REQUIRE(tab[t].count(o + j));  // read before written is a malformed expression
        a.push_back(tab[t][o + j]);
      }
      double r = 0;
      switch (op) {
        case 0x100: r = a[0]; break;
        case 0x101: r = -a[0]; break;
        case 0x103: r = 1 / a[0]; break;
        case 0x104: r = a[0] - std::floor(a[0]); break;
        case 0x200: r = std::fmin(a[0], a[1]); break;
        case 0x201: r = std::fmax(a[0], a[1]); break;
        case 0x202: r = a[0] < a[1] ? 1 : 0; break;
        case 0x203: r = a[0] >= a[1] ? 1 : 0; break;
        case 0x204: r = a[0] + a[1]; break;
        case 0x205: r = a[0] * a[1]; break;
        case 0x300: r = a[0] >= 0 ? a[1] : a[2]; break;
        default: FAIL("opcode " << op);
      }
      tab[out.first][out.second + j] = float(r);  // temporaries and outputs are float registers
    }
  }
  CHECK(p == end);
  std::vector<double> outs;
  for (uint32_t i = 0; tab[4].count(i); ++i) outs.push_back(tab[4][i]);
  return outs;
}

const char* kShaders = R"(
float4 VS(float4 p : POSITION) : POSITION { return p; }
float4 PS() : COLOR { return 1; }
)";

}  // namespace

TEST_CASE("effect: transform and shader-constant states with literal values") {
  Written w = Write(std::string(kShaders) + R"(
technique t { pass p {
  WorldTransform[2] = float4x4(1,2,3,4, 5,6,7,8, 9,10,11,12, 13,14,15,16);
  ProjectionTransform = {1,0,0,0, 0,1,0,0, 0,0,1,1, 0,0,-1,0};
  VertexShaderConstantF[4] = float4(1, 2, 3, 4);
  VertexShaderConstantF[8] = {0.5, 0.25};
  PixelShaderConstantB[2] = true;
  PixelShaderConstantI[1] = int4(3, 0, 1, -2);
  VertexShaderConstant4[12] = {1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1};
  PixelShaderConstant1[3] = float4(0.25, 0.5, 0.75, 1);
  PixelShader = compile ps_2_0 PS(); } }
)");
  INFO(w.diags);
  REQUIRE(w.bin);
  effect::Binary fx = ReadOk(*w.bin);
  const auto& st = fx.techniques[0].passes[0].states;
  REQUIRE(st.size() == 9);
  // WorldTransform 125 [2]: FLOAT MATRIX_ROWS 4x4, the 16 floats in initializer order
  CHECK(st[0].operation == 125);
  CHECK(st[0].index == 2);
  CHECK(st[0].type.type == effect::kTypeFloat);
  CHECK(st[0].type.cls == effect::kClassMatrixRows);
  CHECK(st[0].type.rows == 4);
  CHECK(st[0].type.columns == 4);
  REQUIRE(st[0].value.dwords.size() == 16);
  for (int i = 0; i < 16; ++i) CHECK(st[0].value.dwords[size_t(i)] == F(float(i + 1)));
  CHECK(st[1].operation == 123);  // ProjectionTransform
  CHECK(st[1].value.dwords[14] == F(-1));
  // VertexShaderConstantF 148 [4]: FLOAT vector 4; [8] a FLOAT vector 2
  CHECK(st[2].operation == 148);
  CHECK(st[2].index == 4);
  CHECK(st[2].type.cls == effect::kClassVector);
  CHECK(st[2].type.columns == 4);
  CHECK(st[2].value.dwords == std::vector<uint32_t>{F(1), F(2), F(3), F(4)});
  CHECK(st[3].type.columns == 2);
  CHECK(st[3].value.dwords == std::vector<uint32_t>{F(0.5f), F(0.25f)});
  // PixelShaderConstantB 157: BOOL scalar 1; PixelShaderConstantI 158: INT vector 4
  CHECK(st[4].operation == 157);
  CHECK(st[4].type.type == effect::kTypeBool);
  CHECK(st[4].type.cls == effect::kClassScalar);
  CHECK(st[4].value.dwords == std::vector<uint32_t>{1});
  CHECK(st[5].operation == 158);
  CHECK(st[5].type.type == effect::kTypeInt);
  CHECK(st[5].value.dwords == std::vector<uint32_t>{3, 0, 1, 0xFFFFFFFEu});
  // VertexShaderConstant4 155: four registers (FLOAT 4x4); PixelShaderConstant1 160: one (FLOAT vector 4)
  CHECK(st[6].operation == 155);
  CHECK(st[6].index == 12);
  CHECK(st[6].type.cls == effect::kClassMatrixRows);
  CHECK(st[6].type.rows == 4);
  CHECK(st[7].operation == 160);
  CHECK(st[7].type.cls == effect::kClassVector);
  CHECK(st[7].value.dwords == std::vector<uint32_t>{F(0.25f), F(0.5f), F(0.75f), F(1)});
  // only the shader has a resource
  REQUIRE(fx.resources.size() == 1);
  CHECK(fx.resources[0].state == 8);
  std::string listing = effect::Listing(fx);
  CHECK(listing.find("WorldTransform[2] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16};") != std::string::npos);
  CHECK(listing.find("PixelShaderConstantB[2] = true;") != std::string::npos);
}

TEST_CASE("effect: Sampler[n] names a sampler; NULL shaders; asm shaders") {
  Written w = Write(R"(texture T;
sampler2D S = sampler_state { Texture = <T>; };
float4 PS(float2 uv : TEXCOORD0) : COLOR { return tex2D(S, uv); }
technique t {
  pass a { Sampler[3] = <S>; Sampler[1] = S; VertexShader = NULL; PixelShader = compile ps_2_0 PS(); }
  pass b {
    VertexShader = asm {
      vs_2_0
      dcl_position v0
      mov oPos, v0
    };
    PixelShader = compile ps_2_0 PS();
  }
}
)");
  INFO(w.diags);
  REQUIRE(w.bin);
  effect::Binary fx = ReadOk(*w.bin);
  const auto& a = fx.techniques[0].passes[0].states;
  REQUIRE(a.size() == 4);
  // Sampler 178 [3]: a SAMPLER2D object typedef whose value is a sampler of no states, and a usage-1 resource
  // with the sampler's name
  for (size_t i = 0; i < 2; ++i) {
    CHECK(a[i].operation == 178);
    CHECK(a[i].type.type == effect::kTypeSampler2D);
    CHECK(a[i].type.cls == effect::kClassObject);
    CHECK(a[i].value.samplerStates.empty());
    const effect::Resource* r = ResourceOf(fx, 0, 0, uint32_t(i));
    REQUIRE(r);
    CHECK(r->usage == 1);
    CHECK(r->element == 0);
    CHECK(r->bytes == std::string("S\0", 2));
  }
  CHECK(a[0].index == 3);
  CHECK(a[1].index == 1);
  // VertexShader = NULL: a VERTEXSHADER object id with neither object data nor a resource
  CHECK(a[2].operation == 146);
  CHECK(a[2].type.type == effect::kTypeVertexShader);
  REQUIRE(a[2].value.objects.size() == 1);
  CHECK_FALSE(ResourceOf(fx, 0, 0, 2));
  for (const effect::ObjectData& o : fx.objectData) CHECK(o.id != a[2].value.objects[0]);
  // the asm block: a usage-0 resource whose tokens are vs_2_0 (0xFFFE0200), dcl_position v0 (0x0200001F with
  // usage 0x80000000 and v0 0x900F0000), mov oPos, v0 (0x02000001, oPos 0xC00F0000, v0 0x90E40000), the end
  const effect::Resource* r = ResourceOf(fx, 0, 1, 0);
  REQUIRE(r);
  CHECK(r->usage == 0);
  CHECK(Words(r->bytes) == std::vector<uint32_t>{0xFFFE0200u, 0x0200001Fu, 0x80000000u, 0x900F0000u, 0x02000001u,
                                                 0xC00F0000u, 0x90E40000u, 0x0000FFFFu});
  std::string listing = effect::Listing(fx);
  CHECK(listing.find("Sampler[3] = <S>;") != std::string::npos);
  CHECK(listing.find("VertexShader = NULL (object") != std::string::npos);
  CHECK(listing.find("mov oPos, v0") != std::string::npos);
}

TEST_CASE("effect: a state naming a parameter is a usage-1 resource with the name") {
  Written w = Write(std::string("float Ref = 0.5;\n") + kShaders +
                    "technique t { pass p { FogDensity = <Ref>; PixelShader = compile ps_2_0 PS(); } }\n");
  INFO(w.diags);
  REQUIRE(w.bin);
  effect::Binary fx = ReadOk(*w.bin);
  const auto& st = fx.techniques[0].passes[0].states;
  CHECK(st[0].operation == 20);  // FogDensity
  CHECK(st[0].type.type == effect::kTypeFloat);
  const effect::Resource* r = ResourceOf(fx, 0, 0, 0);
  REQUIRE(r);
  CHECK(r->usage == 1);
  CHECK(r->bytes == std::string("Ref\0", 4));
}

TEST_CASE("effect: states computed from parameters are FXLC expressions d3dx9 evaluates") {
  Written w = Write(R"(float Ref;
float Scale;
float4 Tint;
bool On;
float4x4 M;
)" + std::string(kShaders) + R"(
technique t { pass p {
  AlphaRef = Ref * 2;
  FogStart = Scale * 10 + 1;
  FogEnd = Scale > 1 ? 100 : 50;
  SrcBlend = On ? SrcAlpha : One;
  LightAmbient[0] = float4(Scale, 0, Tint.y, 1 - Ref);
  VertexShaderConstantF[0] = Tint.zyx / Scale;
  WorldTransform[0] = M;
  FogDensity = saturate(lerp(Ref, Scale, 0.25)) + abs(min(-Ref, max(Scale, 3))) + (Ref <= Scale);
  PixelShader = compile ps_2_0 PS(); } }
)");
  INFO(w.diags);
  REQUIRE(w.bin);
  effect::Binary fx = ReadOk(*w.bin);
  const auto& st = fx.techniques[0].passes[0].states;
  REQUIRE(st.size() == 9);
  auto expr = [&](size_t s) {
    const effect::Resource* r = ResourceOf(fx, 0, 0, uint32_t(s));
    REQUIRE(r);
    CHECK(r->usage == 0);
    CHECK(r->bytes.size() % 4 == 0);
    return Words(r->bytes);
  };
  // AlphaRef 10: an INT scalar state (value 0 until evaluated) whose expression is Ref * 2
  CHECK(st[0].operation == 10);
  CHECK(st[0].type.type == effect::kTypeInt);
  CHECK(st[0].value.dwords == std::vector<uint32_t>{0});
  CHECK(Run(expr(0), {{"Ref", {0.75}}}) == std::vector<double>{1.5});
  CHECK(Run(expr(1), {{"Scale", {2}}}) == std::vector<double>{21});
  CHECK(Run(expr(2), {{"Scale", {2}}}) == std::vector<double>{100});
  CHECK(Run(expr(2), {{"Scale", {0.5}}}) == std::vector<double>{50});
  // the value names of the state are numbers: D3DBLEND_SRCALPHA 5, D3DBLEND_ONE 2
  CHECK(Run(expr(3), {{"On", {1}}}) == std::vector<double>{5});
  CHECK(Run(expr(3), {{"On", {0}}}) == std::vector<double>{2});
  CHECK(st[4].type.cls == effect::kClassVector);
  CHECK(Run(expr(4), {{"Scale", {3}}, {"Tint", {0.5, 0.25, 0.125, 1}}, {"Ref", {0.25}}}) ==
        std::vector<double>{3, 0, 0.25, 0.75});
  CHECK(st[5].type.columns == 3);
  CHECK(Run(expr(5), {{"Scale", {2}}, {"Tint", {0.5, 0.25, 0.125, 1}}}) == std::vector<double>{0.0625, 0.125, 0.25});
  std::vector<double> m(16);
  for (size_t i = 0; i < 16; ++i) m[i] = double(i) - 3;
  CHECK(st[6].type.rows == 4);
  CHECK(Run(expr(6), {{"M", m}}) == m);
  // saturate(lerp(0.5, 2, 0.25) = 0.875) + abs(min(-0.5, 3)) + (0.5 <= 2) = 0.875 + 0.5 + 1
  CHECK(Run(expr(7), {{"Ref", {0.5}}, {"Scale", {2}}}) == std::vector<double>{2.375});
  std::string listing = effect::Listing(fx);
  CHECK(listing.find("AlphaRef = expression (") != std::string::npos);
  CHECK(listing.find("// input Ref: c0 (1 register)") != std::string::npos);
  CHECK(listing.find("mul r0.x, c0.x, (2)") != std::string::npos);
  CHECK(listing.find("mov oc0.x, r0.x") != std::string::npos);
}

TEST_CASE("effect: an expression blob that is malformed is an error, never a crash") {
  Written w = Write(std::string("float Ref;\n") + kShaders +
                    "technique t { pass p { FogStart = Ref * 2 + 1; PixelShader = compile ps_2_0 PS(); } }\n");
  REQUIRE(w.bin);
  effect::Binary fx = ReadOk(*w.bin);
  const effect::Resource* r = ResourceOf(fx, 0, 0, 0);
  REQUIRE(r);
  std::vector<uint32_t> good = Words(r->bytes);
  std::string error;
  REQUIRE(effect::DisassembleExpression(good, error));
  for (size_t n = 0; n < good.size(); ++n) {
    std::vector<uint32_t> cut(good.begin(), good.begin() + std::ptrdiff_t(n));
    CHECK_FALSE(effect::DisassembleExpression(cut, error));
  }
  const uint32_t pokes[] = {0, 1, 3, 7, 0x7FFFFFFFu, 0xFFFFFFFFu, 0x10000u, 0xFFFEu};
  for (size_t at = 0; at < good.size(); ++at)
    for (uint32_t v : pokes) {
      std::vector<uint32_t> bad = good;
      bad[at] = v;
      (void)effect::DisassembleExpression(bad, error);
    }
}

TEST_CASE("effect: a texture array is an object per element; a state names an element as Maps[1]") {
  Written w = Write(R"(texture Maps[3];
sampler2D S = sampler_state { Texture = (Maps[2]); };
float4 PS(float2 uv : TEXCOORD0) : COLOR { return tex2D(S, uv); }
technique t { pass p { Texture[1] = Maps[0]; PixelShader = compile ps_2_0 PS(); } }
)");
  INFO(w.diags);
  REQUIRE(w.bin);
  effect::Binary fx = ReadOk(*w.bin);
  REQUIRE(fx.parameters.size() == 2);
  const effect::Parameter& m = fx.parameters[0];
  CHECK(m.type.type == effect::kTypeTexture);
  CHECK(m.type.elements == 3);
  // three object ids, each with an (empty) object data record
  REQUIRE(m.value.objects.size() == 3);
  for (uint32_t id : m.value.objects) {
    bool found = false;
    for (const effect::ObjectData& o : fx.objectData) found = found || (o.id == id && o.bytes.empty());
    CHECK(found);
  }
  CHECK(m.value.objects[0] != m.value.objects[1]);
  // the sampler's Texture state and the pass's Texture[1] name the elements (usage 1)
  REQUIRE(fx.resources.size() == 3);
  CHECK(fx.resources[0].technique == effect::kNoTechnique);
  CHECK(fx.resources[0].bytes == std::string("Maps[2]\0", 8));
  CHECK(fx.resources[1].usage == 1);
  CHECK(fx.resources[1].bytes == std::string("Maps[0]\0", 8));
}

TEST_CASE("effect reader: an effect with expressions, truncated and poked, is an error or a listing, never a crash") {
  std::ifstream f(std::string(HLSLC_SOURCE_DIR) + "/tests/golden/effect_expressions.fx", std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  Written w = Write(ss.str());
  INFO(w.diags);
  REQUIRE(w.bin);
  const std::string& good = *w.bin;
  ReadOk(good);
  std::string error;
  for (size_t n = 0; n < good.size(); n += 4)
    CHECK_FALSE(effect::ReadEffect({reinterpret_cast<const uint8_t*>(good.data()), n}, error));
  const uint32_t pokes[] = {0, 1, 4, 0x7FFFFFFFu, 0xFFFFFFFFu, 0xFFFEu, 0x46580200u};
  for (size_t at = 0; at + 4 <= good.size(); at += 4)
    for (uint32_t v : pokes) {
      std::string bad = good;
      std::memcpy(bad.data() + at, &v, 4);
      auto r = effect::ReadEffect({reinterpret_cast<const uint8_t*>(bad.data()), bad.size()}, error);
      if (r) (void)effect::Listing(*r);
    }
}

TEST_CASE("effect: logical and equality operators in state expressions give 1 or 0") {
  Written w = Write(std::string("bool On;\nfloat A;\nfloat B;\n") + kShaders + R"(
technique t { pass p {
  AlphaBlendEnable = !On;
  ZWriteEnable = A == B;
  StencilEnable = A != B;
  AlphaTestEnable = On && A > 1;
  DitherEnable = On || B < 0;
  PixelShader = compile ps_2_0 PS(); } }
)");
  INFO(w.diags);
  REQUIRE(w.bin);
  effect::Binary fx = ReadOk(*w.bin);
  const auto& st = fx.techniques[0].passes[0].states;
  REQUIRE(st.size() == 6);
  const uint32_t ops[] = {13, 3, 22, 4, 12};  // AlphaBlendEnable, ZWriteEnable, StencilEnable, AlphaTestEnable, DitherEnable
  std::map<std::string, std::vector<double>> p1 = {{"On", {1}}, {"A", {2}}, {"B", {2}}};
  std::map<std::string, std::vector<double>> p2 = {{"On", {0}}, {"A", {0.5}}, {"B", {-1}}};
  const double want1[] = {0, 1, 0, 1, 1}, want2[] = {1, 0, 1, 0, 1};
  for (size_t i = 0; i < 5; ++i) {
    INFO(i);
    CHECK(st[i].operation == ops[i]);
    CHECK(st[i].type.type == effect::kTypeBool);
    const effect::Resource* r = ResourceOf(fx, 0, 0, uint32_t(i));
    REQUIRE(r);
    std::vector<uint32_t> blob = Words(r->bytes);
    CHECK(Run(blob, p1) == std::vector<double>{want1[i]});
    CHECK(Run(blob, p2) == std::vector<double>{want2[i]});
  }
}

TEST_CASE("effect: asm blocks: an effect of asm shaders only; the version on its own line; errors at the state") {
  Written ok = Write(R"(technique t { pass p {
  VertexShader = asm {
    vs_1_1
    dcl_position v0
    mov oPos, v0
  };
  PixelShader = asm {
    ps_2_0
    mov oC0, c0
  };
} }
)");
  INFO(ok.diags);
  REQUIRE(ok.bin);
  effect::Binary fx = ReadOk(*ok.bin);
  REQUIRE(fx.resources.size() == 2);
  // ps_2_0 (0xFFFF0200), mov oC0 (0x800F0800), c0 (0xA0E40000), end
  CHECK(Words(fx.resources[1].bytes) ==
        std::vector<uint32_t>{0xFFFF0200u, 0x02000001u, 0x800F0800u, 0xA0E40000u, 0x0000FFFFu});
  struct Case {
    const char* block;
    const char* diag;
  };
  const Case cases[] = {
      {"VertexShader = asm { vs_2_0 mov oPos, c0 };", "error X3000: syntax error: in the asm block, line 1: 'mov oPos, c0' after the version"},
      {"VertexShader = asm {\n vs_2_0\n bogus r0\n };", "error X3000: syntax error: in the asm block, line 2: unknown instruction 'bogus'"},
      {"VertexShader = asm {\n ps_2_0\n mov oC0, c0\n };", "error X3020: type mismatch: VertexShader assigned ps_2_0 assembly"},
      {"VertexShader = asm {\n vs_2_0\n mov r40, c0\n };", "error X4560:"},
  };
  for (const Case& c : cases) {
    Written w = Write(std::string("technique t { pass p {\n") + c.block + "\n} }\n");
    INFO(c.block << "\n" << w.diags);
    CHECK_FALSE(w.bin);
    CHECK(w.diags.find("t.fx(2,") != std::string::npos);
    CHECK(w.diags.find(c.diag) != std::string::npos);
  }
}

TEST_CASE("effect: expressions read array elements and struct members by their d3dx9 names") {
  Written w = Write(std::string(R"(struct FogParams { float start; float4 tint; };
FogParams Fog = {5, 1, 0.5, 0.25, 1};
float4 Colors[2] = {0, 0, 0, 0, 0.5, 0.25, 0.125, 1};
)") + kShaders + R"(
technique t { pass p {
  FogStart = Fog.start * 2;
  LightDiffuse[0] = Colors[1];
  LightAmbient[0] = Fog.tint.zyxw;
  PixelShader = compile ps_2_0 PS(); } }
)");
  INFO(w.diags);
  REQUIRE(w.bin);
  effect::Binary fx = ReadOk(*w.bin);
  auto blob = [&](uint32_t s) {
    const effect::Resource* r = ResourceOf(fx, 0, 0, s);
    REQUIRE(r);
    return Words(r->bytes);
  };
  CHECK(Run(blob(0), {{"Fog.start", {3}}}) == std::vector<double>{6});
  CHECK(Run(blob(1), {{"Colors[1]", {0.5, 0.25, 0.125, 1}}}) == std::vector<double>{0.5, 0.25, 0.125, 1});
  CHECK(Run(blob(2), {{"Fog.tint", {1, 0.5, 0.25, 0.75}}}) == std::vector<double>{0.25, 0.5, 1, 0.75});
  Written bad = Write(std::string("float4 Colors[2];\n") + kShaders +
                      "technique t { pass p {\n LightDiffuse[0] = Colors[2];\n PixelShader = compile ps_2_0 PS(); } }\n");
  CHECK_FALSE(bad.bin);
  CHECK(bad.diags.find("t.fx(6,") != std::string::npos);
  CHECK(bad.diags.find("the name 'Colors[2]'") != std::string::npos);
}

TEST_CASE("effect: the D3DTS_ transform names: World1 is the world matrix at index 1") {
  Written w = Write(std::string(kShaders) + R"(
technique t { pass p {
  World1 = {1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1};
  World = {1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1};
  View = {1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1};
  PixelShader = compile ps_2_0 PS(); } }
)");
  INFO(w.diags);
  REQUIRE(w.bin);
  effect::Binary fx = ReadOk(*w.bin);
  const auto& st = fx.techniques[0].passes[0].states;
  REQUIRE(st.size() == 4);
  CHECK(st[0].operation == 125);
  CHECK(st[0].index == 1);
  CHECK(st[1].operation == 125);
  CHECK(st[1].index == 0);
  CHECK(st[2].operation == 124);
}
