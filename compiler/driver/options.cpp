#include "compiler/driver/options.h"

#include <fmt/format.h>

#include <fstream>
#include <sstream>

namespace hlslc::driver {

const char* HelpText() {
  return R"(usage: hlslc [options] <file>                      compile (fxc command line)
       hlslc fit <file.fx> [-E entry] [--stage vs|ps] [--caps card.toml] [--json]
       hlslc fit --profiles [--caps card.toml] [--json] [--sources]
       hlslc render <scene.toml> -o out.png|out.pfm [--probe X,Y] [--stats] [--size WxH]
       hlslc render --ps file[:entry] [-T ps_2_0] [--vs file[:entry]] [--quad] [--const name=v,...]
                    [--texture name=checker|normalmap|cube|constant|file.png] -o out.png
       hlslc asm <file.asm> -o <file.bin>
       hlslc disasm <file.bin>
       hlslc reflect <file.fx|file.hlsl|shader.bin> [/E entry /T profile] [-o file.json]
       hlslc batch <jobs.txt> [-j N] [--keep-going]   many compiles in one process (one command line a line)
       hlslc trade <scene.toml> [--json] [--plot trade.svg] [--heatmaps DIR] [--sweep NAME=LO..HI[:log]]
       hlslc serve [--port 8080] [--host 127.0.0.1]              the playground in a browser (docs/serve.md)

Options (prefix '/' or '-'; values glued or separate: /Tps_2_0 or /T ps_2_0):
  /T <profile>      target: vs_1_1 vs_2_0 vs_2_a vs_2_x vs_2_sw vs_3_0 vs_3_sw ps_1_1 ps_1_2 ps_1_3 ps_1_4
                    ps_2_0 ps_2_a ps_2_b ps_2_x ps_2_sw ps_3_0 ps_3_sw fx_2_0
  /E <name>         entry point (default main)
  /Fo <file>        write the object (bytecode)
  /Fc <file>        write the assembly listing
  /Fh <file>        write a C header with the bytecode (and the listing)
  /Vn <name>        variable name in the /Fh header (default g_<entry>)
  /D <id>=<text>    define a macro
  /I <dir>          add an include directory
  /Zpr /Zpc         row- / column-major matrix packing (default column-major)
  /Gpp              force partial precision (_pp on every pixel shader instruction)
  /Od /O0../O3      disable optimisations / optimisation level (default /O1); /Od implies /Gfp (as fxc)
  /WX               treat warnings as errors
  /P <file>         preprocess to a file (#line directives name the files)
  /Fe <file>        also write the diagnostics to a file (on failure too)
  -MD               also write a Make/Ninja depfile: the first output (/Fo, /Fh, /Fc, /P) depends on the
                    source and every file it #includes; written with the outputs, only on success
  -MF <file>        the depfile's name (default: that output's name + ".d")
  /Ni               number the instructions in the listing (as trailing comments)
  /Vi               print every #include as it is resolved (to stderr)
  /Gec              backwards compatibility: ps_1_x targets compile as ps_2_0 (as fxc)
  /Qstrip_reflect   no constant table (CTAB) in the bytecode
  /Gfp              prefer flow control: every if the profile can branch on and every loop that does not
                    unroll to a constant count stays D3D9 flow control (if/if_comp/setp, rep/loop, break_comp)
  /Gfa              avoid flow control: only [branch]/[loop] and loops that cannot be unrolled stay flow
                    control. Neither: fxc's default (docs/flow-control.md): also `if b#` on bool uniforms in SM3
  /Qstrip_debug     accepted: hlslc writes no debug data
  /Zi /Vd /Op /Ges /Gis /No /Cc /LD /Qstrip_priv
                    accepted for fxc compatibility, without effect (a warning says so)
  /nologo           no banner
  @<file>           read more arguments from a response file
  --diagnostics-format=fxc|clang|json|sarif   (sarif: a SARIF 2.1.0 log; all of them on stderr and to /Fe)
  --color=auto|always|never (NO_COLOR in the environment turns colour off)
  --dump-ir         print the IR after every pass that changed it (to stderr)
  --help, --version
  --                end of options
)";
}

namespace {

std::vector<std::string> ExpandResponseFiles(const std::vector<std::string>& args, std::vector<std::string>& errors,
                                             int depth = 0) {
  std::vector<std::string> out;
  for (const std::string& a : args) {
    if (a.size() > 1 && a[0] == '@') {
      std::ifstream in(a.substr(1));
      if (!in || depth > 8) {
        errors.push_back(fmt::format("cannot read response file '{}'", a.substr(1)));
        continue;
      }
      std::vector<std::string> words;
      std::string w;
      char c;
      bool quote = false;
      std::string cur;
      bool have = false;
      while (in.get(c)) {
        if (c == '"') {
          quote = !quote;
          have = true;
          continue;
        }
        if (!quote && std::isspace(static_cast<unsigned char>(c))) {
          if (have) words.push_back(cur);
          cur.clear();
          have = false;
          continue;
        }
        cur += c;
        have = true;
      }
      if (have) words.push_back(cur);
      auto nested = ExpandResponseFiles(words, errors, depth + 1);
      out.insert(out.end(), nested.begin(), nested.end());
      continue;
    }
    out.push_back(a);
  }
  return out;
}

}  // namespace

CommandLine ParseCommandLine(const std::vector<std::string>& rawArgs) {
  CommandLine cl;
  std::vector<std::string> args = ExpandResponseFiles(rawArgs, cl.errors);
  // Options with a value; the value may be glued (/Tps_2_0) or follow as the next argument.
  static const char* kValued[] = {"Fo", "Fc", "Fh", "Vn", "Fe", "MF", "P", "T", "E", "D", "I"};
  static const char* kFlags[] = {"Zpr", "Zpc", "Gpp", "Od", "O0", "O1", "O2", "O3", "WX", "nologo", "Ni", "Gec",
                                 "Gfa", "Gfp", "Vi", "Qstrip_reflect", "Qstrip_debug", "?", "MD",
                                 // accepted for fxc compatibility, without effect (a warning says so)
                                 "Zi", "Vd", "Ges", "Gis", "Op", "No", "Cc", "LD", "Qstrip_priv"};
  bool endOfOptions = false;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (!endOfOptions && a == "--") {
      endOfOptions = true;
      continue;
    }
    if (!endOfOptions && a.rfind("--", 0) == 0) {
      if (a == "--help") cl.help = true;
      else if (a == "--version") cl.version = true;
      else if (a == "--dump-ir") cl.compile.traceIr = true;
      else if (a == "--sema-unroll") cl.compile.unrollPass = false;  // hidden: docs/architecture.md "Passes"
      else if (a.rfind("--diagnostics-format=", 0) == 0) {
        std::string f = a.substr(21);
        if (f == "fxc" || f == "msvc") cl.diagFormat = DiagFormat::Fxc;
        else if (f == "clang") cl.diagFormat = DiagFormat::Clang;
        else if (f == "json") cl.diagFormat = DiagFormat::Json;
        else if (f == "sarif") cl.diagFormat = DiagFormat::Sarif;
        else cl.errors.push_back(fmt::format("unknown diagnostics format '{}'", f));
      } else if (a.rfind("--color=", 0) == 0) {
        cl.color = a.substr(8);
      } else {
        cl.errors.push_back(fmt::format("unknown option '{}'", a));
      }
      continue;
    }
    bool optionLike = !endOfOptions && a.size() > 1 && (a[0] == '/' || a[0] == '-');
    if (optionLike) {
      std::string body = a.substr(1);
      bool matched = false;
      for (const char* f : kFlags) {
        if (body != f) continue;
        matched = true;
        std::string s = f;
        if (s == "Zpr") cl.compile.rowMajor = true;
        else if (s == "Zpc") cl.compile.rowMajor = false;
        else if (s == "Od") {
          cl.compile.optLevel = 0;
          cl.compile.disableOptimizations = true;  // fxc: "/Od implies /Gfp"
        } else if (s == "O0") cl.compile.optLevel = 0;
        else if (s[0] == 'O' && s.size() == 2 && s[1] >= '0' && s[1] <= '3') cl.compile.optLevel = s[1] - '0';
        else if (s == "WX") cl.compile.warningsAsErrors = true;
        else if (s == "nologo") cl.nologo = true;
        else if (s == "Gpp") cl.compile.partialPrecision = true;
        else if (s == "?") cl.help = true;
        else if (s == "Ni") cl.numberInstructions = true;
        else if (s == "Gec") cl.compile.upgradePs1x = true;
        else if (s == "Vi") cl.compile.traceIncludes = true;
        else if (s == "MD") cl.depfile = true;
        else if (s == "Qstrip_reflect") cl.compile.stripReflection = true;
        else if (s == "Qstrip_debug") {
          // hlslc writes no debug information, so there is nothing to strip
        } else if (s == "Gfa" || s == "Gfp") {
          // /Gfa avoids flow control, /Gfp prefers it (sema::FlowPolicy); the last one given counts
          cl.compile.preferFlowControl = s == "Gfp";
          cl.compile.avoidFlowControl = s == "Gfa";
        } else {
          static const std::pair<const char*, const char*> kWhy[] = {
              {"Zi", "hlslc writes no debug information"},
              {"Vd", "hlslc always validates its output"},
              {"Ges", "hlslc has no separate strict mode"},
              {"Gis", "hlslc has no separate IEEE strictness mode"},
              {"Op", "hlslc generates no preshaders"},
              {"No", "instruction byte offsets are not printed"},
              {"Cc", "the listing is plain text"},
              {"LD", "there is no D3DX DLL to choose"},
              {"Qstrip_priv", "hlslc writes no private data"}};
          for (auto& [o, why] : kWhy)
            if (s == o) cl.warnings.push_back(fmt::format("option '{}' has no effect: {}", a, why));
        }
      }
      for (const char* v : kValued) {
        if (matched) break;
        std::string name = v;
        if (body.compare(0, name.size(), name) != 0) continue;
        // /P and /D /I /T /E must not swallow longer flags such as /Gpp (handled above) or paths like /tmp/x
        std::string value = body.substr(name.size());
        if (!value.empty() && value[0] == ':') value = value.substr(1);
        if (value.empty()) {
          if (i + 1 >= args.size()) {
            cl.errors.push_back(fmt::format("option '{}' needs a value", a));
            matched = true;
            break;
          }
          value = args[++i];
        } else if (a[0] == '/' && (name == "T" || name == "E" || name == "D" || name == "I" || name == "P")) {
          // A glued value after '/' could be a Unix path (/tmp/x.fx): accept it only for a plausible value.
          bool plausible = value.find('/') == std::string::npos;
          if (!plausible) break;
        }
        matched = true;
        if (name == "Fo") cl.objectFile = value;
        else if (name == "Fe") cl.errorFile = value;
        else if (name == "MF") cl.depFile = value;
        else if (name == "Fc") cl.listingFile = value;
        else if (name == "Fh") cl.headerFile = value;
        else if (name == "Vn") cl.variableName = value;
        else if (name == "P") {
          cl.preprocessFile = value;
          cl.compile.preprocessOnly = true;
        } else if (name == "T") cl.compile.target = value;
        else if (name == "E") cl.compile.entry = value;
        else if (name == "I") cl.compile.includeDirs.push_back(value);
        else if (name == "D") {
          size_t eq = value.find('=');
          if (eq == std::string::npos) cl.compile.defines.push_back({value, "1"});
          else cl.compile.defines.push_back({value.substr(0, eq), value.substr(eq + 1)});
        }
        break;
      }
      if (matched) continue;
      // '/' + unknown: a path when it has more than one component or names an existing file (/x.fx), else an
      // unknown option (/Qfoo, /Fx), which is an error rather than a second input file.
      bool path = a[0] == '/' && (body.find('/') != std::string::npos || std::ifstream(a).good());
      if (!path) {
        cl.errors.push_back(fmt::format("unknown option '{}'", a));
        continue;
      }
    }
    if (!cl.input.empty()) {
      cl.errors.push_back(fmt::format("more than one input file ('{}' and '{}')", cl.input, a));
      continue;
    }
    cl.input = a;
  }
  if (!cl.depFile.empty() && !cl.depfile)
    cl.warnings.push_back("option '-MF' has no effect without -MD (as in gcc and clang)");
  return cl;
}

}  // namespace hlslc::driver
