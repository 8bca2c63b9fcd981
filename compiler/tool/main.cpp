// hlslc: the command-line tool. Thin: arguments -> driver -> diagnostics and output files.
#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "compiler/codegen/codegen.h"
#include "compiler/driver/fit.h"
#include "compiler/driver/options.h"
#include "compiler/render/render.h"
#include "compiler/support/files.h"
#include "vm/isa/assemble.h"

using namespace hlslc;

namespace {

std::string Bytes(const std::vector<uint32_t>& tokens) {
  std::string s(tokens.size() * 4, '\0');
  std::memcpy(s.data(), tokens.data(), s.size());
  return s;
}

int Disasm(const std::vector<std::string>& args) {
  if (args.size() != 1) {
    std::fprintf(stderr, "usage: hlslc disasm <file.bin>\n");
    return 2;
  }
  auto data = ReadFile(args[0]);
  if (!data) {
    std::fprintf(stderr, "%s: error: cannot open file\n", args[0].c_str());
    return 1;
  }
  if (data->size() % 4) {
    std::fprintf(stderr, "%s: error: size %zu is not a multiple of 4 bytes\n", args[0].c_str(), data->size());
    return 1;
  }
  std::vector<uint32_t> tokens(data->size() / 4);
  std::memcpy(tokens.data(), data->data(), data->size());
  isa::DecodeError err;
  auto prog = isa::Decode(tokens, err);
  if (!prog) {
    std::fprintf(stderr, "%s: error: token %zu: %s\n", args[0].c_str(), err.tokenOffset, err.message.c_str());
    return 1;
  }
  std::fputs(isa::Disassemble(*prog).c_str(), stdout);
  isa::SlotCount s = isa::CountSlots(*prog);
  std::printf("\n// approximately %d instruction slots used\n", s.Total());
  return 0;
}

// hlslc asm file.asm -o file.bin
int Asm(const std::vector<std::string>& args) {
  std::string in, out;
  for (size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "-o" && i + 1 < args.size()) out = args[++i];
    else if (in.empty()) in = args[i];
    else {
      std::fprintf(stderr, "usage: hlslc asm <file.asm> -o <file.bin>\n");
      return 2;
    }
  }
  if (in.empty() || out.empty()) {
    std::fprintf(stderr, "usage: hlslc asm <file.asm> -o <file.bin>\n");
    return 2;
  }
  auto text = ReadFile(in);
  if (!text) {
    std::fprintf(stderr, "%s: error: cannot open file\n", in.c_str());
    return 1;
  }
  isa::AsmError err;
  auto prog = isa::Assemble(*text, err);
  if (!prog) {
    std::fprintf(stderr, "%s(%d): error: %s\n", in.c_str(), err.line, err.message.c_str());
    return 1;
  }
  std::vector<uint32_t> tokens = isa::Encode(*prog);
  isa::DecodeError de;
  if (!isa::Decode(tokens, de)) {
    std::fprintf(stderr, "%s: error: %s\n", in.c_str(), de.message.c_str());
    return 1;
  }
  if (!WriteFileAtomic(out, Bytes(tokens))) {
    std::fprintf(stderr, "hlslc: error: cannot write '%s'\n", out.c_str());
    return 1;
  }
  return 0;
}

// hlslc fit file.fx [-E entry] [--stage vs|ps] [--caps card.toml] [--json] [/I dir] [/D name=value]
// hlslc fit --profiles [--caps card.toml] [--json] [--sources]
int Fit(const std::vector<std::string>& args) {
  driver::FitOptions fo;
  std::string file, capsPath;
  bool json = false, list = false, sources = false;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) {
        std::fprintf(stderr, "hlslc fit: '%s' needs a value\n", a.c_str());
        std::exit(2);
      }
      return args[++i];
    };
    if (a == "--json") json = true;
    else if (a == "--profiles") list = true;
    else if (a == "--sources") sources = true;
    else if (a == "--caps") capsPath = value();
    else if (a == "-E" || a == "/E") fo.entry = value();
    else if (a == "--stage") {
      std::string st = value();
      if (st != "vs" && st != "ps") {
        std::fprintf(stderr, "hlslc fit: --stage takes vs or ps\n");
        return 2;
      }
      fo.stage = st == "vs" ? isa::ShaderType::Vertex : isa::ShaderType::Pixel;
    } else if (a == "/I" || a == "-I") fo.compile.includeDirs.push_back(value());
    else if (a == "/D" || a == "-D") {
      std::string d = value();
      size_t eq = d.find('=');
      fo.compile.defines.push_back(eq == std::string::npos ? std::make_pair(d, std::string("1"))
                                                           : std::make_pair(d.substr(0, eq), d.substr(eq + 1)));
    } else if (!a.empty() && a[0] == '-' ) {
      std::fprintf(stderr, "hlslc fit: unknown option '%s'\n", a.c_str());
      return 2;
    } else if (file.empty()) file = a;
    else {
      std::fprintf(stderr, "hlslc fit: more than one input file\n");
      return 2;
    }
  }
  std::optional<profiles::Caps> caps;
  if (!capsPath.empty()) {
    std::string error;
    caps = profiles::LoadCaps(capsPath, error);
    if (!caps) {
      std::fprintf(stderr, "error: %s\n", error.c_str());
      return 1;
    }
  }
  if (list) {
    std::fputs(driver::FormatProfiles(caps ? &*caps : nullptr, json, sources).c_str(), stdout);
    return 0;
  }
  if (file.empty()) {
    std::fprintf(stderr, "usage: hlslc fit file.fx [-E entry] [--stage vs|ps] [--caps card.toml] [--json] | hlslc fit --profiles\n");
    return 2;
  }
  auto source = ReadFile(file);
  if (!source) {
    std::fprintf(stderr, "%s: error X1507: failed to open source file: '%s'\n", file.c_str(), file.c_str());
    return 1;
  }
  fo.compile.file = file;
  fo.compile.readFile = ReadFile;
  fo.caps = caps ? &*caps : nullptr;
  std::string error;
  auto entries = driver::Fit(*source, fo, error);
  if (entries.empty()) {
    std::fprintf(stderr, "%s: error: %s\n", file.c_str(), error.c_str());
    return 1;
  }
  std::fputs(driver::FormatFit(file, entries, fo.caps, json).c_str(), stdout);
  return 0;
}

std::vector<float> Numbers(const std::string& s) {
  std::vector<float> v;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) v.push_back(std::strtof(item.c_str(), nullptr));
  return v;
}

// hlslc render scene.toml -o out.png
// hlslc render --ps file[:entry] [-T ps_2_0] [--vs file[:entry]] [--vs-profile vs_2_0] [--quad] [--size WxH]
//              [--const c0=1,2,3,4] [--const name=...] [--texture name=checker] [--probe X,Y]... [--stats]
//              -o out.png|out.pfm
int Render(const std::vector<std::string>& args) {
  render::Scene sc;
  std::string scenePath, out;
  std::vector<std::pair<int, int>> probes;
  bool stats = false, haveSize = false;
  int w = 0, h = 0;
  auto split = [](const std::string& v, render::ShaderSource& s) {
    size_t c = v.rfind(':');
    s.file = c == std::string::npos ? v : v.substr(0, c);
    s.entry = c == std::string::npos ? "main" : v.substr(c + 1);
  };
  sc.ps.profile = "ps_2_0";
  sc.vs.profile = "vs_2_0";
  std::vector<render::Param> consts;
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
      render::Param p;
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
      render::TextureDesc t;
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
    if (!render::LoadScene(scenePath, sc, error)) {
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
  render::RenderResult r;
  bool ok = render::Render(sc, r, error);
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
    if (!(pfm ? render::WritePfm(out, r.target, error) : render::WritePng(out, r.target, error))) {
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
      if (!(pfm ? render::WritePfm(name, t, error) : render::WritePng(name, t, error))) {
        std::fprintf(stderr, "error: %s\n", error.c_str());
        return 1;
      }
      std::fprintf(stderr, "%s: render target oC%d\n", name.c_str(), rt);
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (!args.empty() && args[0] == "disasm") return Disasm({args.begin() + 1, args.end()});
  if (!args.empty() && args[0] == "render") return Render({args.begin() + 1, args.end()});
  if (!args.empty() && args[0] == "asm") return Asm({args.begin() + 1, args.end()});
  if (!args.empty() && args[0] == "fit") return Fit({args.begin() + 1, args.end()});
  driver::CommandLine cl = driver::ParseCommandLine(args);
  bool color = cl.color == "always" || (cl.color == "auto" && isatty(2) && !std::getenv("NO_COLOR"));
  if (cl.color == "always" && std::getenv("NO_COLOR")) color = false;
  if (cl.help) {
    std::fputs(driver::HelpText(), stdout);
    return 0;
  }
  if (cl.version) {
    std::printf("hlslc 0.1.0 (Direct3D 9 HLSL: vs_1_1-vs_3_sw, ps_1_1-ps_3_sw, fx_2_0; fit, render, asm, disasm)\n");
    return 0;
  }
  for (const std::string& e : cl.errors) std::fprintf(stderr, "hlslc: error: %s\n", e.c_str());
  if (!cl.errors.empty()) return 2;
  if (cl.input.empty()) {
    std::fprintf(stderr, "hlslc: error: no input file (see --help)\n");
    return 2;
  }
  if (cl.compile.target.empty() && !cl.compile.preprocessOnly) {
    std::fprintf(stderr, "hlslc: error: target profile argument is missing (/T)\n");
    return 2;
  }
  auto source = ReadFile(cl.input);
  if (!source) {
    std::fprintf(stderr, "%s: error X1507: failed to open source file: '%s'\n", cl.input.c_str(), cl.input.c_str());
    std::fprintf(stderr, "\ncompilation failed; no code produced\n");
    return 1;
  }
  // The command line as typed, for the listing header.
  std::string cmd = "hlslc";
  for (const std::string& a : args) cmd += " " + a;
  cl.compile.commandLine = cmd;
  cl.compile.file = cl.input;
  cl.compile.readFile = ReadFile;
  SourceManager sm;
  DiagEngine diags(sm);
  driver::CompileResult r = driver::Compile(*source, cl.compile, sm, diags);
  if (!r.irTrace.empty()) std::fputs(r.irTrace.c_str(), stderr);
  std::string diagText = diags.FormatAll(cl.diagFormat, color);
  if (cl.diagFormat == DiagFormat::Json) {
    std::string j = "[";
    bool first = true;
    for (const Diagnostic& d : diags.All()) {
      j += (first ? "\n  " : ",\n  ") + diags.Format(d, DiagFormat::Json, false);
      first = false;
    }
    j += "\n]\n";
    std::fputs(j.c_str(), stderr);
  } else {
    std::fputs(diagText.c_str(), stderr);
  }
  if (!r.ok) {
    if (cl.diagFormat != DiagFormat::Json) std::fprintf(stderr, "\ncompilation failed; no code produced\n");
    return 1;
  }
  if (cl.compile.preprocessOnly) {
    if (!WriteFileAtomic(cl.preprocessFile, r.preprocessed)) {
      std::fprintf(stderr, "hlslc: error: cannot write '%s'\n", cl.preprocessFile.c_str());
      return 1;
    }
    return 0;
  }
  std::string listing;
  std::vector<uint32_t> tokens;
  for (const driver::ShaderResult& s : r.shaders) {
    if (!s.label.empty()) listing += "// " + s.label + ": " + s.entry + " (" + s.profile + ")\n";
    listing += s.listing;
    if (r.shaders.size() > 1) listing += "\n";
  }
  bool isEffect = cl.compile.target.rfind("fx_", 0) == 0;
  if (isEffect && (!cl.objectFile.empty() || !cl.headerFile.empty())) {
    std::fprintf(stderr, "error X9001: not supported by hlslc: writing an fx_2_0 effect binary (/Fo, /Fh); use /Fc "
                         "for the listings or /T with /E for one shader\n\ncompilation failed; no code produced\n");
    return 1;
  }
  if (!r.shaders.empty()) tokens = r.shaders[0].tokens;
  bool wrote = false;
  bool ok = true;
  if (!cl.objectFile.empty()) ok = ok && WriteFileAtomic(cl.objectFile, Bytes(tokens)), wrote = true;
  if (!cl.listingFile.empty()) ok = ok && WriteFileAtomic(cl.listingFile, listing), wrote = true;
  if (!cl.headerFile.empty()) {
    codegen::Output o;
    o.listing = listing;
    o.tokens = tokens;
    std::string name = cl.variableName.empty() ? "g_" + cl.compile.entry : cl.variableName;
    ok = ok && WriteFileAtomic(cl.headerFile, codegen::HeaderFile(o, name));
    wrote = true;
  }
  if (!ok) {
    std::fprintf(stderr, "hlslc: error: cannot write an output file\n");
    return 1;
  }
  if (!wrote) std::fputs(listing.c_str(), stdout);
  return 0;
}
