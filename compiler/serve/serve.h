// hlslc serve: the live playground. One page (compiler/serve/page, embedded at build time) and JSON endpoints
// (/api/compile, /api/fit, /api/render, /api/trade) that the page and scripts use alike (docs/serve.md).
// No global state; nothing here throws to the caller.
#pragma once
#include <cstddef>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace hlslc::serve {

// Request limits (docs/serve.md). Beyond them a request gets a 4xx/503 answer with a JSON error, never a crash.
struct Limits {
  size_t maxBody = size_t(1) << 20;     // request body bytes (413 beyond)
  size_t maxSource = size_t(256) << 10; // the `source` field (400 beyond)
  int maxSide = 512;                    // render width and height (400 beyond)
  int maxJobs = 2;                      // compile/fit/render/trade requests at once (503 beyond)
  int maxSeconds = 20;                  // a compile, fit or render (trade: 3 times this); then 504
  size_t maxMemory = size_t(2) << 30;   // address space of the process serving one request (not under ASan)
};

struct Response {
  int status = 200;
  std::string type = "application/json";
  std::string body;
};

// One API request: `path` is "/api/compile" etc., `body` the JSON request. Unknown paths get 404.
Response HandleApi(const std::string& path, const std::string& body, const Limits& limits);
// HandleApi in a child process (fork) under the time and memory limits: past maxSeconds the child is killed and
// the answer is 504; a child that runs out of memory or dies answers 500. The server uses this.
Response HandleApiIsolated(const std::string& path, const std::string& body, const Limits& limits);

// A control the page shows for an effect parameter, from its annotations (UIName, UIWidget = "slider" | "color",
// UIMin, UIMax, UIStep, as FX Composer and RenderMonkey read them) and its type and default value. Every
// uniform float/half/int/bool scalar or vector without a semantic gets one (it needs a value to render);
// UIWidget = "None" hides a parameter that has a default.
struct Control {
  std::string name;    // the parameter
  std::string type;    // float, float3, ...
  int components = 1;  // 1..4
  std::string label;   // UIName, else the name
  std::string widget;  // slider | color | number
  double min = 0, max = 1, step = 0;  // step 0: continuous
  std::vector<double> values;         // the default value (zeros when the source gives none)
  int line = 0;                       // declaration line
};

// The controls of `source` (preprocessed with `defines`, no #include files). The one place the playground reads
// annotations: when compiler/reflect lands this becomes a call to it.
std::vector<Control> Controls(const std::string& source, const std::vector<std::pair<std::string, std::string>>& defines);

// Names in the source for the page's pickers: functions (entry points) and techniques; and the samplers, which
// the render binds to procedural textures.
struct Outline {
  std::vector<std::string> functions, techniques;
  std::vector<std::pair<std::string, bool>> samplers;  // name, samplerCUBE
};
Outline OutlineOf(const std::string& source, const std::vector<std::pair<std::string, std::string>>& defines);

// The embedded page assets (compiler/serve/page, generated into assets.cpp by embed.cmake).
struct Asset {
  std::string_view path;  // "/", "/app.js", "/style.css"
  std::string_view type;  // MIME type
  std::string_view data;
};
const Asset* FindAsset(std::string_view path);

struct Options {
  std::string host = "127.0.0.1";  // loopback only unless told otherwise
  int port = 8080;                 // 0: any free port
  Limits limits;
};

// Binds, calls `onListening(url)` once the socket is bound, and serves until the process ends. Returns false
// with `error` when it cannot bind or listen.
bool Run(const Options& options, const std::function<void(const std::string& url)>& onListening, std::string& error);

}  // namespace hlslc::serve
