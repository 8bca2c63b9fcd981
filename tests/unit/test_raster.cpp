// Texture sampling modes, derivatives and the pipeline's primitive handling, against values computed by hand.
#include <catch2/catch.hpp>

#include "vm/isa/assemble.h"
#include "vm/raster/pipeline.h"
#include "vm/raster/raster.h"

using namespace hlslc;

namespace {

vm::Program Load(const std::string& text) {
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

// A 2x2 texture with four distinct texels and its 1x1 mip (their average).
vm::Texture Quad2x2() {
  vm::Texture t;
  t.width = t.height = 2;
  t.mips.push_back({0, 0, 0, 1, 1, 0, 0, 1, 0, 1, 0, 1, 0, 0, 1, 1});
  t.mips.push_back({0.25f, 0.25f, 0.25f, 1});
  return t;
}

// Runs a ps_3_0 body with c0 = coord, one sampler, and returns oC0 of lane 0.
std::array<float, 4> Sample(const std::string& body, std::array<float, 4> coord, const vm::SamplerState& s) {
  vm::Program p = Load("ps_3_0\ndcl_2d s0\n" + body);
  vm::Constants k;
  k.f = {coord};
  for (auto& [r, v] : p.defs) {
    if (k.f.size() <= size_t(r)) k.f.resize(size_t(r) + 1);
    k.f[size_t(r)] = v;
  }
  std::array<vm::SamplerState, 16> samplers{};
  samplers[0] = s;
  vm::Machine m(p);
  m.SetConstants(&k);
  m.SetSamplers(&samplers);
  REQUIRE(m.Run() == vm::ExecStatus::Ok);
  std::array<float, 4> r;
  for (int c = 0; c < 4; ++c) r[size_t(c)] = m.Reg(vm::File::ColorOut, 0)[size_t(c)][0];
  return r;
}

}  // namespace

TEST_CASE("point sampling with wrap, clamp and mirror addressing") {
  vm::Texture t = Quad2x2();
  vm::SamplerState s;
  s.texture = &t;
  s.minFilter = s.magFilter = vm::Filter::Point;
  auto at = [&](float u, float v, vm::Address a) {
    s.u = s.v = a;
    return Sample("texldl r0, c0, s0\nmov oC0, r0", {u, v, 0, 0}, s);
  };
  CHECK(at(0.25f, 0.25f, vm::Address::Wrap) == std::array<float, 4>{0, 0, 0, 1});
  CHECK(at(0.75f, 0.25f, vm::Address::Wrap) == std::array<float, 4>{1, 0, 0, 1});
  CHECK(at(1.75f, 0.25f, vm::Address::Wrap) == std::array<float, 4>{1, 0, 0, 1});    // wraps to 0.75
  CHECK(at(1.75f, 0.25f, vm::Address::Clamp) == std::array<float, 4>{1, 0, 0, 1});   // clamps to the edge texel
  CHECK(at(1.25f, 0.25f, vm::Address::Mirror) == std::array<float, 4>{1, 0, 0, 1});  // mirrors to 0.75
  CHECK(at(-0.25f, 0.25f, vm::Address::Mirror) == std::array<float, 4>{0, 0, 0, 1}); // mirrors to 0.25
  CHECK(at(0.25f, 0.75f, vm::Address::Wrap) == std::array<float, 4>{0, 1, 0, 1});
}

TEST_CASE("bilinear filtering, explicit LOD, bias and projection") {
  vm::Texture t = Quad2x2();
  vm::SamplerState s;
  s.texture = &t;
  s.u = s.v = vm::Address::Clamp;
  // the centre of the 2x2 texture is the average of all four texels
  auto centre = Sample("texldl r0, c0, s0\nmov oC0, r0", {0.5f, 0.5f, 0, 0}, s);
  for (int c = 0; c < 3; ++c) CHECK(centre[size_t(c)] == Approx(0.25f));
  // halfway between texel (0,0) and (1,0): red 0.5
  auto half = Sample("texldl r0, c0, s0\nmov oC0, r0", {0.5f, 0.25f, 0, 0}, s);
  CHECK(half[0] == Approx(0.5f));
  CHECK(half[1] == Approx(0.0f));
  // texldl with lod 1 reads the 1x1 mip
  s.mipFilter = vm::Filter::Point;
  auto mip = Sample("texldl r0, c0, s0\nmov oC0, r0", {0.25f, 0.25f, 0, 1}, s);
  CHECK(mip[0] == Approx(0.25f));
  // texldp divides by w: (0.5, 0.5) / 2 = texel (0,0) centre
  s.minFilter = s.magFilter = vm::Filter::Point;
  s.mipFilter = vm::Filter::None;
  auto proj = Sample("texldp r0, c0, s0\nmov oC0, r0", {0.5f, 0.5f, 0, 2}, s);
  CHECK(proj == std::array<float, 4>{0, 0, 0, 1});
  // texldb: the bias adds to the LOD from the quad's derivatives; constant coordinates have none (LOD -inf), so
  // even a bias of 8 stays on the base level
  s.mipFilter = vm::Filter::Point;
  auto bias = Sample("texldb r0, c0, s0\nmov oC0, r0", {0.75f, 0.25f, 0, 8}, s);
  CHECK(bias[0] == Approx(1.0f));
  // texldd with explicit gradients of a whole texture per pixel: lod 1
  auto grad = Sample("def c1, 1, 0, 0, 0\ndef c2, 0, 1, 0, 0\ntexldd r0, c0, s0, c1, c2\nmov oC0, r0", {0.75f, 0.25f, 0, 0}, s);
  CHECK(grad[0] == Approx(0.25f));
}

TEST_CASE("volume textures: point and trilinear filtering, w addressing, 3D mip levels") {
  // 2x2x2 texels: red = x, green = y, blue = z of the texel; level 1 (1x1x1) is their mean
  vm::Texture t;
  t.width = t.height = t.depth = 2;
  std::vector<float> l0;
  for (int z = 0; z < 2; ++z)
    for (int y = 0; y < 2; ++y)
      for (int x = 0; x < 2; ++x) l0.insert(l0.end(), {float(x), float(y), float(z), 1});
  t.mips = {l0, {0.5f, 0.5f, 0.5f, 1}};
  vm::SamplerState s;
  s.texture = &t;
  s.minFilter = s.magFilter = vm::Filter::Point;
  s.u = s.v = s.w = vm::Address::Clamp;
  auto texel = Sample("texldl r0, c0, s0\nmov oC0, r0", {0.75f, 0.25f, 0.75f, 0}, s);
  CHECK(texel == std::array<float, 4>{1, 0, 1, 1});
  s.w = vm::Address::Wrap;  // w = 1.25 wraps to 0.25: the z = 0 slice
  auto wrapped = Sample("texldl r0, c0, s0\nmov oC0, r0", {0.25f, 0.75f, 1.25f, 0}, s);
  CHECK(wrapped == std::array<float, 4>{0, 1, 0, 1});
  // trilinear: (0.5, 0.5, 0.375) is halfway in x and y, a quarter from slice 0 to slice 1 (centres 0.25, 0.75)
  s.minFilter = s.magFilter = vm::Filter::Linear;
  s.w = vm::Address::Clamp;
  auto lin = Sample("texldl r0, c0, s0\nmov oC0, r0", {0.5f, 0.5f, 0.375f, 0}, s);
  CHECK(lin[0] == Approx(0.5f));
  CHECK(lin[1] == Approx(0.5f));
  CHECK(lin[2] == Approx(0.25f));
  // level 1 is the mean: a w gradient of the whole texture a pixel (2 texels: lod 1) selects it, u and v still
  s.mipFilter = vm::Filter::Point;
  auto grad = Sample("def c1, 0, 0, 1, 0\ndef c2, 0, 0, 0, 0\ntexldd r0, c0, s0, c1, c2\nmov oC0, r0", {0.75f, 0.75f, 0.75f, 0}, s);
  CHECK(grad[0] == Approx(0.5f));
  CHECK(grad[2] == Approx(0.5f));
}

TEST_CASE("dsx and dsy read the 2x2 quad") {
  vm::Program p = Load("ps_3_0\ndcl_texcoord v0\ndsx r0, v0\ndsy r1, v0\nadd oC0, r0, r1");
  vm::Machine m(p);
  vm::Constants k;
  m.SetConstants(&k);
  // lanes 0..3 are the quad (x, y), (x+1, y), (x, y+1), (x+1, y+1): v0.x = 3x + 10y
  for (int l = 0; l < vm::kLanes; ++l) {
    int q = l & 3;
    m.Reg(vm::File::Input, 0)[0][size_t(l)] = float(3 * (q & 1) + 10 * (q >> 1));
  }
  REQUIRE(m.Run() == vm::ExecStatus::Ok);
  CHECK(m.Reg(vm::File::ColorOut, 0)[0][0] == 13.f);  // d/dx 3 + d/dy 10
  CHECK(m.Reg(vm::File::ColorOut, 0)[0][5] == 13.f);
}

TEST_CASE("triangle strips, culling and the top-left rule on a 4x4 target") {
  vm::Program vs = Load("vs_2_0\ndcl_position v0\nmov oPos, v0");
  vm::Program ps = Load("ps_2_0\ndef c0, 1, 0.5, 0.25, 1\nmov oC0, c0");
  vm::Mesh mesh;
  vm::Attribute pos{isa::DclUsage::Position, 0, {}};
  // a strip covering the screen: (-1,1) (1,1) (-1,-1) (1,-1); the first triangle is clockwise on screen
  pos.data = {{-1, 1, 0.5f, 1}, {1, 1, 0.5f, 1}, {-1, -1, 0.5f, 1}, {1, -1, 0.5f, 1}};
  mesh.attributes = {pos};
  mesh.indices = {0, 1, 2, 3};
  mesh.topology = vm::Topology::TriangleStrip;
  vm::ShaderBinding vb, pb;
  vb.program = &vs;
  pb.program = &ps;
  vm::Target target;
  target.Resize(4, 4, {0, 0, 0, 0});
  vm::DrawStats stats;
  std::string error;
  REQUIRE(vm::Draw(mesh, vb, pb, vm::Cull::CCW, target, stats, error));
  CHECK(stats.triangles == 2);
  CHECK(stats.culled == 0);
  CHECK(stats.pixels == 16);  // every pixel exactly once: shared edges are not drawn twice
  CHECK(target.rgba[0] == 1.f);
  CHECK(target.depth[5] == Approx(0.5f));
  // the same strip culled as clockwise
  vm::Target t2;
  t2.Resize(4, 4, {0, 0, 0, 0});
  vm::DrawStats s2;
  REQUIRE(vm::Draw(mesh, vb, pb, vm::Cull::CW, t2, s2, error));
  CHECK(s2.culled == 2);
  CHECK(s2.pixels == 0);
}

TEST_CASE("near-plane clipping keeps what is in front of the camera") {
  vm::Program vs = Load("vs_2_0\ndcl_position v0\nmov oPos, v0");
  vm::Program ps = Load("ps_2_0\ndef c0, 1, 1, 1, 1\nmov oC0, c0");
  vm::Mesh mesh;
  vm::Attribute pos{isa::DclUsage::Position, 0, {}};
  // one vertex behind the near plane (z < 0): the triangle is clipped, not dropped, and nothing crashes at w -> 0
  pos.data = {{-1, 1, 0.5f, 1}, {1, 1, -0.5f, 1e-9f}, {-1, -1, 0.5f, 1}};
  mesh.attributes = {pos};
  mesh.indices = {0, 1, 2};
  vm::ShaderBinding vb, pb;
  vb.program = &vs;
  pb.program = &ps;
  vm::Target target;
  target.Resize(8, 8, {0, 0, 0, 0});
  vm::DrawStats stats;
  std::string error;
  REQUIRE(vm::Draw(mesh, vb, pb, vm::Cull::None, target, stats, error));
  CHECK(stats.clipped == 1);
  CHECK(stats.pixels > 0);
}

namespace {

// Draws a full-screen quad whose vertex shader writes oT0 = c0 (the same at every vertex) with the given ps_2_0
// program; returns the target.
vm::Target DrawConstantVarying(const std::string& psText, std::array<float, 4> t0, vm::DrawStats& stats) {
  vm::Program vs = Load("vs_2_0\ndcl_position v0\nmov oPos, v0\nmov oT0, c0");
  vm::Program ps = Load(psText);
  vm::Mesh mesh;
  vm::Attribute pos{isa::DclUsage::Position, 0, {}};
  pos.data = {{-1, 1, 0.5f, 1}, {1, 1, 0.5f, 1}, {-1, -1, 0.5f, 1}, {1, -1, 0.5f, 1}};
  mesh.attributes = {pos};
  mesh.indices = {0, 1, 2, 3};
  mesh.topology = vm::Topology::TriangleStrip;
  vm::ShaderBinding vb, pb;
  vb.program = &vs;
  vb.constants.f = {t0};
  pb.program = &ps;
  for (auto& [r, v] : ps.defs) {
    if (pb.constants.f.size() <= size_t(r)) pb.constants.f.resize(size_t(r) + 1);
    pb.constants.f[size_t(r)] = v;
  }
  vm::Target target;
  target.Resize(4, 4, {9, 9, 9, 9});
  std::string error;
  REQUIRE(vm::Draw(mesh, vb, pb, vm::Cull::None, target, stats, error));
  return target;
}

}  // namespace

// The rasteriser interpolates only the input components the pixel shader reads (vm/raster/pipeline.cpp
// InputReads); these read them through a swizzle, write masks, dp3 and a copy that texkill tests.
TEST_CASE("the components a pixel shader reads are interpolated, through swizzles, masks and texkill") {
  const std::array<float, 4> t0 = {0.5f, 0.25f, 2.0f, -4.0f};
  vm::DrawStats stats;
  // a reversed swizzle: every component read, each into another
  vm::Target a = DrawConstantVarying("ps_2_0\ndcl t0\nmov oC0, t0.wzyx", t0, stats);
  CHECK(stats.pixels == 16);
  CHECK(a.rgba[0] == Approx(-4.0f));
  CHECK(a.rgba[1] == Approx(2.0f));
  CHECK(a.rgba[2] == Approx(0.25f));
  CHECK(a.rgba[3] == Approx(0.5f));
  // dp3 reads .xyz (0.5 + 0.25 + 2 = 2.75); a masked mov reads the selectors of its written components only:
  // r0.y = t0.w = -4, r0.z = the z selector of .yxzw = t0.z = 2, r0.w = t0.x = 0.5
  vm::DrawStats s2;
  vm::Target b = DrawConstantVarying(
      "ps_2_0\ndef c0, 1, 1, 1, 0\ndcl t0\ndp3 r0, t0, c0\nmov r0.y, t0.w\nmov r0.z, t0.yxzw\nmov r0.w, t0.x\n"
      "mov oC0, r0",
      t0, s2);
  CHECK(b.rgba[5 * 4 + 0] == Approx(2.75f));
  CHECK(b.rgba[5 * 4 + 1] == Approx(-4.0f));
  CHECK(b.rgba[5 * 4 + 2] == Approx(2.0f));
  CHECK(b.rgba[5 * 4 + 3] == Approx(0.5f));
  // texkill of a full copy: t0.w < 0 kills every pixel, nothing is written
  vm::DrawStats s3;
  vm::Target c = DrawConstantVarying("ps_2_0\ndef c0, 1, 1, 1, 1\ndcl t0\nmov r0, t0\ntexkill r0\nmov oC0, c0", t0, s3);
  CHECK(s3.pixels == 0);
  CHECK(c.rgba[0] == 9.0f);
  // texkill of the input register itself (ps_2_0 allows texkill t0; the loader once rejected it as a write)
  vm::DrawStats s4;
  vm::Target d = DrawConstantVarying("ps_2_0\ndef c0, 1, 1, 1, 1\ndcl t0\ntexkill t0\nmov oC0, c0", t0, s4);
  CHECK(s4.pixels == 0);
  CHECK(d.rgba[0] == 9.0f);
}

// DrawOptions::clear clears each tile as the draw rasterises it: the same pixels as Target::Resize's clear before
// the draw, on a 70x66 target (two tiles each way, the second ones partial) with a rectangle that crosses the
// tile boundaries: screen x from 10.5 to 68.5 and y from 20.5 to past the bottom (pixel centres are integers),
// so columns 11..68 of rows 21..65 are drawn and everything else keeps the clear.
TEST_CASE("a clearing draw gives the pixels of a clear before the draw, also when the draw fails") {
  const int W = 70, H = 66;
  const float left = 10.5f / 35 - 1, right = 68.5f / 35 - 1, top = 1 - 20.5f / 33, bottom = 1 - 70.0f / 33;
  vm::Program vs = Load("vs_2_0\ndcl_position v0\nmov oPos, v0");
  vm::Program ps = Load("ps_2_0\ndef c0, 1, 0.5, 0.25, 1\nmov oC0, c0");
  vm::Mesh mesh;
  vm::Attribute pos{isa::DclUsage::Position, 0, {}};
  pos.data = {{left, top, 0.5f, 1}, {right, top, 0.5f, 1}, {left, bottom, 0.5f, 1}, {right, bottom, 0.5f, 1}};
  mesh.attributes = {pos};
  mesh.indices = {0, 1, 2, 3};
  mesh.topology = vm::Topology::TriangleStrip;
  vm::ShaderBinding vb, pb;
  vb.program = &vs;
  pb.program = &ps;
  const std::array<float, 4> clear = {0.25f, 0.5f, 0.75f, 0.125f};
  for (int threads : {1, 2}) {
    INFO("threads " << threads);
    vm::DrawOptions o;
    o.threads = threads;
    o.clear = clear;
    vm::Target target;
    target.Resize(W, H, {7, 7, 7, 7});  // what the clear replaces
    for (float& d : target.depth) d = 0.25f;  // in front of the rectangle: the clear must reset it
    vm::DrawStats stats;
    std::string error;
    REQUIRE(vm::Draw(mesh, vb, pb, vm::Cull::None, target, stats, error, o));
    CHECK(stats.pixels == uint64_t(58 * 45));
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        const bool in = x >= 11 && x <= 68 && y >= 21 && y <= 65;
        const size_t at = size_t(y * W + x);
        const std::array<float, 4> want = in ? std::array<float, 4>{1, 0.5f, 0.25f, 1} : clear;
        INFO("pixel " << x << ", " << y);
        for (size_t c = 0; c < 4; ++c) REQUIRE(target.rgba[at * 4 + c] == want[c]);
        if (in)
          REQUIRE(target.depth[at] == Approx(0.5f));
        else
          REQUIRE(target.depth[at] == 1.0f);
      }
    // the same draw after Target::Resize's clear: the same bits
    vm::Target eager;
    eager.Resize(W, H, clear);
    vm::DrawStats s2;
    vm::DrawOptions plain;
    plain.threads = threads;
    REQUIRE(vm::Draw(mesh, vb, pb, vm::Cull::None, eager, s2, error, plain));
    CHECK(eager.rgba == target.rgba);
    CHECK(eager.depth == target.depth);
    // a clearing draw that fails (a pixel shader over the step limit) leaves every pixel cleared
    vm::Program slow = Load(
        "ps_3_0\ndef c0, 1, 0, 0, 1\ndefi i0, 255, 0, 0, 0\nmov r0, c0.y\n"
        "rep i0\nrep i0\nrep i0\nadd r0, r0, c0.x\nendrep\nendrep\nendrep\nmov oC0, r0");
    vm::ShaderBinding sb;
    sb.program = &slow;
    vm::DrawStats s3;
    CHECK_FALSE(vm::Draw(mesh, vb, sb, vm::Cull::None, target, s3, error, o));
    for (size_t i = 0; i < target.depth.size(); ++i) {
      REQUIRE(target.depth[i] == 1.0f);
      for (size_t c = 0; c < 4; ++c) REQUIRE(target.rgba[i * 4 + c] == clear[c]);
    }
  }
}

// A mesh big enough that every stage takes the threads (vertex batches, the setup runs and their bins, the
// tiles): a 128x64-cell grid over the whole viewport (8385 vertices, 16384 triangles in 8 setup runs) with
// z = 0.45 (x - 0.3 y) + 0.005 (w = 1), so the near plane z = 0 cuts cells diagonally and the clipped polygons'
// varyings (kept by each setup run apart from the projected vertices) are interpolated too. t0 = (x, y, 0.5, 1)
// is the colour: right of the plane (x - 0.3 y > -1/90) each pixel has its clip-space x and y, left of it the
// clear colour. 1, 2 and 3 threads, twice each into the same target (the second frame in the kept buffers), give
// the same bits and statistics.
TEST_CASE("a big clipped mesh draws the same bits on every thread count") {
  const int W = 200, H = 130, GX = 128, GY = 64;
  vm::Program vs = Load("vs_2_0\ndcl_position v0\ndcl_texcoord v1\nmov oPos, v0\nmov oT0, v1");
  vm::Program ps = Load("ps_2_0\ndcl t0\nmov oC0, t0");
  vm::Mesh mesh;
  vm::Attribute pos{isa::DclUsage::Position, 0, {}}, uv{isa::DclUsage::TexCoord, 0, {}};
  for (int j = 0; j <= GY; ++j)
    for (int i = 0; i <= GX; ++i) {
      const float x = -1 + 2 * float(i) / GX, y = -1 + 2 * float(j) / GY;
      pos.data.push_back({x, y, 0.45f * (x - 0.3f * y) + 0.005f, 1});
      uv.data.push_back({x, y, 0.5f, 1});
    }
  for (int j = 0; j < GY; ++j)
    for (int i = 0; i < GX; ++i) {
      const uint32_t v = uint32_t(j * (GX + 1) + i), r = uint32_t(GX + 1);
      mesh.indices.insert(mesh.indices.end(), {v, v + 1, v + r + 1, v, v + r + 1, v + r});
    }
  mesh.attributes = {pos, uv};
  vm::ShaderBinding vb, pb;
  vb.program = &vs;
  pb.program = &ps;
  const std::array<float, 4> clear = {-9, -9, -9, -9};
  vm::Target first;
  vm::DrawStats firstStats;
  for (int threads : {1, 2, 3}) {
    vm::Target target;
    for (int frame = 0; frame < 2; ++frame) {
      INFO("threads " << threads << " frame " << frame);
      vm::DrawOptions o;
      o.threads = threads;
      o.clear = clear;
      target.SetSize(W, H);
      vm::DrawStats stats;
      std::string error;
      REQUIRE(vm::Draw(mesh, vb, pb, vm::Cull::None, target, stats, error, o));
      CHECK(stats.vertices == uint64_t((GX + 1) * (GY + 1)));
      CHECK(stats.triangles == uint64_t(2 * GX * GY));
      CHECK(stats.clipped > 0);
      if (threads == 1 && frame == 0) {
        first = target;
        firstStats = stats;
        // against the plane, away from it by a margin (a pixel is 0.01 in x): the pixels within 0.025 of the plane
        // on its right are the clipped polygons' (the cells that cross it)
        int drawn = 0, cleared = 0, nearPlane = 0;
        for (int py = 0; py < H; ++py)
          for (int px = 0; px < W; ++px) {
            const float x = 2.f * float(px) / W - 1, y = 1 - 2.f * float(py) / H;
            const float* c = &target.rgba[size_t(py * W + px) * 4];
            INFO("pixel " << px << ", " << py);
            if (x - 0.3f * y > -1.f / 90 + 0.012f) {
              ++drawn;
              nearPlane += x - 0.3f * y < -1.f / 90 + 0.025f;
              REQUIRE(c[0] == Approx(x).margin(1e-4));
              REQUIRE(c[1] == Approx(y).margin(1e-4));
              REQUIRE(c[2] == Approx(0.5f));
            } else if (x - 0.3f * y < -1.f / 90 - 0.03f) {
              ++cleared;
              REQUIRE(c[0] == -9.f);
              REQUIRE(target.depth[size_t(py * W + px)] == 1.f);
            }
          }
        CHECK(drawn > W * H / 3);
        CHECK(nearPlane > H);
        CHECK(cleared > W * H / 3);
        continue;
      }
      CHECK(target.rgba == first.rgba);
      CHECK(target.depth == first.depth);
      CHECK(stats.pixels == firstStats.pixels);
      CHECK(stats.quads == firstStats.quads);
      CHECK(stats.instructions == firstStats.instructions);
      CHECK(stats.clipped == firstStats.clipped);
      CHECK(stats.culled == firstStats.culled);
    }
  }
}

// The draw's thread pool (vm/raster/raster.h, internal): every item of every run is done exactly once, whether
// or not the pool threads wake in time to join a run, over many runs in a row (each its own generation).
TEST_CASE("the draw's thread pool runs every item once per run") {
  vm::raster::ThreadPool pool;
  std::vector<int> hits(1000);
  for (int run = 0; run < 300; ++run) {
    const int threads = 1 + run % 3;
    vm::raster::ParallelFor(pool, threads, hits.size(), [&](size_t i) { ++hits[i]; });
  }
  for (int h : hits) REQUIRE(h == 300);
}

namespace {

// Draws a kN x kN grid of clip-space points (each cell cut into two triangles) on a 64x64 target, every triangle
// with its own three vertices (the same positions as its neighbours') and a z below the one drawn before it, so
// that a pixel covered twice passes the depth test twice: returns the depth passes.
uint64_t GridPasses(const std::vector<std::array<float, 2>>& grid, int kN) {
  vm::Program vs = Load("vs_2_0\ndcl_position v0\nmov oPos, v0");
  vm::Program ps = Load("ps_2_0\ndef c0, 1, 0.5, 0.25, 1\nmov oC0, c0");
  vm::Mesh mesh;
  vm::Attribute pos{isa::DclUsage::Position, 0, {}};
  int tri = 0;
  auto add = [&](int a, int b, int c) {
    const float z = 0.9f - 0.004f * float(tri++);
    for (int k : {a, b, c}) {
      mesh.indices.push_back(uint32_t(pos.data.size()));
      pos.data.push_back({grid[size_t(k)][0], grid[size_t(k)][1], z, 1});
    }
  };
  for (int j = 0; j + 1 < kN; ++j)
    for (int i = 0; i + 1 < kN; ++i) {
      const int v = j * kN + i;
      add(v, v + 1, v + kN + 1);
      add(v, v + kN + 1, v + kN);
    }
  mesh.attributes = {pos};
  vm::ShaderBinding vb, pb;
  vb.program = &vs;
  pb.program = &ps;
  vm::Target target;
  target.Resize(64, 64, {0, 0, 0, 0});
  vm::DrawStats stats;
  std::string error;
  REQUIRE(vm::Draw(mesh, vb, pb, vm::Cull::None, target, stats, error));
  CHECK(stats.triangles == uint64_t(2 * (kN - 1) * (kN - 1)));
  return stats.pixels;
}

}  // namespace

TEST_CASE("coverage is watertight: triangulations of the whole target cover every pixel exactly once") {
  // Both grids reach beyond the viewport on every side (the outer edges touch no pixel centre), so exactly the
  // 64 * 64 pixels are covered once each when no shared edge covers a pixel twice or leaves it out.
  // Aligned: points every 8 pixels from screen -8 to 72 (clip x = X / 32 - 1, exact), so the horizontal, vertical
  // and diagonal edges run through pixel centres: the top-left rule decides every one of those pixels.
  std::vector<std::array<float, 2>> aligned;
  for (int j = 0; j < 11; ++j)
    for (int i = 0; i < 11; ++i) aligned.push_back({float(8 * i - 8) / 32 - 1, float(8 * j - 8) / 32 - 1});
  CHECK(GridPasses(aligned, 11) == 64 * 64);
  // Jittered: 10x10 points over [-1.5, 1.5]^2, the interior ones moved by up to 0.3 of a cell both ways (a fixed
  // pseudo-random sequence: screen coordinates with many mantissa bits, whose edge functions round).
  constexpr int kN = 10;
  std::vector<std::array<float, 2>> jittered;
  uint32_t seed = 12345;
  auto jitter = [&] {
    seed = seed * 1664525u + 1013904223u;
    return (float(seed >> 8) / float(1u << 24) - 0.5f) * 0.6f;
  };
  const float cell = 3.0f / float(kN - 1);
  for (int j = 0; j < kN; ++j)
    for (int i = 0; i < kN; ++i) {
      float x = -1.5f + cell * float(i), y = -1.5f + cell * float(j);
      if (i > 0 && i < kN - 1) x += jitter() * cell;
      if (j > 0 && j < kN - 1) y += jitter() * cell;
      jittered.push_back({x, y});
    }
  CHECK(GridPasses(jittered, kN) == 64 * 64);
}
