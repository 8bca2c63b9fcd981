// hlslc trade: speed against accuracy of a scene's variants, and --sweep of one scene knob (compiler/trade).
#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "compiler/scene/scene.h"
#include "compiler/tool/commands.h"
#include "compiler/trade/trade.h"

namespace hlslc::tool {

namespace {

constexpr const char* kUsage =
    "usage: hlslc trade scene.toml [--json] [--plot trade.svg] [--heatmaps DIR] [options]\n"
    "       hlslc trade scene.toml --sweep NAME=LO..HI[:log] [--steps N] [--json] [--plot sweep.svg] [options]\n"
    "\n"
    "Renders the scene's variants ([[variants]], else the effect's techniques x fp32/fp24/fp16/pp) and prints for\n"
    "each its profiles, slots (VS + PS), texture fetches, draw time (median) and time ratio against the cheapest,\n"
    "and its error against the reference variant rendered at precision ref.\n"
    "\n"
    "  --json               the report as JSON (a list, one object per variant) instead of the table\n"
    "  --plot FILE.svg      error against cost (log scales, the Pareto front joined); with --sweep, error per step\n"
    "  --heatmaps DIR       a false-colour error image per variant: DIR/<variant>.png\n"
    "  --repeats N          timed draws per variant, interleaved (default 5)\n"
    "  --precisions LIST    run every variant without a precision of its own at each of fp32,fp24,fp16,pp,ref\n"
    "  --variant NAME       only this variant (repeatable); with --sweep: the variant swept (default the reference)\n"
    "  --size WxH           the image size (default the scene's)\n"
    "  --sweep NAME=LO..HI[:log]  vary one knob: world_scale, world_offset, camera_distance, light_angle\n"
    "                       (degrees), or a parameter name (SpecularPower=1..1000:log); each precision\n"
    "                       against ref at every step (table, JSON, --plot)\n"
    "  --steps N            sweep steps (default 9)\n"
    "  --light NAME         the parameter light_angle turns (default vecLightDir)\n"
    "  --threshold X        the sweep's 'error grows' level (default 2/255: more than one 8-bit step)\n"
    "  --help               this text\n"
    "Keys, metrics and the colour scale: docs/accuracy.md (Trade-offs).\n";

// A progress bar on stderr: only on a terminal, and only once the run has taken more than a second.
struct ProgressBar {
  bool tty = isatty(2) != 0;
  bool shown = false;
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  void Update(int done, int total) {
    if (!tty || total <= 0) return;
    if (!shown && std::chrono::steady_clock::now() - start < std::chrono::seconds(1)) return;
    shown = true;
    const int width = 30, filled = done * width / total;
    std::fprintf(stderr, "\rhlslc trade: [%s%s] %d/%d renders", std::string(size_t(filled), '#').c_str(),
                 std::string(size_t(width - filled), ' ').c_str(), done, total);
    std::fflush(stderr);
  }
  void Clear() {
    if (shown) std::fputs("\r\033[K", stderr);
    shown = false;
  }
};

bool ParsePrecisions(const std::string& list, std::vector<vm::Precision>& out) {
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ',')) {
    auto p = vm::ParsePrecision(item);
    if (!p) return false;
    out.push_back(*p);
  }
  return !out.empty();
}

}  // namespace

int Trade(const std::vector<std::string>& args) {
  trade::Request req;
  trade::SweepRequest sweep;
  std::string scenePath, plot, heatmaps, sweepSpec;
  std::vector<std::string> variants;
  bool json = false;
  for (const std::string& a : args)
    if (a == "--help" || a == "-h" || a == "/?") {
      std::fputs(kUsage, stdout);
      return 0;
    }
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> std::optional<std::string> {
      if (i + 1 >= args.size()) {
        std::fprintf(stderr, "hlslc trade: '%s' needs a value\n", a.c_str());
        return std::nullopt;
      }
      return args[++i];
    };
    auto integer = [&](int lo, int hi, int& out) {
      auto v = value();
      if (!v) return false;
      char* end = nullptr;
      long n = std::strtol(v->c_str(), &end, 10);
      if (v->empty() || *end || n < lo || n > hi) {
        std::fprintf(stderr, "hlslc trade: %s takes an integer from %d to %d, not '%s'\n", a.c_str(), lo, hi, v->c_str());
        return false;
      }
      out = int(n);
      return true;
    };
    if (a == "--json") {
      json = true;
    } else if (a == "--plot" || a == "--heatmaps" || a == "--sweep" || a == "--variant" || a == "--light") {
      auto v = value();
      if (!v) return 2;
      if (a == "--plot") plot = *v;
      else if (a == "--heatmaps") heatmaps = *v;
      else if (a == "--sweep") sweepSpec = *v;
      else if (a == "--variant") variants.push_back(*v);
      else sweep.light = *v;
    } else if (a == "--repeats") {
      if (!integer(1, 1000, req.repeats)) return 2;
    } else if (a == "--steps") {
      if (!integer(2, 200, sweep.steps)) return 2;
    } else if (a == "--threshold") {
      auto v = value();
      if (!v) return 2;
      char* end = nullptr;
      sweep.threshold = std::strtod(v->c_str(), &end);
      if (v->empty() || *end || !(sweep.threshold > 0) || !std::isfinite(sweep.threshold)) {
        std::fprintf(stderr, "hlslc trade: --threshold takes a positive number, not '%s'\n", v->c_str());
        return 2;
      }
    } else if (a == "--precisions") {
      auto v = value();
      if (!v) return 2;
      if (!ParsePrecisions(*v, req.precisions)) {
        std::fprintf(stderr, "hlslc trade: --precisions takes a list of fp32, fp24, fp16, pp, ref, not '%s'\n", v->c_str());
        return 2;
      }
      sweep.precisions = req.precisions;
    } else if (a == "--size") {
      auto v = value();
      if (!v) return 2;
      int w = 0, h = 0;
      char x = 0, rest = 0;
      if (std::sscanf(v->c_str(), "%d%c%d%c", &w, &x, &h, &rest) != 3 || x != 'x' || w <= 0 || h <= 0 ||
          w > scene::kMaxImageSide || h > scene::kMaxImageSide || int64_t(w) * h > scene::kMaxImagePixels) {
        std::fprintf(stderr, "hlslc trade: --size takes WxH (each side 1..%d, at most %lld pixels), not '%s'\n",
                     scene::kMaxImageSide, (long long)scene::kMaxImagePixels, v->c_str());
        return 2;
      }
      req.size = sweep.size = std::array<int, 2>{w, h};
    } else if (!a.empty() && a[0] == '-') {
      std::fprintf(stderr, "hlslc trade: unknown option '%s' (hlslc trade --help lists them)\n", a.c_str());
      return 2;
    } else if (scenePath.empty()) {
      scenePath = a;
    } else {
      std::fprintf(stderr, "hlslc trade: more than one scene file\n");
      return 2;
    }
  }
  if (scenePath.empty()) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  if (!plot.empty() && (plot.size() < 5 || plot.compare(plot.size() - 4, 4, ".svg") != 0)) {
    std::fprintf(stderr, "error: cannot write '%s': the plot must be an .svg file\n", plot.c_str());
    return 1;
  }
  std::error_code ec;
  if (!heatmaps.empty() && std::filesystem::exists(heatmaps, ec) && !std::filesystem::is_directory(heatmaps, ec)) {
    std::fprintf(stderr, "error: cannot write heatmaps to '%s': Not a directory\n", heatmaps.c_str());
    return 1;
  }
  ProgressBar bar;
  std::string error, text;
  std::vector<std::pair<std::string, std::string>> files;
  if (!sweepSpec.empty()) {
    if (!heatmaps.empty()) {
      std::fprintf(stderr, "hlslc trade: --heatmaps is not available with --sweep\n");
      return 2;
    }
    if (variants.size() > 1) {
      std::fprintf(stderr, "hlslc trade: --sweep takes one --variant\n");
      return 2;
    }
    if (!trade::ParseSweep(sweepSpec, sweep, error)) {
      std::fprintf(stderr, "hlslc trade: %s\n", error.c_str());
      return 2;
    }
    sweep.scenePath = scenePath;
    if (!variants.empty()) sweep.variant = variants[0];
    sweep.progress = [&](int done, int total) { bar.Update(done, total); };
    trade::SweepReport report;
    bool ok = trade::Sweep(sweep, report, error);
    bar.Clear();
    if (!ok) {
      std::fprintf(stderr, "%s\n", error.c_str());
      return 1;
    }
    text = json ? trade::ToJson(report).dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n" : trade::FormatTable(report);
    if (!plot.empty()) files.push_back({plot, trade::PlotSvg(report)});
  } else {
    req.scenePath = scenePath;
    req.only = variants;
    req.keepErrorImages = !heatmaps.empty();
    req.progress = [&](int done, int total) { bar.Update(done, total); };
    trade::Report report;
    bool ok = trade::Run(req, report, error);
    bar.Clear();
    if (!ok) {
      std::fprintf(stderr, "%s\n", error.c_str());
      return 1;
    }
    std::fputs(report.diagnostics.c_str(), stderr);
    text = json ? trade::ToJson(report).dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n" : trade::FormatTable(report);
    if (!plot.empty()) files.push_back({plot, trade::PlotSvg(report)});
    if (!heatmaps.empty()) {
      std::filesystem::create_directories(heatmaps, ec);
      if (ec) {
        std::fprintf(stderr, "error: cannot create '%s': %s\n", heatmaps.c_str(), ec.message().c_str());
        return 1;
      }
      if (!trade::Heatmaps(report, heatmaps, files, error)) {
        std::fprintf(stderr, "error: %s\n", error.c_str());
        return 1;
      }
    }
  }
  if (!scene::WriteFiles(files, error)) {
    std::fprintf(stderr, "error: %s\n", error.c_str());
    return 1;
  }
  std::fputs(text.c_str(), stdout);
  return 0;
}

}  // namespace hlslc::tool
