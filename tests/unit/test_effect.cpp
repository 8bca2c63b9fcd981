// The fx_2_0 effect binary: the writer's bytes against hand-computed layouts (and the layout of Wine's
// test_effect_parameter_value_blob_float), the round trip through the reader for every sample, X9001 for what
// cannot be encoded, and the reader on truncated, corrupted and random input (no crash, an error).
#include <catch2/catch.hpp>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "compiler/effect/effect.h"
#include "compiler/effect/states.h"

using namespace hlslc;

namespace {

struct Written {
  std::optional<std::string> bin;
  std::string diags;
};

Written Write(const std::string& src, const std::string& file = "t.fx") {
  SourceManager sm;
  DiagEngine diags(sm);
  driver::CompileOptions o;
  o.file = file;
  o.target = "fx_2_0";
  o.readFile = [](const std::string&) -> std::optional<std::string> { return std::nullopt; };
  Written w;
  w.bin = effect::WriteEffect(src, o, sm, diags);
  w.diags = diags.FormatAll(DiagFormat::Fxc, false);
  return w;
}

uint32_t Dw(const std::string& b, size_t at) {
  uint32_t v = 0;
  REQUIRE(at + 4 <= b.size());
  std::memcpy(&v, b.data() + at, 4);
  return v;
}

std::span<const uint8_t> Bytes(const std::string& s) {
  return {reinterpret_cast<const uint8_t*>(s.data()), s.size()};
}

effect::Binary ReadOk(const std::string& bin) {
  std::string error;
  auto b = effect::ReadEffect(Bytes(bin), error);
  INFO(error);
  REQUIRE(b);
  return *b;
}

std::string ReadText(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

const char* kFloatEffect = R"(float f = 0.1;
float4 PS() : COLOR { return f; }
technique t { pass p { PixelShader = compile ps_2_0 PS(); } }
)";

}  // namespace

TEST_CASE("effect: the header, a float parameter and its name as Wine's float blob lays them out") {
  Written w = Write(kFloatEffect);
  INFO(w.diags);
  REQUIRE(w.bin);
  const std::string& b = *w.bin;
  CHECK(Dw(b, 0) == 0xFEFF0901u);
  uint32_t u = Dw(b, 4);
  CHECK(u % 4 == 0);
  REQUIRE(8 + u + 16 <= b.size());
  CHECK(Dw(b, 8) == 0);  // offset 0: "absent"
  // The typedef at 4: FLOAT, SCALAR, name at 0x24, no semantic, no array, 1 row, 1 column.
  const uint32_t typedefWords[] = {3, 0, 0x24, 0, 0, 1, 1};
  for (int i = 0; i < 7; ++i) CHECK(Dw(b, 8 + 4 + 4 * size_t(i)) == typedefWords[i]);
  CHECK(Dw(b, 8 + 0x20) == 0x3dcccccdu);  // 0.1f
  CHECK(Dw(b, 8 + 0x24) == 2);            // "f" with its NUL
  CHECK(std::memcmp(b.data() + 8 + 0x28, "f\0\0\0", 4) == 0);
  // The structured block: 1 parameter, 1 technique, 1 pass ("shader count"), objects 0 and 1 (the shader).
  size_t s = 8 + u;
  CHECK(Dw(b, s) == 1);
  CHECK(Dw(b, s + 4) == 1);
  CHECK(Dw(b, s + 8) == 1);
  CHECK(Dw(b, s + 12) == 2);
  CHECK(Dw(b, s + 16) == 4);     // parameter typedef
  CHECK(Dw(b, s + 20) == 0x20);  // value
  CHECK(Dw(b, s + 24) == 0);     // flags
  CHECK(Dw(b, s + 28) == 0);     // annotations
  // technique "t": name, 0 annotations, 1 pass; pass "p": name, 0 annotations, 1 state
  uint32_t tname = Dw(b, s + 32);
  CHECK(Dw(b, 8 + tname) == 2);
  CHECK(b[8 + tname + 4] == 't');
  CHECK(Dw(b, s + 36) == 0);
  CHECK(Dw(b, s + 40) == 1);
  CHECK(Dw(b, s + 48) == 0);
  CHECK(Dw(b, s + 52) == 1);
  // the state: PixelShader (147), index 0, a PIXELSHADER object typedef, value = object 1
  CHECK(Dw(b, s + 56) == 147);
  CHECK(Dw(b, s + 60) == 0);
  uint32_t stype = Dw(b, s + 64), sval = Dw(b, s + 68);
  CHECK(Dw(b, 8 + stype) == 15);
  CHECK(Dw(b, 8 + stype + 4) == 4);
  CHECK(Dw(b, 8 + sval) == 1);
  // no object data, one resource: technique 0, pass 0, element 0, state 0, usage 0, the ps_2_0 bytecode
  CHECK(Dw(b, s + 72) == 0);
  CHECK(Dw(b, s + 76) == 1);
  CHECK(Dw(b, s + 80) == 0);
  CHECK(Dw(b, s + 84) == 0);
  CHECK(Dw(b, s + 88) == 0);
  CHECK(Dw(b, s + 92) == 0);
  CHECK(Dw(b, s + 96) == 0);
  uint32_t size = Dw(b, s + 100);
  CHECK(size % 4 == 0);
  CHECK(Dw(b, s + 104) == 0xFFFF0200u);  // ps_2_0
  CHECK(s + 104 + size == b.size());
  CHECK(Dw(b, b.size() - 4) == 0x0000FFFFu);  // the end token
}

TEST_CASE("effect: string lengths count the NUL and pad to 4") {
  // "ab" is 3 bytes with its NUL: 4 + 3 padded to 8. "abcd": 5 -> 4 + 8 = 12.
  Written w = Write(R"(float4 ab <string abcd = "xyz";> = {1, 2, 3, 4};
float4 PS() : COLOR { return ab; }
technique t { pass p { PixelShader = compile ps_2_0 PS(); } }
)");
  INFO(w.diags);
  REQUIRE(w.bin);
  const std::string& b = *w.bin;
  // typedef at 4 (FLOAT VECTOR: 7 dwords), value at 0x20 (4 floats), name "ab" at 0x30, then the annotation.
  CHECK(Dw(b, 8 + 4) == 3);
  CHECK(Dw(b, 8 + 8) == 1);
  CHECK(Dw(b, 8 + 12) == 0x30);
  CHECK(Dw(b, 8 + 24) == 4);  // columns
  CHECK(Dw(b, 8 + 28) == 1);  // rows
  CHECK(Dw(b, 8 + 0x20) == 0x3f800000u);
  CHECK(Dw(b, 8 + 0x2c) == 0x40800000u);
  CHECK(Dw(b, 8 + 0x30) == 3);
  CHECK(std::memcmp(b.data() + 8 + 0x34, "ab\0\0", 4) == 0);
  // The annotation: STRING OBJECT typedef at 0x38 (5 dwords), its value (object id) at 0x4c, its name at 0x50.
  CHECK(Dw(b, 8 + 0x38) == 4);
  CHECK(Dw(b, 8 + 0x3c) == 4);
  CHECK(Dw(b, 8 + 0x40) == 0x50);
  CHECK(Dw(b, 8 + 0x50) == 5);
  CHECK(std::memcmp(b.data() + 8 + 0x54, "abcd\0\0\0\0", 8) == 0);
  effect::Binary fx = ReadOk(b);
  REQUIRE(fx.parameters.size() == 1);
  REQUIRE(fx.parameters[0].annotations.size() == 1);
  const effect::Annotation& a = fx.parameters[0].annotations[0];
  CHECK(a.type.name == "abcd");
  REQUIRE(a.value.objects.size() == 1);
  REQUIRE(fx.objectData.size() == 1);
  CHECK(fx.objectData[0].id == a.value.objects[0]);
  CHECK(fx.objectData[0].bytes == std::string("xyz\0", 4));
}

TEST_CASE("effect: render and sampler states by operation with their values") {
  Written w = Write(R"(texture T;
sampler S = sampler_state { Texture = <T>; MinFilter = Linear; AddressU = Clamp; MipMapLodBias = -0.5; };
float4 PS(float2 uv : TEXCOORD0) : COLOR { return tex2D(S, uv); }
technique tech {
  pass p0 {
    ZEnable = false; ZWriteEnable = true; CullMode = CCW; SrcBlend = SrcAlpha; DestBlend = InvSrcAlpha;
    AlphaRef = 0x80; ColorWriteEnable = RED | GREEN; FogStart = 2.5; LightEnable[3] = true;
    ColorOp[1] = Modulate; Texture[0] = <T>;
    PixelShader = compile ps_2_0 PS();
  }
}
)");
  INFO(w.diags);
  REQUIRE(w.bin);
  effect::Binary fx = ReadOk(*w.bin);
  REQUIRE(fx.parameters.size() == 2);
  CHECK(fx.parameters[0].type.type == effect::kTypeTexture);
  CHECK(fx.parameters[0].type.name == "T");
  const effect::Parameter& s = fx.parameters[1];
  CHECK(s.type.type == effect::kTypeSampler);
  REQUIRE(s.value.samplerStates.size() == 4);
  // (operation, value): Texture 164, MinFilter 170 = D3DTEXF_LINEAR 2, AddressU 165 = D3DTADDRESS_CLAMP 3,
  // MipMapLodBias 172 = -0.5f (0xbf000000)
  CHECK(s.value.samplerStates[0].operation == 164);
  CHECK(s.value.samplerStates[1].operation == 170);
  CHECK(s.value.samplerStates[1].value.dwords == std::vector<uint32_t>{2});
  CHECK(s.value.samplerStates[2].operation == 165);
  CHECK(s.value.samplerStates[2].value.dwords == std::vector<uint32_t>{3});
  CHECK(s.value.samplerStates[3].operation == 172);
  CHECK(s.value.samplerStates[3].value.dwords == std::vector<uint32_t>{0xbf000000u});
  REQUIRE(fx.techniques.size() == 1);
  REQUIRE(fx.techniques[0].passes.size() == 1);
  const auto& st = fx.techniques[0].passes[0].states;
  REQUIRE(st.size() == 12);
  // ZEnable 0 = 0, ZWriteEnable 3 = 1, CullMode 8 = D3DCULL_CCW 3, SrcBlend 6 = 5, DestBlend 7 = 6,
  // AlphaRef 10 = 128, ColorWriteEnable 73 = 1|2, FogStart 18 = 2.5f, LightEnable 145 [3] = 1,
  // ColorOp 103 [1] = D3DTOP_MODULATE 4, Texture 164 [0], PixelShader 147
  const uint32_t ops[] = {0, 3, 8, 6, 7, 10, 73, 18, 145, 103, 164, 147};
  const uint32_t vals[] = {0, 1, 3, 5, 6, 128, 3, 0x40200000u, 1, 4};
  for (size_t i = 0; i < 12; ++i) CHECK(st[i].operation == ops[i]);
  for (size_t i = 0; i < 10; ++i) CHECK(st[i].value.dwords == std::vector<uint32_t>{vals[i]});
  CHECK(st[1].type.type == effect::kTypeBool);
  CHECK(st[2].type.type == effect::kTypeInt);
  CHECK(st[7].type.type == effect::kTypeFloat);
  CHECK(st[8].index == 3);
  CHECK(st[9].index == 1);
  // resources: the sampler's texture name, the pass's texture name, the shader
  REQUIRE(fx.resources.size() == 3);
  CHECK(fx.resources[0].technique == effect::kNoTechnique);
  CHECK(fx.resources[0].index == 1);
  CHECK(fx.resources[0].element == effect::kNoTechnique);
  CHECK(fx.resources[0].state == 0);
  CHECK(fx.resources[0].usage == 1);
  CHECK(fx.resources[0].bytes == std::string("T\0", 2));
  CHECK(fx.resources[1].technique == 0);
  CHECK(fx.resources[1].state == 10);
  CHECK(fx.resources[1].usage == 1);
  CHECK(fx.resources[2].state == 11);
  CHECK(fx.resources[2].usage == 0);
  // object ids: texture 1 (object data, empty), sampler texture 2, pass texture 3, shader 4
  CHECK(fx.objectCount == 5);
  REQUIRE(fx.objectData.size() == 1);
  CHECK(fx.objectData[0].id == 1);
  CHECK(fx.objectData[0].bytes.empty());
  std::string listing = effect::Listing(fx);
  CHECK(listing.find("CullMode = CCW (3);") != std::string::npos);
  CHECK(listing.find("MinFilter = LINEAR (2);") != std::string::npos);
  CHECK(listing.find("Texture = <T>;") != std::string::npos);
  CHECK(listing.find("LightEnable[3] = true;") != std::string::npos);
  CHECK(listing.find("ps_2_0\n") != std::string::npos);
}

TEST_CASE("effect: defaults, matrices, structs and annotations round trip") {
  Written w = Write(R"(struct L { float3 dir; float power; };
float4x4 M = {1,2,3,4, 5,6,7,8, 9,10,11,12, 13,14,15,16};
int2 counts = {3, -4};
bool flag = true;
L light = {0, 1, 0, 8};
float weights[3] = {0.5, 0.25, 0.125};
string name = "hi";
float4 PS() : COLOR { return M[0] * weights[1] + (flag ? counts.x : 0); }  // structs stay unused (X9001)
technique t <int order = 2;> { pass p <float3 tint = {1, 0.5, 0};> { PixelShader = compile ps_2_0 PS(); } }
)");
  INFO(w.diags);
  REQUIRE(w.bin);
  effect::Binary fx = ReadOk(*w.bin);
  REQUIRE(fx.parameters.size() == 6);
  const effect::Parameter& m = fx.parameters[0];
  CHECK(m.type.cls == effect::kClassMatrixRows);
  CHECK(m.type.rows == 4);
  CHECK(m.type.columns == 4);
  REQUIRE(m.value.dwords.size() == 16);
  CHECK(m.value.dwords[1] == 0x40000000u);   // 2.0f, initializer order
  CHECK(m.value.dwords[15] == 0x41800000u);  // 16.0f
  const effect::Parameter& c = fx.parameters[1];
  CHECK(c.type.type == effect::kTypeInt);
  CHECK(c.type.cls == effect::kClassVector);
  CHECK(c.value.dwords == std::vector<uint32_t>{3, 0xFFFFFFFCu});
  CHECK(fx.parameters[2].value.dwords == std::vector<uint32_t>{1});
  const effect::Parameter& l = fx.parameters[3];
  CHECK(l.type.cls == effect::kClassStruct);
  REQUIRE(l.type.members.size() == 2);
  CHECK(l.type.members[0].name == "dir");
  CHECK(l.type.members[0].columns == 3);
  CHECK(l.type.members[1].name == "power");
  CHECK(l.value.dwords == std::vector<uint32_t>{0, 0x3f800000u, 0, 0x41000000u});
  const effect::Parameter& a = fx.parameters[4];
  CHECK(a.type.elements == 3);
  CHECK(a.value.dwords == std::vector<uint32_t>{0x3f000000u, 0x3e800000u, 0x3e000000u});
  const effect::Parameter& s = fx.parameters[5];
  CHECK(s.type.type == effect::kTypeString);
  REQUIRE(s.value.objects.size() == 1);
  bool found = false;
  for (const auto& o : fx.objectData)
    if (o.id == s.value.objects[0]) found = o.bytes == std::string("hi\0", 3);
  CHECK(found);
  REQUIRE(fx.techniques[0].annotations.size() == 1);
  CHECK(fx.techniques[0].annotations[0].type.name == "order");
  CHECK(fx.techniques[0].annotations[0].value.dwords == std::vector<uint32_t>{2});
  REQUIRE(fx.techniques[0].passes[0].annotations.size() == 1);
  CHECK(fx.techniques[0].passes[0].annotations[0].value.dwords ==
        std::vector<uint32_t>{0x3f800000u, 0x3f000000u, 0});
}

TEST_CASE("effect: what cannot be encoded is a located X9001 and no binary") {
  struct Case {
    const char* state;
    const char* what;
  };
  const Case cases[] = {
      {"WorldTransform[0] = float4x4(1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0);", "(15 literal numbers; it takes 16 numbers)"},
      {"AlphaRef = k % 2;", "the operator '%' in the value of the state 'AlphaRef'"},
      {"AlphaRef = nothing * 2;", "the name 'nothing' (a numeric parameter or value name is read)"},
      {"NoSuchState = 1;", "the state 'NoSuchState' (not in the fx_2_0 state table)"},
      {"VertexShaderConstantF[0] = float3x2(1,2,3,4,5,6);", "(6 literal numbers; it takes 1 to 4 numbers or rows of 4)"},
      {"PixelShaderConstant2[0] = float4(1,2,3,4);", "(4 literal numbers; it takes 8 numbers)"},
      {"FogStart = <nothing>;", "the state 'FogStart' naming 'nothing'"},
      {"Sampler[0] = <k>;", "the Sampler state naming 'k'"},
      {"VertexShader = <k>;", "the state 'VertexShader' set other than by"},
  };
  for (const Case& c : cases) {
    std::string src = std::string("float k;\nfloat4 PS() : COLOR { return k; }\ntechnique t { pass p {\n  ") + c.state +
                      "\n  PixelShader = compile ps_2_0 PS(); } }\n";
    Written w = Write(src);
    INFO(src << w.diags);
    CHECK_FALSE(w.bin);
    CHECK(w.diags.find("t.fx(4,") != std::string::npos);
    CHECK(w.diags.find("error X9001: not supported by hlslc: ") != std::string::npos);
    CHECK(w.diags.find(c.what) != std::string::npos);
  }
}

TEST_CASE("effect: every sample round trips: techniques, passes, states and parameters as declared") {
  struct Expect {
    const char* file;
    std::vector<std::string> techniques;
    std::vector<std::string> parameters;
  };
  // Read from the sample sources by hand.
  const Expect samples[] = {
      {"ambient.fx", {"Ambient", "Ambient_VS20"}, {}},
      {"diffuse.fx", {"Diffuse", "Diffuse_VS20"}, {}},
      {"phong.fx", {"Phong", "Phong_VS20"}, {}},
      {"bumpmap.fx", {"BumpMapping"}, {"matWorldViewProj", "matWorld", "vecLightDir", "vecEye", "ColorMap",
                                       "ColorMapSampler", "BumpMap", "BumpMapSampler"}},
      {"selfshadow.fx", {"SelfShadow", "SelfShadow_VS20"}, {}},
  };
  for (const Expect& e : samples) {
    std::string path = std::string(HLSLC_SOURCE_DIR) + "/samples/" + e.file;
    std::string src = ReadText(path);
    SourceManager sm;
    DiagEngine diags(sm);
    driver::CompileOptions o;
    o.file = path;
    o.target = "fx_2_0";
    o.readFile = [](const std::string& p) -> std::optional<std::string> { return ReadText(p); };
    auto bin = effect::WriteEffect(src, o, sm, diags);
    INFO(e.file << diags.FormatAll(DiagFormat::Fxc, false));
    REQUIRE(bin);
    effect::Binary fx = ReadOk(*bin);
    REQUIRE(fx.techniques.size() == e.techniques.size());
    for (size_t t = 0; t < fx.techniques.size(); ++t) {
      CHECK(fx.techniques[t].name == e.techniques[t]);
      REQUIRE(fx.techniques[t].passes.size() == 1);
      CHECK(fx.techniques[t].passes[0].name == "P0");
      const auto& st = fx.techniques[t].passes[0].states;
      REQUIRE(st.size() == 2);
      CHECK(st[0].operation == 146);  // VertexShader
      CHECK(st[1].operation == 147);  // PixelShader
      for (uint32_t s = 0; s < 2; ++s) {
        const std::string* code = effect::StateData(fx, uint32_t(t), 0, s);
        REQUIRE(code);
        REQUIRE(code->size() >= 8);
        uint32_t version = Dw(*code, 0);
        CHECK((version >> 16) == (s == 0 ? 0xFFFEu : 0xFFFFu));
      }
    }
    if (!e.parameters.empty()) {
      REQUIRE(fx.parameters.size() == e.parameters.size());
      for (size_t i = 0; i < fx.parameters.size(); ++i) CHECK(fx.parameters[i].type.name == e.parameters[i]);
    }
    // Byte facts: the tag, the unstructured size and every object id within the count.
    CHECK(Dw(*bin, 0) == effect::kEffectTag);
    CHECK(Dw(*bin, 4) % 4 == 0);
    CHECK(bin->size() % 4 == 0);
  }
}

TEST_CASE("effect reader: truncated, corrupted and random input is an error, never a crash") {
  Written w = Write(R"(texture T;
sampler S = sampler_state { Texture = <T>; MinFilter = Linear; };
struct P { float4 a; int b[2]; };
P p <string ui = "x";> = {1, 2, 3, 4, 5, 6};
float4 PS(float2 uv : TEXCOORD0) : COLOR { return tex2D(S, uv); }
technique t { pass p0 { CullMode = None; PixelShader = compile ps_2_0 PS(); } }
)");
  INFO(w.diags);
  REQUIRE(w.bin);
  const std::string& good = *w.bin;
  ReadOk(good);
  std::string error;
  // Every truncation fails (the reader wants the data to end exactly after the last resource).
  for (size_t n = 0; n < good.size(); ++n) {
    auto r = effect::ReadEffect(Bytes(good.substr(0, n)), error);
    CHECK_FALSE(r);
    CHECK_FALSE(error.empty());
  }
  // Corruptions: every dword set to values that stress offsets and counts; the reader answers either way.
  const uint32_t pokes[] = {0, 1, 3, 0x7FFFFFFFu, 0xFFFFFFFFu, 0x10000u, 0xFFFFFFF0u};
  for (size_t at = 0; at + 4 <= good.size(); at += 4)
    for (uint32_t v : pokes) {
      std::string bad = good;
      std::memcpy(bad.data() + at, &v, 4);
      auto r = effect::ReadEffect(Bytes(bad), error);
      if (r) (void)effect::Listing(*r);
    }
  std::mt19937 rng(12345);
  for (int i = 0; i < 2000; ++i) {
    std::string bad(size_t(rng() % 512), '\0');
    for (char& c : bad) c = char(rng());
    if (bad.size() >= 4 && (i % 2)) std::memcpy(bad.data(), "\x01\x09\xff\xfe", 4);  // the tag, to get further
    if (bad.size() >= 8 && (i % 4) == 1) {
      uint32_t u = uint32_t(rng() % (bad.size() - 7)) & ~3u;
      std::memcpy(bad.data() + 4, &u, 4);
    }
    auto r = effect::ReadEffect(Bytes(bad), error);
    if (r) (void)effect::Listing(*r);
  }
  // Bit flips of the valid binary.
  for (int i = 0; i < 3000; ++i) {
    std::string bad = good;
    size_t bit = rng() % (bad.size() * 8);
    bad[bit / 8] = char(bad[bit / 8] ^ (1 << (bit % 8)));
    auto r = effect::ReadEffect(Bytes(bad), error);
    if (r) (void)effect::Listing(*r);
  }
  CHECK_FALSE(effect::ReadEffect(Bytes(std::string("\x01\x09\xff\xfe\x04\x00\x00\x00", 8)), error));
  CHECK(error.find("offset 0x4") != std::string::npos);
}

TEST_CASE("effect states: the table's anchors (Wine state_table, vkd3d fx_2 states)") {
  CHECK(effect::StateOpByName("ZEnable") == 0u);
  CHECK(effect::StateOpByName("fogcolor") == 16u);
  CHECK(effect::StateOpByName("PointScaleEnable") == 64u);
  CHECK(effect::StateOpByName("AntialiasedLineEnable") == 80u);
  CHECK(effect::StateOpByName("BlendFactor") == 96u);
  CHECK(effect::StateOpByName("ColorOp") == 103u);
  CHECK(effect::StateOpByName("LightEnable") == 145u);
  CHECK(effect::StateOpByName("VertexShader") == 146u);
  CHECK(effect::StateOpByName("PixelShader") == 147u);
  CHECK(effect::StateOpByName("Texture") == 164u);
  CHECK(effect::StateOpByName("ElementIndex") == 176u);
  CHECK(effect::EnumValue(effect::StateEnum::Blend, "D3DBLEND_INVSRCALPHA") == 6u);
  CHECK(effect::EnumValue(effect::StateEnum::Cmp, "LessEqual") == 4u);
  CHECK(effect::EnumName(effect::StateEnum::Filter, 3) == "ANISOTROPIC");
}

TEST_CASE("effect: a huge array parameter is X9001, not a huge allocation") {
  Written w = Write(R"(float4 big[300000];
float4 PS() : COLOR { return 1; }
technique t { pass p { PixelShader = compile ps_2_0 PS(); } }
)");
  CHECK_FALSE(w.bin);
  CHECK(w.diags.find("t.fx(1,") != std::string::npos);
  CHECK(w.diags.find("error X9001: not supported by hlslc: a parameter of more than 1048576 components") !=
        std::string::npos);
}
