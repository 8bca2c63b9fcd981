#include "compiler/tool/compile_job.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <filesystem>

#include "compiler/codegen/codegen.h"
#include "compiler/effect/effect.h"
#include "compiler/driver/options.h"
#include "compiler/support/files.h"
#include "compiler/tool/commands.h"

namespace hlslc::tool {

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
    bool version = word.size() > 3 && (word.rfind("vs_", 0) == 0 || word.rfind("ps_", 0) == 0) &&
                   std::isdigit(static_cast<unsigned char>(word[3]));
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

// `path` relative to `base` (lexically normalised: "jobs/../x.hlsl" is "x.hlsl"); absolute paths stay.
std::string Rebase(const std::string& base, const std::string& path) {
  if (base.empty() || path.empty() || path[0] == '/') return path;
  std::string joined = (std::filesystem::path(base) / path).lexically_normal().string();
  return joined.empty() ? "." : joined;
}

// A batch job's paths are relative to its job file: every path of the parsed command line is rebased.
void RebasePaths(driver::CommandLine& cl, const std::string& base) {
  for (std::string* p : {&cl.input, &cl.objectFile, &cl.listingFile, &cl.headerFile, &cl.preprocessFile,
                         &cl.errorFile, &cl.depFile})
    *p = Rebase(base, *p);
  for (std::string& dir : cl.compile.includeDirs) dir = Rebase(base, dir);
}

// Make and Ninja read `\ ` as a space, `\#` as '#' and `$$` as '$'.
std::string EscapeDep(const std::string& path) {
  std::string out;
  for (char c : path) {
    if (c == ' ' || c == '#') out += '\\';
    if (c == '$') out += '$';
    out += c;
  }
  return out;
}

bool Machine(DiagFormat f) { return f == DiagFormat::Json || f == DiagFormat::Sarif; }

}  // namespace

bool DepfileText(const std::string& target, const std::vector<std::string>& prerequisites, std::string& text,
                 std::string& error) {
  text = EscapeDep(target) + ":";
  for (const std::string& p : prerequisites) {
    if (p.find('\n') != std::string::npos || p.find('\r') != std::string::npos) {
      error = fmt::format("cannot write a depfile: the file name '{}' contains a line break", Printable(p));
      return false;
    }
    text += " \\\n  " + EscapeDep(p);
  }
  if (target.find('\n') != std::string::npos || target.find('\r') != std::string::npos) {
    error = fmt::format("cannot write a depfile: the file name '{}' contains a line break", Printable(target));
    return false;
  }
  text += "\n";
  return true;
}

JobOutput CompileJob(const std::vector<std::string>& rawArgs, const JobEnv& env) {
  JobOutput o;
  std::vector<std::string> args = rawArgs;
  if (!env.baseDir.empty())
    for (std::string& a : args)
      if (a.size() > 1 && a[0] == '@') a = "@" + Rebase(env.baseDir, a.substr(1));
  driver::CommandLine cl = driver::ParseCommandLine(args);
  if (!env.baseDir.empty()) RebasePaths(cl, env.baseDir);
  bool color = cl.color == "always" || (cl.color == "auto" && env.stderrIsTerminal && !env.noColor);
  if (cl.color == "always" && env.noColor) color = false;
  if (cl.help) {
    o.out = driver::HelpText();
    return o;
  }
  if (cl.version) {
    o.out = "hlslc 0.1.0 (Direct3D 9 HLSL: vs_1_1-vs_3_sw, ps_1_1-ps_3_sw, fx_2_0; fit, render, asm, disasm, reflect, batch, trade, serve)\n";
    return o;
  }
  for (const std::string& e : cl.errors) o.err += fmt::format("hlslc: error: {}\n", e);
  if (!cl.errors.empty()) {
    o.status = 2;
    return o;
  }
  // The option warnings: text lines, or in the JSON and SARIF forms X9005 diagnostics (nothing else may be
  // mixed into machine-readable output).
  if (!Machine(cl.diagFormat))
    for (const std::string& w : cl.warnings) o.err += fmt::format("hlslc: warning: {}\n", w);
  auto usage = [&](const std::string& message) {
    o.err += "hlslc: error: " + message + "\n";
    o.status = 2;
    return o;
  };
  if (cl.input.empty()) return usage("no input file (see --help)");
  if (cl.compile.target.empty() && !cl.compile.preprocessOnly) return usage("target profile argument is missing (/T)");
  // The depfile's target: the first output file.
  std::string depTarget = !cl.objectFile.empty()   ? cl.objectFile
                          : !cl.headerFile.empty() ? cl.headerFile
                          : !cl.listingFile.empty() ? cl.listingFile
                                                    : cl.compile.preprocessOnly ? cl.preprocessFile : std::string();
  if (cl.depfile && depTarget.empty())
    return usage("-MD needs an output file (/Fo, /Fh, /Fc or /P) to name as the target");
  if (cl.depfile && cl.depFile.empty()) cl.depFile = depTarget + ".d";
  // One file named by two outputs would be written twice (and no longer all or none): refuse it.
  std::vector<std::pair<std::string, const char*>> named = {
      {cl.objectFile, "/Fo"}, {cl.listingFile, "/Fc"}, {cl.headerFile, "/Fh"}, {cl.errorFile, "/Fe"}};
  if (cl.compile.preprocessOnly) named.push_back({cl.preprocessFile, "/P"});
  if (cl.depfile) named.push_back({cl.depFile, "-MF"});
  for (size_t i = 0; i < named.size(); ++i)
    for (size_t k = i + 1; k < named.size(); ++k)
      if (!named[i].first.empty() && std::filesystem::path(named[i].first).lexically_normal() ==
                                         std::filesystem::path(named[k].first).lexically_normal())
        return usage(fmt::format("'{}' is named by two outputs ({} and {})", named[i].first, named[i].second,
                                 named[k].second));
  SourceManager sm;
  DiagEngine diags(sm);
  if (Machine(cl.diagFormat))
    for (const std::string& w : cl.warnings) diags.AddUnlocated(Severity::Warning, 9005, w);
  auto source = ReadFile(cl.input);
  if (!source) {
    if (Machine(cl.diagFormat)) {
      diags.Error(SourceLoc{}, 1507, fmt::format("failed to open source file: '{}'", cl.input));
      o.err += diags.FormatAll(cl.diagFormat, false);
    } else {
      o.err += fmt::format("{}: error X1507: failed to open source file: '{}'\n", cl.input, cl.input);
      o.err += "\ncompilation failed; no code produced\n";
    }
    o.status = 1;
    return o;
  }
  // The command line as typed, for the listing header.
  std::string cmd = "hlslc";
  for (const std::string& a : rawArgs) cmd += " " + a;
  cl.compile.commandLine = cmd;
  cl.compile.file = cl.input;
  cl.compile.readFile = ReadFile;
  driver::CompileResult r = driver::Compile(*source, cl.compile, sm, diags);
  o.err += r.irTrace;
  o.err += r.includeTrace;
  std::string diagText = diags.FormatAll(cl.diagFormat, false);
  size_t diagAt = o.err.size();  // where the diagnostics start (an effect binary's X9001 joins them)
  o.err += color && !Machine(cl.diagFormat) ? diags.FormatAll(cl.diagFormat, true) : diagText;
  auto fail = [&](const std::string& error) {
    if (!error.empty()) o.err += "hlslc: error: " + error + "\n";
    if (!Machine(cl.diagFormat)) o.err += "\ncompilation failed; no code produced\n";
    o.status = 1;
    return o;
  };
  // /Fe: the same diagnostics to a file (written on failure too: that is when it matters).
  if (!cl.errorFile.empty()) {
    std::string error;
    if (!WriteFileAtomic(cl.errorFile, diagText, error)) {
      o.err += "hlslc: error: " + error + "\n";
      o.status = 1;
      return o;
    }
  }
  if (!r.ok) return fail("");
  // Every output or none (written to temporaries, then renamed into place together); the depfile with them.
  std::vector<std::pair<std::string, std::string>> outputs;
  auto addDepfile = [&]() {
    if (!cl.depfile) return true;
    std::vector<std::string> prerequisites = {cl.input};
    for (const std::string& f : r.includes)
      if (std::find(prerequisites.begin(), prerequisites.end(), f) == prerequisites.end()) prerequisites.push_back(f);
    std::string text, error;
    if (!DepfileText(depTarget, prerequisites, text, error)) {
      fail(error);
      return false;
    }
    outputs.push_back({cl.depFile, text});
    return true;
  };
  if (cl.compile.preprocessOnly) {
    outputs.push_back({cl.preprocessFile, r.preprocessed});
    if (!addDepfile()) return o;
    std::string error;
    if (!WriteFilesAtomic(outputs, error)) {
      o.err += "hlslc: error: " + error + "\n";
      o.status = 1;
    }
    return o;
  }
  std::string listing;
  std::vector<uint32_t> tokens;
  for (const driver::ShaderResult& s : r.shaders) {
    if (!s.label.empty()) listing += "// " + s.label + ": " + s.entry + " (" + s.profile + ")\n";
    listing += cl.numberInstructions ? NumberInstructions(s.listing) : s.listing;
    if (r.shaders.size() > 1) listing += "\n";
  }
  bool isEffect = cl.compile.target.rfind("fx_", 0) == 0;
  // fx_2_0 /Fo, /Fh: the effect binary (compiler/effect) instead of one shader's tokens.
  std::string effectBinary;
  if (isEffect && (!cl.objectFile.empty() || !cl.headerFile.empty())) {
    auto bin = effect::WriteEffect(*source, cl.compile, sm, diags);
    if (!bin) {
      // One set of diagnostics (one JSON/SARIF document): the compilation's and the writer's together.
      o.err.resize(diagAt);
      o.err += diags.FormatAll(cl.diagFormat, color && !Machine(cl.diagFormat));
      if (!cl.errorFile.empty()) {
        std::string error;
        if (!WriteFileAtomic(cl.errorFile, diags.FormatAll(cl.diagFormat, false), error))
          o.err += "hlslc: error: " + error + "\n";
      }
      return fail("");
    }
    effectBinary = std::move(*bin);
  }
  if (!r.shaders.empty()) tokens = r.shaders[0].tokens;
  if (cl.compile.stripReflection) tokens = StripReflection(tokens);
  if (isEffect && !effectBinary.empty()) {
    tokens.assign(effectBinary.size() / 4, 0);
    std::memcpy(tokens.data(), effectBinary.data(), effectBinary.size());
  }
  if (!cl.objectFile.empty()) outputs.push_back({cl.objectFile, Bytes(tokens)});
  if (!cl.listingFile.empty()) outputs.push_back({cl.listingFile, listing});
  if (!cl.headerFile.empty()) {
    codegen::Output h;
    h.listing = listing;
    h.tokens = tokens;
    std::string name = cl.variableName.empty() ? "g_" + cl.compile.entry : cl.variableName;
    outputs.push_back({cl.headerFile, codegen::HeaderFile(h, name)});
  }
  bool toStdout = outputs.empty();
  if (!addDepfile()) return o;
  std::string error;
  if (!WriteFilesAtomic(outputs, error)) {
    o.err += "hlslc: error: " + error + "\n\ncompilation failed; no code produced\n";
    o.status = 1;
    return o;
  }
  if (toStdout) o.out = listing;
  return o;
}

}  // namespace hlslc::tool
