// hlslc: the command-line tool. Thin: arguments -> driver -> diagnostics and output files.
#include <fmt/format.h>
#include <unistd.h>

#include <cctype>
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

namespace {

// /Qstrip_reflect: the bytecode without its constant table (the 'CTAB' comment block after the version token).
std::vector<uint32_t> StripReflection(const std::vector<uint32_t>& t) {
  std::vector<uint32_t> out;
  for (size_t i = 0; i < t.size(); ++i) {
    if (i > 0 && (t[i] & 0xFFFFu) == 0xFFFEu) {
      size_t n = (t[i] >> 16) & 0x7FFFu;
      if (n >= 1 && i + n < t.size() && t[i + 1] == 0x42415443u /* 'CTAB' */) {
        i += n;
        continue;
      }
    }
    out.push_back(t[i]);
  }
  return out;
}

// /Ni: each instruction line of the listing gets its instruction number as a trailing comment (declarations
// and the version line are not instructions), so the listing still assembles.
std::string NumberInstructions(const std::string& listing) {
  std::string out;
  int n = 0;
  bool code = false;
  size_t pos = 0;
  while (pos < listing.size()) {
    size_t end = listing.find('\n', pos);
    if (end == std::string::npos) end = listing.size();
    std::string line = listing.substr(pos, end - pos);
    size_t first = line.find_first_not_of(' ');
    std::string word = first == std::string::npos ? "" : line.substr(first, line.find(' ', first) - first);
    bool version = word.size() > 3 && (word.rfind("vs_", 0) == 0 || word.rfind("ps_", 0) == 0) && std::isdigit(static_cast<unsigned char>(word[3]));
    if (version) code = true;
    else if (code && first != std::string::npos && line.compare(first, 2, "//") != 0 && word.rfind("dcl", 0) != 0 &&
             word.rfind("def", 0) != 0)
      line += fmt::format(" // {}", n++);
    out += line;
    if (end < listing.size()) out += '\n';
    pos = end + 1;
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (!args.empty() && args[0] == "disasm") return tool::Disasm({args.begin() + 1, args.end()});
  if (!args.empty() && args[0] == "render") return tool::Render({args.begin() + 1, args.end()});
  if (!args.empty() && args[0] == "asm") return tool::Asm({args.begin() + 1, args.end()});
  if (!args.empty() && args[0] == "fit") return tool::Fit({args.begin() + 1, args.end()});
  if (!args.empty() && args[0] == "serve") return tool::Serve({args.begin() + 1, args.end()});
  if (!args.empty() && args[0] == "trade") return tool::Trade({args.begin() + 1, args.end()});
  driver::CommandLine cl = driver::ParseCommandLine(args);
  bool color = cl.color == "always" || (cl.color == "auto" && isatty(2) && !std::getenv("NO_COLOR"));
  if (cl.color == "always" && std::getenv("NO_COLOR")) color = false;
  if (cl.help) {
    std::fputs(driver::HelpText(), stdout);
    return 0;
  }
  if (cl.version) {
    std::printf("hlslc 0.1.0 (Direct3D 9 HLSL: vs_1_1-vs_3_sw, ps_1_1-ps_3_sw, fx_2_0; fit, render, asm, disasm, serve)\n");
    return 0;
  }
  for (const std::string& e : cl.errors) std::fprintf(stderr, "hlslc: error: %s\n", e.c_str());
  if (!cl.errors.empty()) return 2;
  for (const std::string& w : cl.warnings) std::fprintf(stderr, "hlslc: warning: %s\n", w.c_str());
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
  if (!r.includeTrace.empty()) std::fputs(r.includeTrace.c_str(), stderr);
  std::string diagText;
  if (cl.diagFormat == DiagFormat::Json) {
    diagText = "[";
    bool first = true;
    for (const Diagnostic& d : diags.All()) {
      diagText += (first ? "\n  " : ",\n  ") + diags.Format(d, DiagFormat::Json, false);
      first = false;
    }
    diagText += "\n]\n";
  } else {
    diagText = diags.FormatAll(cl.diagFormat, false);
  }
  std::fputs(color && cl.diagFormat != DiagFormat::Json ? diags.FormatAll(cl.diagFormat, true).c_str() : diagText.c_str(),
             stderr);
  // /Fe: the same diagnostics to a file (written on failure too: that is when it matters).
  if (!cl.errorFile.empty()) {
    std::string error;
    if (!WriteFileAtomic(cl.errorFile, diagText, error)) {
      std::fprintf(stderr, "hlslc: error: %s\n", error.c_str());
      return 1;
    }
  }
  if (!r.ok) {
    if (cl.diagFormat != DiagFormat::Json) std::fprintf(stderr, "\ncompilation failed; no code produced\n");
    return 1;
  }
  if (cl.compile.preprocessOnly) {
    std::string error;
    if (!WriteFileAtomic(cl.preprocessFile, r.preprocessed, error)) {
      std::fprintf(stderr, "hlslc: error: %s\n", error.c_str());
      return 1;
    }
    return 0;
  }
  std::string listing;
  std::vector<uint32_t> tokens;
  for (const driver::ShaderResult& s : r.shaders) {
    if (!s.label.empty()) listing += "// " + s.label + ": " + s.entry + " (" + s.profile + ")\n";
    listing += cl.numberInstructions ? NumberInstructions(s.listing) : s.listing;
    if (r.shaders.size() > 1) listing += "\n";
  }
  bool isEffect = cl.compile.target.rfind("fx_", 0) == 0;
  if (isEffect && (!cl.objectFile.empty() || !cl.headerFile.empty())) {
    std::fprintf(stderr, "error X9001: not supported by hlslc: writing an fx_2_0 effect binary (/Fo, /Fh); use /Fc "
                         "for the listings or /T with /E for one shader\n\ncompilation failed; no code produced\n");
    return 1;
  }
  if (!r.shaders.empty()) tokens = r.shaders[0].tokens;
  if (cl.compile.stripReflection) tokens = StripReflection(tokens);
  // Every output or none (written to temporaries, then renamed into place together).
  std::vector<std::pair<std::string, std::string>> outputs;
  if (!cl.objectFile.empty()) outputs.push_back({cl.objectFile, Bytes(tokens)});
  if (!cl.listingFile.empty()) outputs.push_back({cl.listingFile, listing});
  if (!cl.headerFile.empty()) {
    codegen::Output o;
    o.listing = listing;
    o.tokens = tokens;
    std::string name = cl.variableName.empty() ? "g_" + cl.compile.entry : cl.variableName;
    outputs.push_back({cl.headerFile, codegen::HeaderFile(o, name)});
  }
  std::string error;
  if (!WriteFilesAtomic(outputs, error)) {
    std::fprintf(stderr, "hlslc: error: %s\n\ncompilation failed; no code produced\n", error.c_str());
    return 1;
  }
  if (outputs.empty()) std::fputs(listing.c_str(), stdout);
  return 0;
}
