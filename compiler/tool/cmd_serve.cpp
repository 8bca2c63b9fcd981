// hlslc serve: the live playground in a browser (compiler/serve, docs/serve.md).
#include <cstdio>
#include <cstdlib>
#include <string>

#include "compiler/serve/serve.h"
#include "compiler/tool/commands.h"

namespace hlslc::tool {

namespace {

constexpr const char* kUsage =
    "usage: hlslc serve [--port 8080] [--host 127.0.0.1] [--jobs 2]\n"
    "\n"
    "  Serves the playground: an editor with the listing, slot counts, diagnostics, the fit table and a live\n"
    "  render with controls from the effect's annotations; and its JSON endpoints /api/compile, /api/fit,\n"
    "  /api/render, /api/trade (docs/serve.md).\n"
    "\n"
    "  --port N     the TCP port (default 8080; 0 picks a free one); the URL is printed once listening\n"
    "  --host ADDR  the address to listen on (default 127.0.0.1: this machine only; 0.0.0.0 for every interface)\n"
    "  --jobs N     compile/render requests served at once, 1-64 (default 2); more get 503\n"
    "  --time-limit S  seconds a compile, fit or render may take, 1-600 (default 20; trade 3x); then 504\n"
    "  --help       this text\n"
    "\n"
    "  Limits: request bodies 1 MB (413), sources 256 KB, renders 512x512 (400), 2 GB of memory a request.\n";

bool ParseInt(const std::string& s, int lo, int hi, int& out) {
  if (s.empty() || s.size() > 6) return false;
  for (char c : s)
    if (c < '0' || c > '9') return false;
  int v = std::atoi(s.c_str());
  if (v < lo || v > hi) return false;
  out = v;
  return true;
}

}  // namespace

int Serve(const std::vector<std::string>& args) {
  serve::Options o;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (a != "--port" && a != "--host" && a != "--jobs" && a != "--time-limit") {
      std::fprintf(stderr, "hlslc serve: unknown argument '%s'\n%s", a.c_str(), kUsage);
      return 2;
    }
    if (i + 1 >= args.size()) {
      std::fprintf(stderr, "hlslc serve: %s needs a value\n", a.c_str());
      return 2;
    }
    const std::string& v = args[++i];
    if (a == "--port" && !ParseInt(v, 0, 65535, o.port)) {
      std::fprintf(stderr, "hlslc serve: --port takes a number from 0 to 65535 (got '%s')\n", v.c_str());
      return 2;
    }
    if (a == "--jobs" && !ParseInt(v, 1, 64, o.limits.maxJobs)) {
      std::fprintf(stderr, "hlslc serve: --jobs takes a number from 1 to 64 (got '%s')\n", v.c_str());
      return 2;
    }
    if (a == "--time-limit" && !ParseInt(v, 1, 600, o.limits.maxSeconds)) {
      std::fprintf(stderr, "hlslc serve: --time-limit takes seconds from 1 to 600 (got '%s')\n", v.c_str());
      return 2;
    }
    if (a == "--host") {
      if (v.empty()) {
        std::fprintf(stderr, "hlslc serve: --host needs an address\n");
        return 2;
      }
      o.host = v;
    }
  }
  std::string error;
  bool ok = serve::Run(o, [](const std::string& url) {
    std::printf("hlslc serve: listening on %s\n", url.c_str());
    std::fflush(stdout);
  }, error);
  if (!ok) {
    std::fprintf(stderr, "hlslc serve: error: %s\n", error.c_str());
    return 1;
  }
  return 0;
}

}  // namespace hlslc::tool
