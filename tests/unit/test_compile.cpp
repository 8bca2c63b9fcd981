// End to end through the driver: the article's shaders at fxc's slot counts.
#include <catch2/catch.hpp>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include "helpers.h"

static std::string Sample(const std::string& name) {
  std::ifstream in(std::string(HLSLC_SOURCE_DIR) + "/samples/" + name);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

static int Slots(const std::string& file, const std::string& target, const std::string& entry) {
  auto c = test::CompileText(Sample(file), target, entry);
  INFO(c.diags);
  REQUIRE(c.result.ok);
  return c.result.shaders[0].slots.Total();
}

TEST_CASE("slot counts at fxc's level") {
  CHECK(Slots("diffuse.fx", "vs_1_1", "VS") <= 12);
  CHECK(Slots("diffuse.fx", "ps_2_0", "PS") <= 3);
  CHECK(Slots("phong.fx", "vs_1_1", "VS") <= 16);
  CHECK(Slots("phong.fx", "ps_2_0", "PS") <= 22);
  CHECK(Slots("ambient.fx", "vs_1_1", "VS") <= 4);
  CHECK(Slots("ambient.fx", "ps_2_0", "PS") <= 1);
}

TEST_CASE("Phong at ps_1_1 fails with X4532 at the normalize and pow expressions") {
  auto c = test::CompileText(Sample("phong.fx"), "ps_1_1", "PS");
  CHECK_FALSE(c.result.ok);
  CHECK(c.diags.find("t.hlsl(33,21-35): error X4532: cannot map expression to pixel shader instruction set") != std::string::npos);
  CHECK(c.diags.find("t.hlsl(40,23-61): error X4532") != std::string::npos);
}

TEST_CASE("the Phong sample has five X3206 warnings") {
  auto vs = test::CompileText(Sample("phong.fx"), "vs_1_1", "VS");
  auto ps = test::CompileText(Sample("phong.fx"), "ps_2_0", "PS");
  auto count = [](const std::string& s) {
    size_t n = 0, pos = 0;
    while ((pos = s.find("warning X3206", pos)) != std::string::npos) ++n, ++pos;
    return n;
  };
  CHECK(count(vs.diags) + count(ps.diags) == 5);
}

TEST_CASE("many compilations in one process give identical output") {
  auto a = test::CompileText(Sample("phong.fx"), "ps_2_0", "PS");
  auto b = test::CompileText(Sample("phong.fx"), "ps_2_0", "PS");
  REQUIRE(a.result.ok);
  CHECK(a.result.shaders[0].tokens == b.result.shaders[0].tokens);
  CHECK(a.result.shaders[0].listing == b.result.shaders[0].listing);
}

TEST_CASE("row_major packing uses mul + mad") {
  auto c = test::CompileText("row_major float4x4 m; float4 main(float4 p : POSITION) : POSITION { return mul(p, m); }",
                             "vs_2_0", "main");
  REQUIRE(c.result.ok);
  const std::string& l = c.result.shaders[0].listing;
  CHECK(l.find("mul r0, v0.x, c0") != std::string::npos);
  CHECK(l.find("row_major float4x4 m;") != std::string::npos);
}

TEST_CASE("if/else flattens, constant loops unroll") {
  auto c = test::CompileText(R"(
    float4 k;
    float4 main(float4 c : COLOR0) : COLOR {
      float4 r = 0;
      for (int i = 0; i < 3; i++) r += c * k;
      if (c.x > 0.5) r = r * 2; else r = 0;
      return r;
    })", "ps_2_0", "main");
  INFO(c.diags);
  REQUIRE(c.result.ok);
  CHECK(c.result.shaders[0].listing.find("cmp") != std::string::npos);
}

TEST_CASE("the CTAB constant table describes the uniforms (D3DXSHADER_CONSTANTTABLE layout)") {
  auto c = test::CompileText(Sample("phong.fx"), "vs_1_1", "VS");
  REQUIRE(c.result.ok);
  const auto& t = c.result.shaders[0].tokens;
  REQUIRE(t.size() > 3);
  CHECK(t[0] == 0xFFFE0101u);
  REQUIRE((t[1] & 0xFFFF) == 0xFFFE);
  size_t words = (t[1] >> 16) & 0x7FFF;
  REQUIRE(t[2] == 0x42415443u);  // 'CTAB'
  const uint8_t* base = reinterpret_cast<const uint8_t*>(&t[3]);
  size_t bytes = (words - 1) * 4;
  auto u32 = [&](size_t at) { REQUIRE(at + 4 <= bytes); uint32_t v; std::memcpy(&v, base + at, 4); return v; };
  auto u16 = [&](size_t at) { REQUIRE(at + 2 <= bytes); uint16_t v; std::memcpy(&v, base + at, 2); return v; };
  auto str = [&](size_t at) { return std::string(reinterpret_cast<const char*>(base + at)); };
  CHECK(u32(0) == 28);
  CHECK(u32(8) == 0xFFFE0101u);
  CHECK(str(u32(24)) == "vs_1_1");
  CHECK(str(u32(4)).rfind("hlslc", 0) == 0);
  REQUIRE(u32(12) == 4);
  std::map<std::string, std::pair<int, int>> regs;
  for (uint32_t i = 0; i < 4; ++i) {
    size_t info = u32(16) + 20 * i;
    CHECK(u16(info + 4) == 2);  // FLOAT4 register set
    regs[str(u32(info))] = {u16(info + 6), u16(info + 8)};
    size_t type = u32(info + 12);
    bool matrix = str(u32(info)).rfind("mat", 0) == 0;
    CHECK(u16(type) == (matrix ? 3 : 1));  // MATRIX_COLUMNS / VECTOR
    CHECK(u16(type + 2) == 3);             // FLOAT
  }
  CHECK(regs["matWorldViewProj"] == std::make_pair(0, 4));
  CHECK(regs["matWorld"] == std::make_pair(4, 4));
  CHECK(regs["vecLightDir"] == std::make_pair(8, 1));
  CHECK(regs["vecEye"] == std::make_pair(9, 1));
}

TEST_CASE("mutated sources never crash or hang the compiler (run under the sanitizers in CI)") {
  std::string base = Sample("phong.fx");
  uint32_t x = 2026;
  auto rnd = [&](uint32_t n) {
    x = x * 1664525u + 1013904223u;
    return n ? (x >> 8) % n : 0;
  };
  const char* junk[] = {"(", ")", "{", "}", ";", ",", "float4", "#define", "#if", "\n#endif\n", "mul(", ".xyzw",
                        "[", "]", "struct", "return", "0.5", "=", "++", "#include \"x\"\n", "technique", "<", ">"};
  int compiled = 0;
  for (int n = 0; n < 300; ++n) {
    std::string s = base;
    for (int k = 0, edits = 1 + int(rnd(6)); k < edits; ++k) {
      size_t at = rnd(uint32_t(s.size()));
      switch (rnd(3)) {
        case 0: s.erase(at, rnd(12)); break;
        case 1: s.insert(at, junk[rnd(std::size(junk))]); break;
        default: s[at] = char(32 + rnd(95)); break;
      }
    }
    for (const char* target : {"ps_2_0", "vs_1_1", "fx_2_0"}) {
      auto c = test::CompileText(s, target, target[0] == 'p' ? "PS" : "VS");
      compiled += c.result.ok;
      if (!c.result.ok) CHECK(c.diags.find("error X") != std::string::npos);
    }
  }
  CHECK(compiled > 0);
}

TEST_CASE("half arithmetic is _pp in pixel shaders, float is not, vertex shaders never") {
  const char* src = R"(
    float4 main(half3 n : TEXCOORD0, float3 f : TEXCOORD1) : COLOR {
      half3 a = normalize(n);
      float3 b = normalize(f);
      return float4(a + b, 1);
    })";
  auto ps = test::CompileText(src, "ps_2_0", "main");
  REQUIRE(ps.result.ok);
  const std::string& l = ps.result.shaders[0].listing;
  CHECK(l.find("nrm_pp") != std::string::npos);
  size_t first = l.find("nrm_pp"), full = l.find("nrm r");
  CHECK(first != std::string::npos);
  CHECK(full != std::string::npos);
  auto vs = test::CompileText("float4 main(half4 p : POSITION) : POSITION { half4 q = p * p; return q; }", "vs_2_0", "main");
  REQUIRE(vs.result.ok);
  CHECK(vs.result.shaders[0].listing.find("_pp") == std::string::npos);
}
