// hlslc_trade at the library level: the error metrics against values computed here, variants (scene tables,
// techniques x precision models), the JSON keys, the fp16 error of a known constant shader, plots and heatmaps.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include <unistd.h>

#include "compiler/trade/trade.h"

using namespace hlslc;

namespace {

// A scratch directory per test case, removed at the end.
struct TempDir {
  std::filesystem::path path;
  explicit TempDir(const std::string& name) {
    path = std::filesystem::temp_directory_path() / ("hlslc_trade_" + name + "_" + std::to_string(getpid()));
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  std::string Write(const std::string& file, const std::string& text) const {
    std::ofstream(path / file) << text;
    return (path / file).string();
  }
};

vm::Target Solid(int w, int h, std::array<float, 4> c) {
  vm::Target t;
  t.Resize(w, h, c);
  return t;
}

// Round to the nearest fp16 (s10e5) value, ties to even, normal range (written here, not the VM's code).
double Half(double x) {
  int e;
  double m = std::frexp(x, &e);                  // x = m 2^e, 0.5 <= |m| < 1: 11 significant bits
  return std::ldexp(std::nearbyint(std::ldexp(m, 11)), e - 11);
}

const char* kConstShader = "float4 k;\nfloat4 main() : COLOR { return k * k; }\n";

std::string ConstScene(const std::string& variants) {
  return "quad = true\nsize = [8, 4]\n\n[ps]\nfile = \"k.hlsl\"\nprofile = \"ps_2_0\"\n\n[params]\nk = [0.1, 0.3, 0.7, 1]\n\n" +
         variants;
}

}  // namespace

TEST_CASE("Compare: RGB clamped to [0, 1], alpha ignored, NaN as error 1, pixels off from 1/255") {
  std::string err;
  trade::ErrorStats s;
  vm::Target ref = Solid(2, 2, {0.5f, 0.5f, 0.5f, 1});
  REQUIRE(trade::Compare(ref, ref, s, err));
  CHECK(s.maxAbs == 0);
  CHECK(std::isinf(s.psnrDb));
  CHECK(s.pixelsOff == 0);

  vm::Target img = ref;
  for (int i = 0; i < 4; ++i) img.rgba[size_t(i) * 4 + 3] = 0;  // alpha differs everywhere: does not count
  img.rgba[0] = 0.5f + 2.0f / 255;                             // pixel 0: red two steps off
  img.rgba[4 + 1] = 7.0f;                                      // pixel 1: green over 1, clamps to 1: 0.5 off
  img.rgba[8 + 2] = std::numeric_limits<float>::quiet_NaN();   // pixel 2: NaN: error 1
  img.rgba[12] = 0.5f + 0.5f / 255;                            // pixel 3: half a step: not off
  std::vector<float> per;
  REQUIRE(trade::Compare(ref, img, s, err, &per));
  const double e0 = double(0.5f + 2.0f / 255) - 0.5, e3 = double(0.5f + 0.5f / 255) - 0.5;
  CHECK(s.maxAbs == 1.0);
  CHECK(s.meanAbs == Approx((e0 + 0.5 + 1 + e3) / 12).epsilon(1e-12));
  const double mse = (e0 * e0 + 0.25 + 1 + e3 * e3) / 12;
  CHECK(s.mse == Approx(mse).epsilon(1e-12));
  CHECK(s.psnrDb == Approx(10 * std::log10(1 / mse)).epsilon(1e-12));
  CHECK(s.pixelsOff == 3);
  CHECK(s.nonfinitePixels == 1);
  REQUIRE(per.size() == 4);
  CHECK(per[1] == 0.5f);
  CHECK(std::isnan(per[2]));

  vm::Target small = Solid(1, 2, {0, 0, 0, 1});
  CHECK_FALSE(trade::Compare(ref, small, s, err));
  CHECK(err.find("size") != std::string::npos);
}

TEST_CASE("trade: the fp16 error of a constant shader is the fp16 rounding of k and of k*k") {
  TempDir d("const");
  d.Write("k.hlsl", kConstShader);
  std::string scene = d.Write("k.toml", ConstScene("[[variants]]\nname = \"full\"\nprecision = \"fp32\"\n\n"
                                                   "[[variants]]\nname = \"half\"\nprecision = \"fp16\"\n"));
  trade::Request req;
  req.scenePath = scene;
  req.repeats = 2;
  trade::Report rep;
  std::string err;
  REQUIRE(trade::Run(req, rep, err));
  INFO(err);
  REQUIRE(rep.variants.size() == 2);
  CHECK(rep.reference == "full");
  CHECK(rep.width == 8);
  const trade::VariantResult& full = rep.variants[0];
  const trade::VariantResult& half = rep.variants[1];
  CHECK(full.error.maxAbs == 0);
  CHECK(std::isinf(full.error.psnrDb));
  CHECK(full.psProfile == "ps_2_0");
  CHECK(full.psSlots == 2);  // mul, mov oC0
  CHECK(full.textureFetches == 0);
  // Expected: every channel is fp16(fp16(k)^2) against the float k*k the reference stores.
  double sum = 0, sq = 0, mx = 0;
  for (double k : {0.1, 0.3, 0.7}) {
    double kf = double(float(k));
    double refv = double(float(kf * kf));
    double h = Half(Half(kf) * Half(kf));
    double e = std::fabs(h - refv);
    mx = std::max(mx, e);
    sum += e;
    sq += e * e;
  }
  CHECK(half.error.maxAbs == Approx(mx).epsilon(1e-6));
  CHECK(half.error.meanAbs == Approx(sum / 3).epsilon(1e-6));
  CHECK(half.error.psnrDb == Approx(10 * std::log10(3 / sq)).epsilon(1e-6));
  CHECK(half.error.pixelsOff == 0);  // the largest, 0.7^2, is off by 2.3e-4 < 1/255
  CHECK(half.frameMs > 0);
  // The cheapest has ratio 1 and every ratio is frame_ms over the cheapest's.
  double cheapest = std::min(full.frameMs, half.frameMs);
  CHECK(std::min(full.timeRatio, half.timeRatio) == 1.0);
  CHECK(half.timeRatio == Approx(half.frameMs / cheapest));

  nlohmann::json j = trade::ToJson(rep);
  REQUIRE(j.is_array());
  REQUIRE(j.size() == 2);
  for (const char* key : {"variant", "profiles", "slots", "vs_slots", "ps_slots", "texture_fetches", "frame_ms",
                          "time_ratio", "max_abs_error", "mean_abs_error", "psnr_db", "pixels_off"})
    CHECK(j[0].contains(key));
  CHECK(j[0]["psnr_db"] == "inf");
  CHECK(j[1]["psnr_db"].is_number());
  CHECK(j[0]["slots"] == j[0]["vs_slots"].get<int>() + j[0]["ps_slots"].get<int>());
  CHECK(j[1]["profiles"][1] == "ps_2_0");
  std::string table = trade::FormatTable(rep);
  CHECK(table.find("half") != std::string::npos);
  CHECK(table.find("inf") != std::string::npos);
}

TEST_CASE("trade: variants by default are the effect's techniques x fp32, fp24, fp16, pp") {
  TempDir d("techniques");
  d.Write("e.fx", "float4 c;\nfloat4 VS(float4 p : POSITION) : POSITION { return p; }\n"
                  "float4 A() : COLOR { return c; }\nhalf4 B() : COLOR { return c * 0.5; }\n"
                  "technique TA { pass P0 { VertexShader = compile vs_1_1 VS(); PixelShader = compile ps_2_0 A(); } }\n"
                  "technique TB { pass P0 { VertexShader = compile vs_1_1 VS(); PixelShader = compile ps_2_0 B(); } }\n");
  std::string scene = d.Write("e.toml", "effect = \"e.fx\"\nsize = [4, 4]\n[mesh]\ntype = \"quad\"\n[params]\nc = [0.2, 0.4, 0.6, 1]\n");
  scene::Scene sc;
  std::string err;
  REQUIRE(scene::LoadScene(scene, sc, err));
  std::vector<scene::Variant> vs;
  REQUIRE(trade::ExpandVariants(sc, {}, vs, err));
  std::vector<std::string> names;
  for (auto& v : vs) names.push_back(v.name);
  CHECK(names == std::vector<std::string>{"TA/fp32", "TA/fp24", "TA/fp16", "TA/pp", "TB/fp32", "TB/fp24", "TB/fp16", "TB/pp"});
  trade::Request only;
  only.only = {"TB/pp"};
  REQUIRE(trade::ExpandVariants(sc, only, vs, err));
  REQUIRE(vs.size() == 1);
  CHECK(vs[0].technique == "TB");
  only.only = {"nope"};
  CHECK_FALSE(trade::ExpandVariants(sc, only, vs, err));
  CHECK(err.find("no variant 'nope'") != std::string::npos);
  CHECK(err.find("TA/fp32") != std::string::npos);
}

TEST_CASE("trade: plot and heatmaps") {
  TempDir d("plot");
  d.Write("k.hlsl", kConstShader);
  std::string scene = d.Write("k.toml", ConstScene("[[variants]]\nname = \"full\"\n\n[[variants]]\nname = \"h<&>\"\nprecision = \"fp16\"\n"));
  trade::Request req;
  req.scenePath = scene;
  req.repeats = 1;
  req.keepErrorImages = true;
  trade::Report rep;
  std::string err;
  REQUIRE(trade::Run(req, rep, err));
  std::string svg = trade::PlotSvg(rep);
  CHECK(svg.rfind("<svg", 0) == 0);
  CHECK(svg.find("</svg>") != std::string::npos);
  CHECK(svg.find("h&lt;&amp;&gt;") != std::string::npos);  // labels are escaped
  CHECK(svg.find("<polyline") != std::string::npos);       // the Pareto front
  std::vector<std::pair<std::string, std::string>> files;
  REQUIRE(trade::Heatmaps(rep, d.path.string(), files, err));
  REQUIRE(files.size() == 2);
  CHECK(files[1].first == (d.path / "h___.png").string());
  CHECK(files[0].second.compare(1, 3, "PNG") == 0);
  // The colour scale: 0 black, 1e-6 black, 1e-4 blue, 1e-2 red, 1 white, NaN green.
  CHECK(trade::HeatColour(0) == std::array<float, 3>{0, 0, 0});
  CHECK(trade::HeatColour(1e-4f)[2] == Approx(1.0).margin(1e-5));
  CHECK(trade::HeatColour(1e-2f)[0] == Approx(1.0).margin(1e-5));
  CHECK(trade::HeatColour(1e-2f)[2] == Approx(0.0).margin(1e-5));
  CHECK(trade::HeatColour(1) == std::array<float, 3>{1, 1, 1});
  CHECK(trade::HeatColour(std::numeric_limits<float>::quiet_NaN()) == std::array<float, 3>{0, 1, 0});
  trade::Report noImages = rep;
  noImages.variants[0].errorImage.clear();
  files.clear();
  CHECK_FALSE(trade::Heatmaps(noImages, d.path.string(), files, err));
}

TEST_CASE("trade: sweep specification and knobs") {
  trade::SweepRequest r;
  std::string err;
  REQUIRE(trade::ParseSweep("world_scale=1e-6..1e6:log", r, err));
  CHECK(r.name == "world_scale");
  CHECK(r.lo == 1e-6);
  CHECK(r.hi == 1e6);
  CHECK(r.log);
  REQUIRE(trade::ParseSweep("light_angle=0..90", r, err));
  CHECK_FALSE(r.log);
  CHECK_FALSE(trade::ParseSweep("world_scale=0..10:log", r, err));
  CHECK(err.find("above 0") != std::string::npos);
  CHECK_FALSE(trade::ParseSweep("x=1..", r, err));
  CHECK_FALSE(trade::ParseSweep("x", r, err));
  CHECK_FALSE(trade::ParseSweep("x=a..b", r, err));

  scene::Scene sc;
  sc.params.push_back({"vecLightDir", {0, 0, 1, 0}, "", ""});
  REQUIRE(trade::ApplyKnob(sc, "world_scale", 1000, "vecLightDir", err));
  CHECK(sc.radius == 1000);
  CHECK(sc.eye[2] == Approx(2600));
  CHECK(sc.zNear == Approx(100));
  REQUIRE(trade::ApplyKnob(sc, "camera_distance", 5, "vecLightDir", err));
  CHECK(sc.eye[2] == Approx(5));
  REQUIRE(trade::ApplyKnob(sc, "light_angle", 90, "vecLightDir", err));
  CHECK(sc.params[0].values[0] == Approx(1).margin(1e-6));  // turned from the eye (+z) to the right (+x)
  CHECK(sc.params[0].values[2] == Approx(0).margin(1e-6));
  CHECK(sc.params[0].values[3] == 0);
  CHECK_FALSE(trade::ApplyKnob(sc, "light_angle", 10, "vecLight", err));
  CHECK(err.find("vecLight") != std::string::npos);
  REQUIRE(trade::ApplyKnob(sc, "SpecularPower", 32, "vecLightDir", err));
  CHECK(sc.params.back().name == "SpecularPower");
  CHECK(sc.params.back().values == std::vector<float>{32});
  CHECK_FALSE(trade::ApplyKnob(sc, "world_scale", 0, "vecLightDir", err));
  sc.meshKind = "obj";
  CHECK_FALSE(trade::ApplyKnob(sc, "world_scale", 2, "vecLightDir", err));
  CHECK_FALSE(trade::ApplyKnob(sc, "9lives", 2, "vecLightDir", err));
}
