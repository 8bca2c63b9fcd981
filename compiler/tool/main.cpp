// hlslc: the command-line tool. Thin: arguments -> driver -> diagnostics and output files.
#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "compiler/codegen/codegen.h"
#include "compiler/tool/commands.h"
#include "compiler/driver/options.h"
#include "compiler/support/files.h"

using namespace hlslc;
using hlslc::tool::Bytes;

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (!args.empty() && args[0] == "disasm") return tool::Disasm({args.begin() + 1, args.end()});
  if (!args.empty() && args[0] == "render") return tool::Render({args.begin() + 1, args.end()});
  if (!args.empty() && args[0] == "asm") return tool::Asm({args.begin() + 1, args.end()});
  if (!args.empty() && args[0] == "fit") return tool::Fit({args.begin() + 1, args.end()});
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
