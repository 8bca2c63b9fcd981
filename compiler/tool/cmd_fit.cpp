// hlslc fit: which profiles each entry point fits, and why not.
#include <fmt/format.h>

#include <cstdio>
#include <cstring>
#include <sstream>

#include "compiler/driver/fit.h"
#include "compiler/support/files.h"
#include "compiler/tool/commands.h"

namespace hlslc::tool {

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
    if (a == "--help" || a == "-h") {
      std::printf("usage: hlslc fit <file.fx|file.hlsl> [-E entry] [--stage vs|ps] [--caps card.toml] [--json] [/I dir] [/D name=value]\n"
                  "       hlslc fit --profiles [--caps card.toml] [--json] [--sources]\n"
                  "  for each shader of the effect (or the entry point; default main), every profile of its stage: whether\n"
                  "  it fits, its slots, registers and constants against the limits, and the first reason it does not fit\n");
      return 0;
    }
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
    std::fprintf(stderr, "%s: %s\n", file.c_str(), error.rfind("error", 0) == 0 ? error.c_str() : ("error: " + error).c_str());
    return 1;
  }
  std::fputs(driver::FormatFit(file, entries, fo.caps, json).c_str(), stdout);
  return 0;
}

}  // namespace hlslc::tool
