// Defects of issue 9 at the library level: texture sampling with NaN/inf LODs and coordinates, the step limit
// per invocation (not per draw), array parameters one element per register, parameter defaults of effects, scene
// limits and the scene loader's errors (key and line).
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include <unistd.h>

#include "compiler/scene/scene.h"
#include "vm/isa/assemble.h"
#include "vm/raster/pipeline.h"

using namespace hlslc;

namespace {

vm::Program LoadAsm(const std::string& text) {
  isa::AsmError ae;
  auto prog = isa::Assemble(text, ae);
  INFO(ae.message << " line " << ae.line);
  REQUIRE(prog);
  auto tokens = isa::Encode(*prog);
  std::string err;
  auto p = vm::Load(tokens, err);
  INFO(err);
  REQUIRE(p);
  return *p;
}

// 4x4 base level with a distinct texel (0, 0), then 2x2 and 1x1 levels of constant colours, so the level a sample
// came from can be read off the result.
vm::Texture Chain() {
  vm::Texture t;
  t.width = t.height = 4;
  std::vector<float> l0(4 * 4 * 4, 0.5f);
  l0[0] = 0.1f, l0[1] = 0.2f, l0[2] = 0.3f, l0[3] = 0.4f;  // texel (0, 0)
  t.mips.push_back(l0);
  t.mips.push_back(std::vector<float>(2 * 2 * 4, 0.7f));
  t.mips.push_back(std::vector<float>(4, 0.9f));
  return t;
}

// Runs a ps_3_0 body with c0 = coord (every lane) and sampler s0, v0 = per-lane coordinate `lane(l)`; returns
// oC0 of lane 0.
std::array<float, 4> Run(const std::string& body, std::array<float, 4> coord, const vm::SamplerState& s,
                         std::array<float, 4> (*lane)(int) = nullptr) {
  vm::Program p = LoadAsm("ps_3_0\ndcl_2d s0\ndcl_texcoord v0\n" + body);
  vm::Constants k;
  k.f = {coord};
  std::array<vm::SamplerState, 16> samplers{};
  samplers[0] = s;
  vm::Machine m(p);
  m.SetConstants(&k);
  m.SetSamplers(&samplers);
  if (lane)
    for (int l = 0; l < vm::kLanes; ++l)
      for (int c = 0; c < 4; ++c) m.Reg(vm::File::Input, 0)[size_t(c)][size_t(l)] = lane(l)[size_t(c)];
  REQUIRE(m.Run() == vm::ExecStatus::Ok);
  std::array<float, 4> r;
  for (int c = 0; c < 4; ++c) r[size_t(c)] = m.Reg(vm::File::ColorOut, 0)[size_t(c)][0];
  return r;
}

const float kNaN = std::numeric_limits<float>::quiet_NaN();
const float kInf = std::numeric_limits<float>::infinity();

}  // namespace

TEST_CASE("texture sampling: NaN, infinite and huge LODs select a level of the chain") {
  vm::Texture t = Chain();
  for (vm::Filter mip : {vm::Filter::Linear, vm::Filter::Point}) {
    vm::SamplerState s;
    s.texture = &t;
    s.minFilter = s.magFilter = vm::Filter::Point;
    s.mipFilter = mip;
    INFO("mip filter " << int(mip));
    const std::string texldl = "texldl r0, c0, s0\nmov oC0, r0";
    // NaN LOD: level 0 (texel (1, 1) there is 0.5)
    CHECK(Run(texldl, {0.375f, 0.375f, 0, kNaN}, s)[0] == 0.5f);
    // +inf and huge: the last level; -inf: level 0
    CHECK(Run(texldl, {0.375f, 0.375f, 0, kInf}, s)[0] == 0.9f);
    CHECK(Run(texldl, {0.375f, 0.375f, 0, 5e18f}, s)[0] == 0.9f);
    CHECK(Run(texldl, {0.375f, 0.375f, 0, -kInf}, s)[0] == 0.5f);
    CHECK(Run(texldl, {0.375f, 0.375f, 0, -5e18f}, s)[0] == 0.5f);
    // texldb with a NaN bias: level 0
    CHECK(Run("texldb r0, c0, s0\nmov oC0, r0", {0.375f, 0.375f, 0, kNaN}, s)[0] == 0.5f);
  }
}

TEST_CASE("texture sampling: tex2D(s, uv * 5e18) with a linear mip filter (derivatives overflow the LOD)") {
  vm::Texture t = Chain();
  vm::SamplerState s;
  s.texture = &t;
  s.mipFilter = vm::Filter::Linear;
  // v0 = (x, y) of the lane's pixel in its quad; times c0.x = 5e18: LOD about log2(2e19) = 64, beyond the chain
  auto quadPos = +[](int l) { return std::array<float, 4>{float(l & 1), float((l >> 1) & 1), 0, 1}; };
  auto r = Run("mul r1, v0, c0.x\ntexld r0, r1, s0\nmov oC0, r0", {5e18f, 0, 0, 0}, s, quadPos);
  CHECK(r[0] == Approx(0.9f));
  // and the square of it: inf derivatives
  r = Run("mul r1, v0, c0.x\nmul r1, r1, r1\ntexld r0, r1, s0\nmov oC0, r0", {5e30f, 0, 0, 0}, s, quadPos);
  CHECK(r[0] == Approx(0.9f));
}

TEST_CASE("texture sampling: NaN and infinite coordinates read texel (0, 0) of the level") {
  vm::Texture t = Chain();
  for (vm::Address a : {vm::Address::Wrap, vm::Address::Clamp, vm::Address::Mirror})
    for (vm::Filter f : {vm::Filter::Point, vm::Filter::Linear}) {
      vm::SamplerState s;
      s.texture = &t;
      s.u = s.v = a;
      s.minFilter = s.magFilter = f;
      INFO("address " << int(a) << " filter " << int(f));
      const std::string texldl = "texldl r0, c0, s0\nmov oC0, r0";
      for (std::array<float, 4> c : {std::array<float, 4>{kNaN, 0.375f, 0, 0}, {0.375f, kInf, 0, 0},
                                     {-kInf, -kInf, 0, 0}, {kNaN, kNaN, 0, 0}})
        CHECK(Run(texldl, c, s) == std::array<float, 4>{0.1f, 0.2f, 0.3f, 0.4f});
      // a huge finite coordinate is addressed normally (wrap: 5e18 is a whole number, so u = 0)
      auto huge = Run(texldl, {5e18f, 5e18f, 0, 0}, s);
      for (float x : huge) CHECK(std::isfinite(x));
    }
  // a cube map with a NaN direction: texel (0, 0) of some face, never a crash
  vm::Texture cube;
  cube.width = cube.height = 1;
  cube.faces = 6;
  cube.mips.push_back(std::vector<float>(6 * 4, 0.25f));
  vm::SamplerState s;
  s.texture = &cube;
  vm::Program p = LoadAsm("ps_3_0\ndcl_cube s0\ntexld r0, c0, s0\nmov oC0, r0");
  vm::Constants k;
  k.f = {{kNaN, kInf, -kInf, 0}};
  std::array<vm::SamplerState, 16> samplers{};
  samplers[0] = s;
  vm::Machine m(p);
  m.SetConstants(&k);
  m.SetSamplers(&samplers);
  REQUIRE(m.Run() == vm::ExecStatus::Ok);
  CHECK(m.Reg(vm::File::ColorOut, 0)[0][0] == 0.25f);
}

TEST_CASE("Reset clears the components a program reads before it writes them, in every run") {
  // r0.w is read (mov oC0, r0) before the program writes it (mov r0.w, c0): every run must read 0 there, not the
  // 4 the previous run left; the components written first (xyz) read what was written.
  vm::Program p = LoadAsm("ps_2_0\ndef c0, 1, 2, 3, 4\nmov r0.xyz, c0\nmov oC0, r0\nmov r0.w, c0\nmov oC1, r0");
  vm::Constants k;
  k.f = {{1, 2, 3, 4}};
  vm::Machine m(p);
  m.SetConstants(&k);
  for (int run = 0; run < 3; ++run) {
    m.Reset();
    INFO("run " << run);
    REQUIRE(m.Run() == vm::ExecStatus::Ok);
    for (int l : {0, 37, 63}) {
      const std::array<float, 4> want0{1, 2, 3, 0}, want1{1, 2, 3, 4};
      for (int c = 0; c < 4; ++c) {
        CHECK(m.Reg(vm::File::ColorOut, 0)[size_t(c)][size_t(l)] == want0[size_t(c)]);
        CHECK(m.Reg(vm::File::ColorOut, 1)[size_t(c)][size_t(l)] == want1[size_t(c)]);
      }
    }
  }
}

TEST_CASE("the step limit counts per invocation, not per machine lifetime") {
  vm::Program p = LoadAsm("ps_3_0\ndef c0, 1, 1, 1, 1\ndefi i0, 10, 0, 0, 0\nmov r0, c0\nrep i0\nadd r0, r0, c0\nendrep\nmov oC0, r0");
  vm::Constants k;
  k.f = {{1, 1, 1, 1}};
  k.i = {{10, 0, 0, 0}};
  vm::Machine m(p);
  m.SetConstants(&k);
  m.stepLimit = 30;  // one run takes 23 steps
  for (int run = 0; run < 10; ++run) {
    m.Reset();
    INFO("run " << run);
    REQUIRE(m.Run() == vm::ExecStatus::Ok);
  }
  CHECK(m.stats.instructions == 230);  // the statistics still add up over runs
  m.stepLimit = 20;
  m.Reset();
  CHECK(m.Run() == vm::ExecStatus::StepLimit);
}

TEST_CASE("a draw may execute far more instructions in total than one invocation may") {
  // 128x128 pixels in 256 batches of 64; each batch about 2 x 255 x 40 = 20k steps: 5M in total, over the 4M that
  // the old per-draw count allowed.
  vm::Program vs = LoadAsm("vs_2_0\ndcl_position v0\nmov oPos, v0");
  vm::Program ps = LoadAsm(
      "ps_3_0\ndef c0, 0.0001, 0, 0, 1\ndefi i0, 255, 0, 0, 0\ndefi i1, 40, 0, 0, 0\nmov r0, c0.y\n"
      "rep i0\nrep i1\nadd r0, r0, c0.x\nendrep\nendrep\nmov oC0, r0");
  vm::Mesh mesh = scene::MakeQuad();
  vm::ShaderBinding vb, pb;
  vb.program = &vs;
  pb.program = &ps;
  vm::Target target;
  target.Resize(128, 128, {0, 0, 0, 0});
  vm::DrawStats stats;
  std::string error;
  REQUIRE(vm::Draw(mesh, vb, pb, vm::Cull::None, target, stats, error));
  CHECK(stats.instructions > (uint64_t(1) << 22));
  CHECK(target.rgba[0] == Approx(255 * 40 * 0.0001f).epsilon(1e-3));
}

TEST_CASE("a single invocation over the step limit is an error that names the limit") {
  vm::Program vs = LoadAsm("vs_2_0\ndcl_position v0\nmov oPos, v0");
  // 255^3 iterations: far over 4M steps in one batch
  vm::Program ps = LoadAsm(
      "ps_3_0\ndef c0, 1, 0, 0, 1\ndefi i0, 255, 0, 0, 0\nmov r0, c0.y\n"
      "rep i0\nrep i0\nrep i0\nadd r0, r0, c0.x\nendrep\nendrep\nendrep\nmov oC0, r0");
  vm::Mesh mesh = scene::MakeQuad();
  vm::ShaderBinding vb, pb;
  vb.program = &vs;
  pb.program = &ps;
  vm::Target target;
  target.Resize(2, 2, {0, 0, 0, 0});
  vm::DrawStats stats;
  std::string error;
  CHECK_FALSE(vm::Draw(mesh, vb, pb, vm::Cull::None, target, stats, error));
  CHECK(error == "pixel shader exceeded the step limit (4194304 instructions per pixel)");
}

namespace {

// A scratch folder for scene files of one test case.
struct Scratch {
  std::filesystem::path dir;
  explicit Scratch(const std::string& name) {
    dir = std::filesystem::temp_directory_path() / ("hlslc-unit-scene-" + name + "-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
  }
  ~Scratch() {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
  std::string Write(const std::string& file, const std::string& text) const {
    std::ofstream(dir / file) << text;
    return (dir / file).string();
  }
};

std::string LoadError(const std::string& text) {
  Scratch s("load");
  std::string path = s.Write("s.toml", text);
  scene::Scene sc;
  std::string error;
  CHECK_FALSE(scene::LoadScene(path, sc, error));
  return error.substr(error.find("s.toml"));  // without the folder
}

}  // namespace

TEST_CASE("scene paths: a scene without a directory keeps paths relative") {
  CHECK(scene::ResolvePath("", "ramp.png") == "ramp.png");
  CHECK(scene::ResolvePath("samples", "ramp.png") == "samples/ramp.png");
  CHECK(scene::ResolvePath("samples", "/abs/ramp.png") == "/abs/ramp.png");
  CHECK(scene::ResolvePath("a/b", "../c.fx") == "a/c.fx");
}

TEST_CASE("scene loader: every key error names the key and its line") {
  CHECK(LoadError("effect = \"x.fx\"\nsize = \"big\"\n") == "s.toml(2): error: 'size' must be two positive integers [W, H] (each at most 8192)");
  CHECK(LoadError("effect = \"x.fx\"\n\n[mesh]\nsegment = [4, 4]\n") ==
        "s.toml(4): error: unknown key 'segment' in [mesh] (known: type, segments, radius, size, minor_radius, file)");
  CHECK(LoadError("effect = \"x.fx\"\ncull = \"sideways\"\n") ==
        "s.toml(2): error: 'cull' must be one of \"ccw\", \"cw\", \"none\" (got \"sideways\")");
  CHECK(LoadError("effect = \"x.fx\"\ntechnique = 7\n") == "s.toml(2): error: 'technique' must be a string");
  CHECK(LoadError("effect = \"x.fx\"\n[camera]\neye = [0, 0]\n") == "s.toml(3): error: 'eye' must be 3 numbers [x, y, z]");
  CHECK(LoadError("effect = \"x.fx\"\n[textures.T]\nmin_filter = \"anisotropic\"\n") ==
        "s.toml(3): error: 'min_filter' must be one of \"point\", \"linear\" (got \"anisotropic\")");
  CHECK(LoadError("effect = \"x.fx\"\n[mesh]\nsegments = [100000, 100000]\n") ==
        "s.toml(3): error: 'segments' [100000, 100000] makes 10000200001 vertices, over the limit of 1000000");
}

TEST_CASE("render: limits are errors before anything is allocated") {
  scene::Scene sc;
  sc.ps.file = "unused.hlsl";
  sc.width = sc.height = 8192;
  scene::RenderResult r;
  std::string error;
  CHECK_FALSE(scene::Render(sc, r, error));
  CHECK(error == "error: image size 8192x8192 is over the limit of 16777216 pixels (16 Mpixel, e.g. 4096x4096)");
  CHECK(r.target.rgba.empty());
  sc.width = sc.height = 64;
  sc.segments = {100000, 100000};
  CHECK_FALSE(scene::Render(sc, r, error));
  CHECK(error == "error: mesh segments [100000, 100000] make 10000200001 vertices, over the limit of 1000000");
}

TEST_CASE("render: source defaults, arrays one register per element, register bindings") {
  Scratch s("bind");
  std::string fx = s.Write("a.fx",
                           "float3 Atten = {0.25, 0.5, 0.75};\nfloat3 LightPos[4];\nfloat k = -0.5;\n"
                           "float4 VS(float4 p : POSITION) : POSITION { return p; }\n"
                           "float4 PS() : COLOR { return float4(Atten + LightPos[1] + LightPos[3], k); }\n"
                           "technique T { pass P0 { VertexShader = compile vs_2_0 VS(); PixelShader = compile ps_2_0 PS(); } }\n");
  scene::Scene sc;
  sc.effect = fx;
  sc.meshKind = "quad";
  sc.width = sc.height = 2;
  sc.params.push_back({"LightPos", {0, 0, 0, 0.5f, 0, 0, 0, 0, 0, 0, 0.125f, 0}, "", ""});
  scene::RenderResult r;
  std::string error;
  REQUIRE(scene::Render(sc, r, error));
  CHECK(r.target.rgba[0] == 0.75f);
  CHECK(r.target.rgba[1] == 0.625f);
  CHECK(r.target.rgba[2] == 0.75f);
  CHECK(r.target.rgba[3] == -0.5f);
  sc.params[0].values.pop_back();
  CHECK_FALSE(scene::Render(sc, r, error));
  CHECK(error == "error: parameter 'LightPos' (float3[4]) takes 12 values, got 11");

  std::string ps = s.Write("p.hlsl", "float4 a;\nfloat4 main() : COLOR { return a; }\n");
  scene::Scene q;
  q.ps.file = ps;
  q.ps.entry = "main";
  q.ps.profile = "ps_2_0";
  q.quad = true;
  q.width = q.height = 2;
  q.params.push_back({"c0", {1, 2, 3, 4}, "", ""});
  REQUIRE(scene::Render(q, r, error));
  CHECK(r.target.rgba[2] == 3.f);
}
