// hlslc reflect: what an effect, a shader or bytecode declares, as JSON (docs/reflection.md).
#include <fmt/format.h>

#include <cstdio>
#include <cstring>

#include "compiler/reflect/reflect.h"
#include "compiler/support/files.h"
#include "compiler/tool/commands.h"

namespace hlslc::tool {

namespace {

constexpr const char* kUsage =
    "usage: hlslc reflect <file.fx|file.hlsl|shader.bin> [/E entry /T profile] [-o file.json] [/I dir] [/D name=value] [/Zpr]\n";

}  // namespace

// hlslc reflect file.fx | file.hlsl /E entry /T profile | shader.vso  [-o out.json]
int Reflect(const std::vector<std::string>& args) {
  reflect::Options opt;
  std::string file, out;
  bool entryGiven = false;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&](std::string& into) {
      if (i + 1 >= args.size()) {
        std::fprintf(stderr, "hlslc reflect: error: '%s' needs a value\n", a.c_str());
        return false;
      }
      into = args[++i];
      return true;
    };
    // fxc's forms: /E main, -E main, /Emain
    auto option = [&](const char* name, std::string& into) {
      if (a.size() < 2 || (a[0] != '/' && a[0] != '-') || a.compare(1, std::strlen(name), name) != 0) return 0;
      if (a.size() == 1 + std::strlen(name)) return value(into) ? 1 : -1;
      into = a.substr(1 + std::strlen(name));
      return 1;
    };
    std::string v;
    int r = 0;
    if (a == "--help" || a == "-h") {
      std::printf("%s"
                  "  prints the parameters (types, defaults, semantics, annotations), samplers and their states,\n"
                  "  techniques and passes with their states and shaders, and each shader's constant table, inputs\n"
                  "  and outputs, as JSON (schema hlslc-reflect/1, docs/reflection.md). Bytecode (recognised by its\n"
                  "  version token) gives its constant table, inputs, outputs and version.\n",
                  kUsage);
      return 0;
    }
    if (a == "-o") {
      if (!value(out)) return 2;
    } else if (a == "/Zpr" || a == "-Zpr") {
      opt.compile.rowMajor = true;
    } else if ((r = option("E", opt.entry)) != 0) {
      if (r < 0) return 2;
      entryGiven = true;
    } else if ((r = option("T", opt.target)) != 0) {
      if (r < 0) return 2;
    } else if ((r = option("I", v)) != 0) {
      if (r < 0) return 2;
      opt.compile.includeDirs.push_back(v);
    } else if ((r = option("D", v)) != 0) {
      if (r < 0) return 2;
      size_t eq = v.find('=');
      opt.compile.defines.push_back(eq == std::string::npos ? std::make_pair(v, std::string("1"))
                                                            : std::make_pair(v.substr(0, eq), v.substr(eq + 1)));
    } else if (a.size() > 1 && a[0] == '-') {
      std::fprintf(stderr, "hlslc reflect: error: unknown option '%s'\n%s", a.c_str(), kUsage);
      return 2;
    } else if (file.empty()) {
      file = a;
    } else {
      std::fprintf(stderr, "hlslc reflect: error: more than one input file ('%s', '%s')\n", file.c_str(), a.c_str());
      return 2;
    }
  }
  if (file.empty()) {
    std::fprintf(stderr, "%s", kUsage);
    return 2;
  }
  if (entryGiven && opt.target.empty()) {
    std::fprintf(stderr, "hlslc reflect: error: /E needs /T (the profile to compile the entry point for)\n");
    return 2;
  }
  auto data = ReadFile(file);
  if (!data) {
    std::fprintf(stderr, "%s: error X1507: failed to open source file: '%s'\n", file.c_str(), file.c_str());
    return 1;
  }
  std::optional<reflect::Reflection> r;
  if (reflect::IsBytecode(*data)) {
    if (!opt.target.empty()) {
      std::fprintf(stderr, "%s: error: /E and /T compile source; this file is bytecode\n", file.c_str());
      return 2;
    }
    std::vector<uint32_t> tokens(data->size() / 4);
    std::memcpy(tokens.data(), data->data(), data->size());
    std::string error;
    r = reflect::FromBytecode(tokens, error);
    if (!r) {
      std::fprintf(stderr, "%s: error: not valid Direct3D 9 bytecode: %s\n", file.c_str(), error.c_str());
      return 1;
    }
  } else {
    opt.compile.file = file;
    opt.compile.readFile = ReadFile;
    SourceManager sm;
    DiagEngine diags(sm);
    r = reflect::FromSource(*data, opt, sm, diags);
    std::fputs(diags.FormatAll(DiagFormat::Fxc, false).c_str(), stderr);
    if (!r) {
      std::fprintf(stderr, "\nreflection failed; no output produced\n");
      return 1;
    }
  }
  r->file = file;
  std::string text = reflect::ToJson(*r).dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
  if (out.empty()) {
    std::fputs(text.c_str(), stdout);
    return 0;
  }
  std::string error;
  if (!WriteFileAtomic(out, text, error)) {
    std::fprintf(stderr, "hlslc: error: %s\n", error.c_str());
    return 1;
  }
  return 0;
}

}  // namespace hlslc::tool
