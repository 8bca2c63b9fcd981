// hlslc render: scenes and quick command-line renders on the virtual GPU.
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <optional>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "compiler/scene/scene.h"
#include "compiler/support/files.h"
#include "compiler/tool/commands.h"
#ifdef HLSLC_HAVE_JIT
#include "vm/jit/jit.h"
#endif

namespace hlslc::tool {

namespace {

constexpr const char* kUsage =
    "usage: hlslc render scene.toml -o out.png|out.pfm [options]\n"
    "       hlslc render --ps file[:entry] [-T ps_2_0] [--vs file[:entry] --vs-profile vs_2_0] [--quad] -o out.png [options]\n"
    "\n"
    "  -o FILE              the image: .png (8-bit RGB) or .pfm (float RGB); extra render targets go to\n"
    "                       FILE.oC1.png ...; required unless --probe or --stats is given\n"
    "  --ps FILE[:ENTRY]    pixel shader: HLSL source (entry default main) or bytecode (.bin .fxo .vso .pso .cso)\n"
    "  -T PROFILE           the pixel shader's profile (default ps_2_0)\n"
    "  --vs FILE[:ENTRY]    vertex shader (without it: a pass-through one for the quad)\n"
    "  --vs-profile PROFILE the vertex shader's profile (default vs_2_0)\n"
    "  --quad               draw a full-screen quad\n"
    "  --size WxH           the image size (scenes: their size; else 256x256)\n"
    "  --const NAME=V,...   bind a parameter by constant-table name, or by register (c0=1,2,3,4, i0=..., b0=1)\n"
    "  --const NAME=SEM     bind a standard semantic (WORLDVIEWPROJECTION, VIEWPOSITION, ...)\n"
    "  --texture NAME=KIND[,STATE=V...]  a 64x64 checker|normalmap|cube|constant|gradient|levels texture, a 32^3\n"
    "                       volume, or FILE.png, for a sampler or texture parameter; NAME may be a sampler register\n"
    "                       (s0=checker) for bytecode without a constant table. States: min=, mag=, mip=\n"
    "                       point|linear|none, address=wrap|clamp|mirror (e.g. s=levels,mip=point)\n"
    "  --probe X,Y          print the pixel as JSON: {\"x\":X,\"y\":Y,\"rgba\":[r,g,b,a]} (NaN and inf as \"nan\", \"inf\", \"-inf\")\n"
    "  --stats              print draw statistics as JSON (\"modeled\": what the render simulated)\n"
    "  --precision MODEL    the pixel shader's precision: fp32 (default) fp24 fp16 pp ref (docs/vm.md)\n"
    "  --math MODE          operation accuracy: exact (default) or d3d9 (the least the D3D9 docs allow)\n"
    "  --zero-times-inf R   0 * inf in mul/mad/dp/lrp: nan (IEEE, default) or zero (D3D9-era hardware)\n"
    "  --jit                run the shaders with the LLVM JIT (builds with -DHLSLC_JIT=ON; fp32 only: other\n"
    "                       models, and ps_1_x, run on the interpreter, with a note)\n"
    "  --jit-check          render with the interpreter and with the JIT and compare every bit of the targets;\n"
    "                       prints {\"jit_identical\":true|false,...} as JSON, exit 1 when they differ\n"
    "  --threads T          rasterizer threads (default 1; 0: one per hardware thread); the image is the same\n"
    "                       bits for every count\n"
    "  --bench N            draw the frame N times after one compile and print one JSON line: frame_ms (median),\n"
    "                       frame_ms_min, fragments (pixels shaded per frame), ns_per_fragment, frames, threads,\n"
    "                       width, height (-o, --probe and --stats still work on the last frame)\n"
    "  --help               this text\n"
    "Scene files and limits: docs/scenes.md.\n";

bool Numbers(const std::string& s, std::vector<float>& v) {
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    float f = std::strtof(item.c_str(), &end);
    if (item.empty() || end != item.c_str() + item.size()) return false;
    v.push_back(f);
  }
  return !v.empty();
}

// A probe's JSON (nlohmann-json with float numbers, so a value prints as the shortest text that reads back as
// the same float). JSON has no NaN or infinity: they print as the strings "nan", "inf" and "-inf".
using FloatJson = nlohmann::basic_json<nlohmann::ordered_map, std::vector, std::string, bool, std::int64_t, std::uint64_t, float>;
FloatJson JsonNumber(float f) {
  if (std::isnan(f)) return "nan";
  if (std::isinf(f)) return f > 0 ? "inf" : "-inf";
  return f;
}

// What the render simulated, for --stats: the precision of each stage, the math mode and the 0 * inf rule,
// then only the pipeline features the draw used.
nlohmann::ordered_json Modeled(const vm::Numerics& n, const vm::DrawStats& s) {
  nlohmann::ordered_json m = nlohmann::ordered_json::array();
  m.push_back(fmt::format("precision {} (pixel shader), {} (vertex shader)", vm::PrecisionName(s.psPrecision),
                          vm::PrecisionName(s.vsPrecision)));
  m.push_back(fmt::format("math {}", vm::MathModeName(n.math)));
  m.push_back(fmt::format("0*inf {}", vm::ZeroTimesInfName(n.zeroTimesInf)));
  if (s.depthTested) m.push_back("depth test (less)");
  if (s.derivatives) m.push_back("derivatives (2x2 quads)");
  if (s.filtered) m.push_back("texture filtering");
  return m;
}

// --bench: the frame times of the render (compile excluded) as one JSON line.
nlohmann::ordered_json BenchJson(const scene::RenderResult& r, int threads) {
  std::vector<double> ms;
  for (double s : r.frameSeconds) ms.push_back(s * 1000);
  std::sort(ms.begin(), ms.end());
  double median = ms.empty() ? 0 : (ms.size() % 2 ? ms[ms.size() / 2] : (ms[ms.size() / 2 - 1] + ms[ms.size() / 2]) / 2);
  nlohmann::ordered_json j;
  j["frames"] = ms.size();
  j["threads"] = threads == 0 ? int(std::max(1u, std::thread::hardware_concurrency())) : threads;
  j["width"] = r.target.width;
  j["height"] = r.target.height;
  j["fragments"] = r.stats.pixels;
  j["triangles"] = r.stats.triangles;
  j["frame_ms"] = median;
  j["frame_ms_min"] = ms.empty() ? 0 : ms.front();
  j["ns_per_fragment"] = r.stats.pixels ? median * 1e6 / double(r.stats.pixels) : 0.0;
  return j;
}

bool EndsWith(const std::string& s, const char* suffix) {
  size_t n = std::strlen(suffix);
  return s.size() > n && s.compare(s.size() - n, n, suffix) == 0;
}

#ifdef HLSLC_HAVE_JIT
// --jit-check: the same render on the interpreter and on the JIT; every float of every target compared by its bits.
int JitCheck(const scene::Scene& sc, vm::jit::Engine& engine) {
  scene::Scene jitted = sc;
  jitted.engine = &engine;
  scene::RenderResult a, b;
  std::string error;
  if (!scene::Render(sc, a, error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 1;
  }
  if (!scene::Render(jitted, b, error)) {
    std::fprintf(stderr, "hlslc render: --jit-check: the JIT's render failed: %s\n", error.c_str());
    return 1;
  }
  uint64_t differ = 0, compared = 0, nanPayload = 0;
  auto cmp = [&](const std::vector<float>& x, const std::vector<float>& y) {
    if (x.size() != y.size()) {
      differ += std::max(x.size(), y.size());
      return;
    }
    compared += x.size();
    // NaN against NaN counts as the same whatever its sign and payload (docs/vm.md "JIT": which NaN an addition
    // of two NaNs returns depends on the operand order the C++ compiler or LLVM chose)
    for (size_t i = 0; i < x.size(); ++i)
      if (std::memcmp(&x[i], &y[i], sizeof(float)) != 0) {
        if (std::isnan(x[i]) && std::isnan(y[i])) ++nanPayload;
        else ++differ;
      }
  };
  cmp(a.target.rgba, b.target.rgba);
  cmp(a.target.depth, b.target.depth);
  for (size_t t = 0; t < a.target.extra.size(); ++t) cmp(a.target.extra[t], b.target.extra[t]);
  bool same = differ == 0 && a.stats.instructions == b.stats.instructions && a.stats.pixels == b.stats.pixels;
  nlohmann::ordered_json j;
  j["jit_identical"] = same;
  j["floats"] = compared;
  j["differing"] = differ;
  j["nan_payloads_differing"] = nanPayload;
  j["instructions"] = {a.stats.instructions, b.stats.instructions};
  j["jit_programs"] = engine.prepared;
  j["jit_fragment_stages"] = engine.fragmentStages;  // draws x threads that ran the fused fragment stage
  j["interpreter_programs"] = engine.fallbacks;
  std::printf("%s\n", j.dump().c_str());
  return same ? 0 : 1;
}
#endif

}  // namespace

// hlslc render scene.toml -o out.png
// hlslc render --ps file[:entry] [-T ps_2_0] [--vs file[:entry]] [--vs-profile vs_2_0] [--quad] [--size WxH]
//              [--const c0=1,2,3,4] [--const name=...] [--texture name=checker] [--probe X,Y]... [--stats]
//              -o out.png|out.pfm
int Render(const std::vector<std::string>& args) {
  scene::Scene sc;
  std::string scenePath, out;
  std::vector<std::pair<int, int>> probes;
  bool stats = false, haveSize = false, jit = false, jitCheck = false;
  int bench = 0, threads = 1;
  int w = 0, h = 0;
  auto split = [](const std::string& v, scene::ShaderSource& s) {
    size_t c = v.rfind(':');
    s.file = c == std::string::npos ? v : v.substr(0, c);
    s.entry = c == std::string::npos ? "main" : v.substr(c + 1);
  };
  sc.ps.profile = "ps_2_0";
  sc.vs.profile = "vs_2_0";
  std::vector<scene::Param> consts;
  std::vector<scene::TextureDesc> textures;
  std::optional<vm::Precision> precision;
  std::optional<vm::MathMode> math;
  std::optional<vm::ZeroTimesInf> zeroInf;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h" || a == "/?") {
      std::fputs(kUsage, stdout);
      return 0;
    }
  }
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) {
        std::fprintf(stderr, "hlslc render: '%s' needs a value\n", a.c_str());
        std::exit(2);
      }
      return args[++i];
    };
    if (a == "-o") out = value();
    else if (a == "--ps") split(value(), sc.ps);
    else if (a == "--vs") split(value(), sc.vs);
    else if (a == "-T" || a == "/T" || a == "--ps-profile") sc.ps.profile = value();
    else if (a == "--vs-profile") sc.vs.profile = value();
    else if (a == "--quad") sc.quad = true;
    else if (a == "--stats") stats = true;
    else if (a == "--jit") jit = true;
    else if (a == "--jit-check") jitCheck = true;
    else if (a == "--precision") {
      std::string v = value();
      if (!(precision = vm::ParsePrecision(v))) {
        std::fprintf(stderr, "hlslc render: --precision takes fp32, fp24, fp16, pp or ref, not '%s'\n", v.c_str());
        return 2;
      }
    } else if (a == "--math") {
      std::string v = value();
      if (!(math = vm::ParseMathMode(v))) {
        std::fprintf(stderr, "hlslc render: --math takes exact or d3d9, not '%s'\n", v.c_str());
        return 2;
      }
    } else if (a == "--zero-times-inf") {
      std::string v = value();
      if (!(zeroInf = vm::ParseZeroTimesInf(v))) {
        std::fprintf(stderr, "hlslc render: --zero-times-inf takes nan or zero, not '%s'\n", v.c_str());
        return 2;
      }
    }
    else if (a == "--bench" || a == "--threads") {
      std::string v = value();
      char* end = nullptr;
      errno = 0;
      long n = std::strtol(v.c_str(), &end, 10);
      long lo = a == "--bench" ? 1 : 0;
      if (v.empty() || *end || errno || n < lo || n > 100000) {
        std::fprintf(stderr, "hlslc render: %s takes an integer from %ld to 100000, not '%s'\n", a.c_str(), lo, v.c_str());
        return 2;
      }
      (a == "--bench" ? bench : threads) = int(n);
    } else if (a == "--size") {
      std::string v = value();
      char x = 0, rest = 0;
      if (std::sscanf(v.c_str(), "%d%c%d%c", &w, &x, &h, &rest) != 3 || x != 'x' || w <= 0 || h <= 0) {
        std::fprintf(stderr, "hlslc render: --size takes WxH (positive integers, e.g. 640x480), not '%s'\n", v.c_str());
        return 2;
      }
      haveSize = true;
    } else if (a == "--const") {
      std::string v = value();
      size_t eq = v.find('=');
      scene::Param p;
      std::string rhs = eq == std::string::npos ? "" : v.substr(eq + 1);
      if (eq != std::string::npos) p.name = v.substr(0, eq);
      // numbers (nan and inf included), else a semantic name
      bool numbers = Numbers(rhs, p.values);
      if (!numbers) p.values.clear();
      if (!numbers && !rhs.empty() && std::isalpha(static_cast<unsigned char>(rhs[0])) &&
          std::all_of(rhs.begin(), rhs.end(), [](char ch) { return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_'; }))
        p.semantic = rhs;
      if (p.name.empty() || (!numbers && p.semantic.empty())) {
        std::fprintf(stderr, "hlslc render: --const takes NAME=v0,v1,... (numbers) or NAME=SEMANTIC, not '%s'\n", v.c_str());
        return 2;
      }
      consts.push_back(p);
    } else if (a == "--texture") {
      // --texture NAME=checker|normalmap|cube|constant|file.png
      std::string v = value();
      size_t eq = v.find('=');
      if (eq == std::string::npos || eq == 0) {
        std::fprintf(stderr, "hlslc render: --texture takes NAME=checker|normalmap|cube|constant|FILE.png\n");
        return 2;
      }
      scene::TextureDesc t;
      t.name = v.substr(0, eq);
      std::string kind = v.substr(eq + 1);
      // ,min=point,mag=point,mip=point,address=clamp: the sampler states a scene's [textures.X] can set
      for (size_t comma = kind.rfind(','); comma != std::string::npos; comma = kind.rfind(',')) {
        std::string st = kind.substr(comma + 1), key = st.substr(0, st.find('=')), val;
        if (st.find('=') != std::string::npos) val = st.substr(st.find('=') + 1);
        kind.resize(comma);
        if (key == "min") t.minFilter = val;
        else if (key == "mag") t.magFilter = val;
        else if (key == "mip") t.mipFilter = val;
        else if (key == "address") t.addressU = t.addressV = val;
        else {
          std::fprintf(stderr, "hlslc render: --texture state '%s': min=, mag=, mip= or address=\n", st.c_str());
          return 2;
        }
      }
      if (EndsWith(kind, ".png")) t.file = kind;
      else t.procedural = kind;
      t.width = t.height = 64;
      textures.push_back(t);
    } else if (a == "--probe") {
      int x, y;
      char rest = 0;
      if (std::sscanf(value().c_str(), "%d,%d%c", &x, &y, &rest) != 2) {
        std::fprintf(stderr, "hlslc render: --probe takes X,Y\n");
        return 2;
      }
      probes.push_back({x, y});
    } else if (!a.empty() && a[0] == '-') {
      std::fprintf(stderr, "hlslc render: unknown option '%s' (hlslc render --help lists them)\n", a.c_str());
      return 2;
    } else if (scenePath.empty()) {
      scenePath = a;
    } else {
      std::fprintf(stderr, "hlslc render: more than one scene file\n");
      return 2;
    }
  }
  if (scenePath.empty() && sc.ps.file.empty()) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  std::error_code ec;
  if (!out.empty() && std::filesystem::is_directory(out, ec)) {
    std::fprintf(stderr, "error: cannot write '%s': %s\n", out.c_str(), std::strerror(EISDIR));
    return 1;
  }
  if (!out.empty() && !EndsWith(out, ".png") && !EndsWith(out, ".pfm")) {
    std::fprintf(stderr, "error: cannot write '%s': the image must be a .png or a .pfm file\n", out.c_str());
    return 1;
  }
  std::string error;
  if (!scenePath.empty()) {
    if (!scene::LoadScene(scenePath, sc, error)) {
      std::fprintf(stderr, "%s\n", error.c_str());
      return 1;
    }
  }
  if (haveSize) {
    sc.width = w;
    sc.height = h;
  }
  if (precision) sc.numerics.precision = *precision;
  if (math) sc.numerics.math = *math;
  if (zeroInf) sc.numerics.zeroTimesInf = *zeroInf;
  for (auto& c : consts) sc.params.push_back(c);
  for (auto& t : textures) sc.textures.push_back(t);
  sc.threads = threads;
  sc.frames = std::max(1, bench);
#ifdef HLSLC_HAVE_JIT
  std::unique_ptr<vm::jit::Engine> engine;
  if (jit || jitCheck) {
    engine = vm::jit::Engine::Create(error);
    if (!engine) {
      std::fprintf(stderr, "hlslc render: --jit: %s\n", error.c_str());
      return 1;
    }
  }
  if (jitCheck) return JitCheck(sc, *engine);
  if (jit) sc.engine = engine.get();
#else
  if (jit || jitCheck) {
    std::fprintf(stderr, "hlslc render: %s: this hlslc was built without the JIT (configure with -DHLSLC_JIT=ON; "
                         "needs llvm-19-dev; docs/vm.md \"JIT\")\n", jit ? "--jit" : "--jit-check");
    return 2;
  }
#endif
  scene::RenderResult r;
  bool ok = scene::Render(sc, r, error);
#ifdef HLSLC_HAVE_JIT
  if (engine)
    for (const std::string& f : engine->fallbacks) std::fprintf(stderr, "hlslc render: --jit: the %s\n", f.c_str());
#endif
  std::fputs(r.diagnostics.c_str(), stderr);
  if (!ok) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 1;
  }
  if (out.empty() && probes.empty() && !stats && !bench) {
    std::fprintf(stderr, "error: no output: give -o out.png (or --probe X,Y / --stats)\n");
    return 1;
  }
  for (auto [x, y] : probes)
    if (x < 0 || y < 0 || x >= r.target.width || y >= r.target.height) {
      std::fprintf(stderr, "error: probe %d,%d is outside the %dx%d target\n", x, y, r.target.width, r.target.height);
      return 1;
    }
  std::vector<std::pair<std::string, std::string>> files;
  if (!out.empty()) {
    files = scene::EncodeImages(out, r.target, error);
    if (files.empty() || !scene::WriteFiles(files, error)) {
      std::fprintf(stderr, "error: %s\n", error.c_str());
      return 1;
    }
  }
  for (auto [x, y] : probes) {
    const float* p = &r.target.rgba[(size_t(y) * size_t(r.target.width) + size_t(x)) * 4];
    FloatJson j;
    j["x"] = x;
    j["y"] = y;
    j["rgba"] = {JsonNumber(p[0]), JsonNumber(p[1]), JsonNumber(p[2]), JsonNumber(p[3])};
    std::printf("%s\n", j.dump().c_str());
  }
  if (stats) {
    nlohmann::ordered_json j;  // the keys in their documented order
    j["vertices"] = r.stats.vertices;
    j["triangles"] = r.stats.triangles;
    j["culled"] = r.stats.culled;
    j["pixels"] = r.stats.pixels;
    j["quads"] = r.stats.quads;
    j["instructions"] = r.stats.instructions;
    j["modeled"] = Modeled(sc.numerics, r.stats);
    std::printf("%s\n", j.dump().c_str());
  }
  if (bench) std::printf("%s\n", BenchJson(r, threads).dump().c_str());
  for (size_t i = 1; i < files.size(); ++i) std::fprintf(stderr, "%s: an extra render target\n", files[i].first.c_str());
  if (out.empty() && !bench) std::fprintf(stderr, "hlslc render: no -o given: no image written\n");
  return 0;
}

}  // namespace hlslc::tool
