// fxc-compatible command line: /T /E /Fo /Fc /Fh /Vn /D /I /Zpr /Zpc /Gpp /Od /O0-/O3 /WX /nologo /P, with '/' or
// '-' prefixes, glued or separate values, @responsefile, --help, --version and '--'. An argument starting with
// '/' is an option only when it names a known option, so Unix absolute paths work anywhere.
#pragma once
#include <string>
#include <vector>

#include "compiler/driver/driver.h"

namespace hlslc::driver {

struct CommandLine {
  CompileOptions compile;
  std::string input;
  std::string objectFile, listingFile, headerFile, variableName, preprocessFile;
  std::string errorFile;           // /Fe: the diagnostics are also written here
  bool numberInstructions = false; // /Ni: instruction numbers in the listing
  bool depfile = false;            // -MD: write a Make/Ninja depfile with the outputs
  std::string depFile;             // -MF: its name (default: the first output's name + ".d")
  std::vector<std::string> warnings;  // fxc options that hlslc accepts without effect, one line each
  bool nologo = false, help = false, version = false;
  DiagFormat diagFormat = DiagFormat::Fxc;
  std::string color = "auto";  // auto, always, never
  std::vector<std::string> errors;
};

CommandLine ParseCommandLine(const std::vector<std::string>& args);
const char* HelpText();

}  // namespace hlslc::driver
