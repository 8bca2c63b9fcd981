// hlslc render: scenes and quick command-line renders on the virtual GPU.
#include <fmt/format.h>

#include <cstdio>
#include <cstring>
#include <sstream>

#include "compiler/scene/scene.h"
#include "compiler/support/files.h"
#include "compiler/tool/commands.h"

namespace hlslc::tool {

namespace {

std::vector<float> Numbers(const std::string& s) {
  std::vector<float> v;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) v.push_back(std::strtof(item.c_str(), nullptr));
  return v;
}

}  // namespace

// hlslc render scene.toml -o out.png
// hlslc render --ps file[:entry] [-T ps_2_0] [--vs file[:entry]] [--vs-profile vs_2_0] [--quad] [--size WxH]
//              [--const c0=1,2,3,4] [--const name=...] [--texture name=checker] [--probe X,Y]... [--stats]
//              -o out.png|out.pfm
int Render(const std::vector<std::string>& args) {
  scene::Scene sc;
  std::string scenePath, out;
  std::vector<std::pair<int, int>> probes;
  bool stats = false, haveSize = false;
  int w = 0, h = 0;
  auto split = [](const std::string& v, scene::ShaderSource& s) {
    size_t c = v.rfind(':');
    s.file = c == std::string::npos ? v : v.substr(0, c);
    s.entry = c == std::string::npos ? "main" : v.substr(c + 1);
  };
  sc.ps.profile = "ps_2_0";
  sc.vs.profile = "vs_2_0";
  std::vector<scene::Param> consts;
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
    else if (a == "--size") {
      std::string v = value();
      if (std::sscanf(v.c_str(), "%dx%d", &w, &h) != 2 || w <= 0 || h <= 0 || w > 8192 || h > 8192) {
        std::fprintf(stderr, "hlslc render: --size takes WxH (1..8192)\n");
        return 2;
      }
      haveSize = true;
    } else if (a == "--const") {
      std::string v = value();
      size_t eq = v.find('=');
      if (eq == std::string::npos) {
        std::fprintf(stderr, "hlslc render: --const takes name=v0,v1,...\n");
        return 2;
      }
      scene::Param p;
      p.name = v.substr(0, eq);
      std::string rhs = v.substr(eq + 1);
      if (!rhs.empty() && std::isalpha(static_cast<unsigned char>(rhs[0]))) p.semantic = rhs;
      else p.values = Numbers(rhs);
      consts.push_back(p);
    } else if (a == "--texture") {
      // --texture NAME=checker|normalmap|cube|constant|file.png
      std::string v = value();
      size_t eq = v.find('=');
      if (eq == std::string::npos) {
        std::fprintf(stderr, "hlslc render: --texture takes NAME=checker|normalmap|cube|constant|FILE.png\n");
        return 2;
      }
      scene::TextureDesc t;
      t.name = v.substr(0, eq);
      std::string kind = v.substr(eq + 1);
      if (kind.size() > 4 && kind.compare(kind.size() - 4, 4, ".png") == 0) t.file = kind;
      else t.procedural = kind;
      t.width = t.height = 64;
      sc.textures.push_back(t);
    } else if (a == "--probe") {
      int x, y;
      if (std::sscanf(value().c_str(), "%d,%d", &x, &y) != 2) {
        std::fprintf(stderr, "hlslc render: --probe takes X,Y\n");
        return 2;
      }
      probes.push_back({x, y});
    } else if (!a.empty() && a[0] == '-') {
      std::fprintf(stderr, "hlslc render: unknown option '%s'\n", a.c_str());
      return 2;
    } else if (scenePath.empty()) {
      scenePath = a;
    } else {
      std::fprintf(stderr, "hlslc render: more than one scene file\n");
      return 2;
    }
  }
  std::string error;
  if (!scenePath.empty()) {
    if (!scene::LoadScene(scenePath, sc, error)) {
      std::fprintf(stderr, "error: %s\n", error.c_str());
      return 1;
    }
  } else if (sc.ps.file.empty()) {
    std::fprintf(stderr, "usage: hlslc render scene.toml -o out.png | hlslc render --ps file[:entry] -o out.png\n");
    return 2;
  }
  if (haveSize) {
    sc.width = w;
    sc.height = h;
  }
  for (auto& c : consts) sc.params.push_back(c);
  scene::RenderResult r;
  bool ok = scene::Render(sc, r, error);
  std::fputs(r.diagnostics.c_str(), stderr);
  if (!ok) {
    std::fprintf(stderr, "error: %s\n", error.c_str());
    return 1;
  }
  for (auto [x, y] : probes) {
    if (x < 0 || y < 0 || x >= r.target.width || y >= r.target.height) {
      std::fprintf(stderr, "error: probe %d,%d is outside the %dx%d target\n", x, y, r.target.width, r.target.height);
      return 1;
    }
    const float* p = &r.target.rgba[(size_t(y) * size_t(r.target.width) + size_t(x)) * 4];
    std::printf("{\"x\": %d, \"y\": %d, \"rgba\": [%.9g, %.9g, %.9g, %.9g]}\n", x, y, p[0], p[1], p[2], p[3]);
  }
  if (stats)
    std::printf("{\"vertices\": %llu, \"triangles\": %llu, \"culled\": %llu, \"pixels\": %llu, \"quads\": %llu, \"instructions\": %llu}\n",
                (unsigned long long)r.stats.vertices, (unsigned long long)r.stats.triangles,
                (unsigned long long)r.stats.culled, (unsigned long long)r.stats.pixels,
                (unsigned long long)r.stats.quads, (unsigned long long)r.stats.instructions);
  if (!out.empty()) {
    bool pfm = out.size() > 4 && out.compare(out.size() - 4, 4, ".pfm") == 0;
    if (!(pfm ? scene::WritePfm(out, r.target, error) : scene::WritePng(out, r.target, error))) {
      std::fprintf(stderr, "error: %s\n", error.c_str());
      return 1;
    }
    // oC1..oC3: out.oC1.png, ...
    for (int rt = 1; rt <= 3; ++rt) {
      if (r.target.extra[size_t(rt - 1)].empty()) continue;
      vm::Target t = r.target;
      t.rgba = r.target.extra[size_t(rt - 1)];
      size_t dot = out.rfind('.');
      if (dot == std::string::npos || dot < out.rfind('/') + 1) dot = out.size();
      std::string name = out.substr(0, dot) + fmt::format(".oC{}", rt) + out.substr(dot);
      if (!(pfm ? scene::WritePfm(name, t, error) : scene::WritePng(name, t, error))) {
        std::fprintf(stderr, "error: %s\n", error.c_str());
        return 1;
      }
      std::fprintf(stderr, "%s: render target oC%d\n", name.c_str(), rt);
    }
  }
  return 0;
}

}  // namespace hlslc::tool
