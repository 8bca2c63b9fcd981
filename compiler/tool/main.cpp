// hlslc: the command-line tool. Thin: the subcommands, else one compile (compile_job.cpp, shared with batch).
#include <unistd.h>

#include <cstdio>
#include <cstdlib>

#include "compiler/tool/commands.h"
#include "compiler/tool/compile_job.h"

using namespace hlslc;

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (!args.empty() && args[0] == "disasm") return tool::Disasm({args.begin() + 1, args.end()});
  if (!args.empty() && args[0] == "render") return tool::Render({args.begin() + 1, args.end()});
  if (!args.empty() && args[0] == "asm") return tool::Asm({args.begin() + 1, args.end()});
  if (!args.empty() && args[0] == "fit") return tool::Fit({args.begin() + 1, args.end()});
  if (!args.empty() && args[0] == "serve") return tool::Serve({args.begin() + 1, args.end()});
  if (!args.empty() && args[0] == "trade") return tool::Trade({args.begin() + 1, args.end()});
  if (!args.empty() && args[0] == "reflect") return tool::Reflect({args.begin() + 1, args.end()});
  if (!args.empty() && args[0] == "batch") return tool::Batch({args.begin() + 1, args.end()});
  tool::JobEnv env;
  env.stderrIsTerminal = isatty(2);
  env.noColor = std::getenv("NO_COLOR") != nullptr;
  tool::JobOutput o = tool::CompileJob(args, env);
  std::fputs(o.err.c_str(), stderr);
  std::fputs(o.out.c_str(), stdout);
  return o.status;
}
