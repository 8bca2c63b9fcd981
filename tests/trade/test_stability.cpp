// Stability at the extremes (docs/accuracy.md "Trade-offs"): each case states what must hold, computed here, or
// names the documented D3D9 behaviour (docs/vm.md) it follows. Small images, few renders: CI runs these under ASan.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "compiler/trade/trade.h"

#include <fmt/format.h>
#include <memory>

using namespace hlslc;

namespace {

const vm::Precision kAll[] = {vm::Precision::Fp32, vm::Precision::Fp24, vm::Precision::Fp16, vm::Precision::Pp,
                              vm::Precision::Ref};

struct Dir {
  std::filesystem::path path;
  explicit Dir(const std::string& name) {
    path = std::filesystem::temp_directory_path() / ("hlslc_stab_" + name + "_" + std::to_string(getpid()));
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~Dir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  std::string Write(const std::string& file, const std::string& text) const {
    std::ofstream(path / file) << text;
    return (path / file).string();
  }
};

scene::Scene Load(const std::string& path) {
  scene::Scene sc;
  std::string err;
  bool ok = scene::LoadScene(path, sc, err);
  INFO(err);
  REQUIRE(ok);
  return sc;
}

scene::RenderResult Draw(scene::Scene sc, vm::Precision p) {
  sc.numerics.precision = p;
  scene::RenderResult r;
  std::string err;
  bool ok = scene::Render(sc, r, err);
  INFO(vm::PrecisionName(p) << ": " << err);
  REQUIRE(ok);
  return r;
}

// The Phong sample (samples/trade/phong.fx) at 32x32 with one variant.
std::string PhongScene(const Dir& d, const std::string& technique, const std::string& extra = "") {
  return d.Write("phong.toml", fmt::format(R"(effect = "{}/samples/trade/phong.fx"
technique = "{}"
size = [32, 32]
{}
[mesh]
type = "sphere"
segments = [16, 8]
[params]
matWorldViewProj = "WORLDVIEWPROJECTION"
matWorld = "WORLD"
vecLightDir = [-0.45, 0.55, 0.70, 0]
vecEye = "VIEWPOSITION"
[textures.PowTex]
procedural = "pow_lut"
size = [64, 1]
)", HLSLC_SOURCE_DIR, technique, extra));
}

trade::SweepReport RunSweep(const std::string& scene, const std::string& spec, int steps) {
  trade::SweepRequest req;
  std::string err;
  REQUIRE(trade::ParseSweep(spec, req, err));
  req.scenePath = scene;
  req.steps = steps;
  trade::SweepReport rep;
  bool ok = trade::Sweep(req, rep, err);
  INFO(err);
  REQUIRE(ok);
  return rep;
}

}  // namespace

TEST_CASE("stability: normalize of a zero normal and of a zero light vector is 0 (nrm(0) = 0, docs/vm.md)") {
  Dir d("nrm0");
  d.Write("z.hlsl", "float3 N;\nfloat3 L;\nfloat4 main() : COLOR\n{\n"
                    "    return float4(normalize(N) * 0.5 + 0.5, saturate(dot(normalize(N), normalize(L))));\n}\n");
  scene::Scene sc = Load(d.Write("z.toml", "quad = true\nsize = [4, 4]\n[ps]\nfile = \"z.hlsl\"\n[params]\nN = [0, 0, 0]\nL = [0, 0, 0]\n"));
  for (vm::Precision p : kAll) {
    scene::RenderResult r = Draw(sc, p);
    INFO(vm::PrecisionName(p));
    for (size_t i = 0; i < r.target.rgba.size(); i += 4) {
      CHECK(r.target.rgba[i] == 0.5f);
      CHECK(r.target.rgba[i + 1] == 0.5f);
      CHECK(r.target.rgba[i + 2] == 0.5f);
      CHECK(r.target.rgba[i + 3] == 0.0f);  // N.L of two zero vectors: 0, not NaN
    }
  }
}

TEST_CASE("stability: N.L = 0 leaves exactly the ambient term, within the format's rounding of 0.1") {
  Dir d("ndotl");
  d.Write("d.hlsl", "float3 N;\nfloat3 L;\nfloat4 main() : COLOR\n{\n    float4 ambient = {0.1f, 0.0f, 0.0f, 1.0f};\n"
                    "    return ambient + float4(1, 0, 0, 1) * saturate(dot(normalize(N), normalize(L)));\n}\n");
  scene::Scene sc = Load(d.Write("d.toml", "quad = true\nsize = [4, 4]\n[ps]\nfile = \"d.hlsl\"\n[params]\nN = [0, 0, 3]\nL = [2, 0, 0]\n"));
  // 0.1 rounded to the format: fp16 keeps 11 significant bits (ulp 2^-14 at 0.1), fp24 17 (2^-20), fp32 24.
  const std::pair<vm::Precision, double> bounds[] = {{vm::Precision::Fp32, 0}, {vm::Precision::Fp24, std::ldexp(1.0, -21)},
                                                     {vm::Precision::Fp16, std::ldexp(1.0, -15)}, {vm::Precision::Ref, 0}};
  for (auto [p, bound] : bounds) {
    scene::RenderResult r = Draw(sc, p);
    INFO(vm::PrecisionName(p));
    CHECK(std::fabs(double(r.target.rgba[0]) - double(0.1f)) <= bound);
    CHECK(r.target.rgba[1] == 0);
    CHECK(r.target.rgba[3] == 1);
  }
}

TEST_CASE("stability: specular exponent 0 gives pow(x, 0) = 1 everywhere, x = 0 included (exp(0 * log 0))") {
  Dir d("exp0");
  scene::Scene sc = Load(PhongScene(d, "Uniform"));
  sc.params.push_back({"SpecularPower", {0}, "", ""});
  for (vm::Precision p : kAll) {
    scene::RenderResult r = Draw(sc, p);
    INFO(vm::PrecisionName(p));
    int64_t sphere = 0;
    for (size_t i = 0; i < r.target.depth.size(); ++i) {
      if (r.target.depth[i] >= 1) continue;  // background
      ++sphere;
      // ambient + diffuse * diff + 1 >= 1 in every channel (the colour target is not saturated: compare clamped)
      for (size_t c = 0; c < 3; ++c) CHECK(std::min(r.target.rgba[i * 4 + c], 1.0f) == 1.0f);
    }
    CHECK(sphere > 300);
  }
}

TEST_CASE("stability: specular exponents 1 and 1000: finite everywhere; errors within the stated bounds") {
  Dir d("exp");
  std::string scene = PhongScene(d, "Uniform");
  trade::SweepReport one = RunSweep(scene, "SpecularPower=1..1", 2);
  trade::SweepReport big = RunSweep(scene, "SpecularPower=1000..1000", 2);
  for (size_t p = 0; p < one.precisions.size(); ++p) {
    INFO(vm::PrecisionName(one.precisions[p]));
    REQUIRE(one.cells[0][p].ok);
    REQUIRE(big.cells[0][p].ok);
    CHECK(one.cells[0][p].error.nonfinitePixels == 0);
    CHECK(big.cells[0][p].error.nonfinitePixels == 0);
  }
  // [fp32, fp24, fp16, pp]. fp32: float against double, a few ulps of pow (exp/log) per pixel. fp24 (17
  // significant bits): R.V carries 2^-17 relative error, x^n multiplies it by n, so 1000 * 2^-17 = 0.0076 at
  // the highlight's peak. fp16 (11 bits): 1000 * 2^-11 = 0.49: an exponent of 1000 is beyond fp16. pp: the
  // Uniform technique is float, so pp is fp32.
  const double bound1[] = {1e-5, 1.0 / 255, 4.0 / 255, 1e-5};
  const double bound1000[] = {1e-4, 0.0077, 0.5, 1e-4};
  for (size_t p = 0; p < 4; ++p) {
    INFO(vm::PrecisionName(one.precisions[p]) << " n=1 " << one.cells[0][p].error.maxAbs << " n=1000 "
                                              << big.cells[0][p].error.maxAbs);
    CHECK(one.cells[0][p].error.maxAbs <= bound1[p]);
    CHECK(big.cells[0][p].error.maxAbs <= bound1000[p]);
  }
}

TEST_CASE("stability: world coordinates from 1e-6 to 1e6: scale: fp32 and fp24 hold, fp16 overflows; offset: fp24 loses the view vector long before fp32") {
  Dir d("world");
  std::string scene = PhongScene(d, "WorldView");
  trade::SweepReport r = RunSweep(scene, "world_scale=1e-6..1e6:log", 7);
  REQUIRE(r.precisions.size() == 4);
  for (size_t i = 0; i < r.values.size(); ++i) {
    INFO("world_scale " << r.values[i]);
    REQUIRE(r.cells[i][0].ok);
    CHECK(r.cells[i][0].error.maxAbs <= 1e-5);            // fp32: scale-free over the whole range
    CHECK(r.cells[i][1].error.maxAbs <= 1.0 / 255);       // fp24: range to 2^64, so scale-free here too
    CHECK(r.cells[i][3].error.maxAbs == r.cells[i][0].error.maxAbs);  // pp = fp32 for float shaders
  }
  // fp16 tops out at 65504: with the eye 2.6e5 away the view vector overflows and the highlight is lost.
  CHECK(r.cells.back()[2].error.maxAbs > 0.5);
  // The object and the camera moved to (d, d, d): eye - position cancels. The interpolated position and the eye
  // are floats whose difference fp32 gets exactly (Sterbenz); fp24 keeps 17 significant bits, so its ulp at d is
  // 2^(floor(log2 d) - 16): 0.001 at d = 100 (0.04% of |V| = 2.6, under 2/255 at exponent 8), 0.125 at d = 1e4
  // (5% of V: the highlight moves). fp16's ulp at 100 is already 0.06.
  trade::SweepReport off = RunSweep(scene, "world_offset=1..1e6:log", 7);
  for (size_t i = 0; i < off.values.size(); ++i) {
    INFO("world_offset " << off.values[i] << ": fp32 " << off.cells[i][0].error.maxAbs << " fp24 "
                         << off.cells[i][1].error.maxAbs << " fp16 " << off.cells[i][2].error.maxAbs);
    REQUIRE(off.cells[i][0].ok);
    CHECK(off.cells[i][0].error.maxAbs <= 1e-5);
    CHECK(off.cells[i][0].error.nonfinitePixels == 0);
    if (off.values[i] <= 100) CHECK(off.cells[i][1].error.maxAbs < 2.0 / 255);
    if (off.values[i] >= 1e4) CHECK(off.cells[i][1].error.maxAbs > 2.0 / 255);
    if (off.values[i] >= 100) CHECK(off.cells[i][2].error.maxAbs > 2.0 / 255);
  }
}

TEST_CASE("stability: the eye at the surface: vertices with w near 0 and triangles crossing the near plane") {
  Dir d("near");
  std::string scene = PhongScene(d, "PerPixel", "cull = \"none\"");
  trade::SweepReport r = RunSweep(scene, "camera_distance=0.95..1.15", 5);
  for (size_t i = 0; i < r.values.size(); ++i)
    for (size_t p = 0; p < r.precisions.size(); ++p) {
      INFO("camera_distance " << r.values[i] << " " << vm::PrecisionName(r.precisions[p]) << " " << r.cells[i][p].failure);
      REQUIRE(r.cells[i][p].ok);
      CHECK(r.cells[i][p].error.nonfinitePixels == 0);
    }
  // The clipped picture is the same picture in every precision up to the pixel shader's rounding.
  for (size_t i = 0; i < r.values.size(); ++i) CHECK(r.cells[i][0].error.maxAbs <= 1e-5);
  scene::Scene sc = Load(scene);
  REQUIRE(trade::ApplyKnob(sc, "camera_distance", 1.0, "", *std::make_unique<std::string>()));
  scene::RenderResult at = Draw(sc, vm::Precision::Fp32);
  CHECK(at.stats.clipped > 0);
  CHECK(at.stats.pixels > 0);
}

TEST_CASE("stability: degenerate triangles draw nothing") {
  Dir d("degenerate");
  d.Write("n.hlsl", "float4 VS(float4 p : POSITION, float3 n : NORMAL, out float3 c : TEXCOORD0) : POSITION\n"
                    "{\n    c = n;\n    return p;\n}\nfloat4 PS(float3 c : TEXCOORD0) : COLOR { return float4(c, 1); }\n");
  // One real triangle, one with three collinear points, one with a repeated vertex (clip space, w = 1).
  const std::string good = "v -0.5 -0.5 0.5\nv 0 0.5 0.5\nv 0.5 -0.5 0.5\n";
  const std::string bad = "v -0.9 -0.9 0.5\nv 0 0 0.5\nv 0.9 0.9 0.5\nv 0.2 -0.8 0.5\nv 0.2 -0.8 0.5\nv 0.8 0.2 0.5\n";
  d.Write("good.obj", good + "vn 0 0 1\nf 1//1 2//1 3//1\n");
  d.Write("all.obj", good + bad + "vn 0 0 1\nf 1//1 2//1 3//1\nf 4//1 5//1 6//1\nf 7//1 8//1 9//1\n");
  const std::string common = "size = [32, 32]\ncull = \"none\"\n[vs]\nfile = \"n.hlsl\"\nentry = \"VS\"\n[ps]\nfile = \"n.hlsl\"\n"
                             "entry = \"PS\"\n[mesh]\ntype = \"obj\"\n";
  scene::RenderResult g = Draw(Load(d.Write("g.toml", common + "file = \"good.obj\"\n")), vm::Precision::Fp24);
  scene::RenderResult a = Draw(Load(d.Write("a.toml", common + "file = \"all.obj\"\n")), vm::Precision::Fp24);
  CHECK(g.stats.pixels > 50);
  CHECK(a.stats.pixels == g.stats.pixels);
  CHECK(a.target.rgba == g.target.rgba);
}

TEST_CASE("stability: depth precision: 1e-3 apart at 2.6 resolves, 1e-7 apart is a documented tie (float z/w)") {
  Dir d("depth");
  d.Write("n.hlsl", "float4x4 wvp;\nfloat4 VS(float4 p : POSITION, float3 n : NORMAL, out float3 c : TEXCOORD0) : POSITION\n"
                    "{\n    c = n;\n    return mul(p, wvp);\n}\nfloat4 PS(float3 c : TEXCOORD0) : COLOR { return float4(c, 1); }\n");
  // Two triangles facing the camera: the far, larger one (red normal) first, the near one (blue) inside it.
  auto obj = [&](double gap) {
    return fmt::format("v -1.5 -1.5 {0}\nv 0 1.5 {0}\nv 1.5 -1.5 {0}\nv -1 -1 0\nv 0 1 0\nv 1 -1 0\nvn 1 0 0\nvn 0 0 1\n"
                       "f 1//1 3//1 2//1\nf 4//2 6//2 5//2\n", -gap);
  };
  const std::string common = "size = [16, 16]\ncull = \"none\"\n[vs]\nfile = \"n.hlsl\"\nentry = \"VS\"\n[ps]\nfile = \"n.hlsl\"\n"
                             "entry = \"PS\"\n[params]\nwvp = \"WORLDVIEWPROJECTION\"\n[mesh]\ntype = \"obj\"\n";
  // d(z/w)/dz = f n / ((f - n) z^2) = 0.1 / 2.6^2 ~ 0.0148 per unit: a gap of 1e-3 is 1.5e-5 in depth, 250 ulps of
  // float near 1; a gap of 1e-7 is 1.5e-9, under one ulp (6e-8): the two depths round to the same float or
  // adjacent ones, and the LESS test keeps whichever came first where they tie.
  d.Write("wide.obj", obj(1e-3));
  d.Write("tie.obj", obj(1e-7));
  d.Write("near.obj", "v -1 -1 0\nv 0 1 0\nv 1 -1 0\nvn 0 0 1\nf 1//1 3//1 2//1\n");
  scene::RenderResult alone = Draw(Load(d.Write("n.toml", common + "file = \"near.obj\"\n")), vm::Precision::Fp32);
  for (vm::Precision p : {vm::Precision::Fp32, vm::Precision::Fp16}) {
    scene::RenderResult w = Draw(Load(d.Write("w.toml", common + "file = \"wide.obj\"\n")), p);
    scene::RenderResult t = Draw(Load(d.Write("t.toml", common + "file = \"tie.obj\"\n")), p);
    int covered = 0, nearWins = 0, eitherTie = 0;
    for (size_t i = 0; i < w.target.depth.size(); ++i) {
      if (alone.target.depth[i] >= 1) continue;  // where the near triangle covers
      ++covered;
      // a constant normal interpolates to within an ulp of itself: blue 1 and red 0, or the other way round
      nearWins += w.target.rgba[i * 4 + 2] > 0.999f && w.target.rgba[i * 4] < 1e-6f;
      bool red = t.target.rgba[i * 4] > 0.999f && t.target.rgba[i * 4 + 2] < 1e-6f;
      bool blue = t.target.rgba[i * 4 + 2] > 0.999f && t.target.rgba[i * 4] < 1e-6f;
      eitherTie += red != blue;
    }
    INFO(vm::PrecisionName(p));
    CHECK(covered > 20);
    CHECK(nearWins == covered);   // depth is the rasteriser's float, whatever the pixel shader's precision
    CHECK(eitherTie == covered);  // a tie gives one of the two colours, never a blend or NaN
  }
}
