// One compile command line (`hlslc [options] <file>`) to its outputs: the code that `hlslc` itself and
// `hlslc batch` share. It prints nothing: what hlslc would print on stdout and stderr comes back as text, so
// that a batch can print each job's diagnostics together and in job order. No global state: any number of
// jobs may run at once on different threads.
#pragma once
#include <string>
#include <vector>

namespace hlslc::tool {

struct JobEnv {
  bool stderrIsTerminal = false;  // --color=auto colours only on a terminal
  bool noColor = false;           // NO_COLOR is set
  // Relative paths of the command line (the input, /Fo /Fc /Fh /Fe /P -MF, /I, @response files) are taken
  // relative to this directory; empty = as given (relative to the working directory).
  std::string baseDir;
};

struct JobOutput {
  int status = 0;   // hlslc's exit status: 0 ok, 1 compilation failed, 2 bad command line
  std::string out;  // stdout (the listing when no output file is named, --help, --version)
  std::string err;  // stderr (diagnostics)
};

// `args` is the command line without the program name.
JobOutput CompileJob(const std::vector<std::string>& args, const JobEnv& env);

// The depfile (Make/Ninja syntax): `target: prerequisites...`, one a line, with spaces, '#' and '$' escaped.
// Returns false (with `error`) for a name that cannot be written in that syntax (a newline).
bool DepfileText(const std::string& target, const std::vector<std::string>& prerequisites, std::string& text,
                 std::string& error);

}  // namespace hlslc::tool
