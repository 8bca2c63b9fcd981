// The playground's JSON endpoints: /api/compile, /api/fit, /api/render, /api/trade (docs/serve.md).
// Requests are parsed with nlohmann-json without exceptions; every field is type-checked before it is read, and
// every answer is dumped with invalid UTF-8 replaced, so no input makes a handler throw.
#include <fmt/format.h>

#include <cerrno>
#include <chrono>
#include <limits>
#include <nlohmann/json.hpp>

#include "compiler/driver/driver.h"
#include "compiler/driver/fit.h"
#include "compiler/scene/scene.h"
#include "compiler/serve/serve.h"
#include "compiler/trade/trade.h"

namespace hlslc::serve {

namespace {

using nlohmann::json;
constexpr const char* kFile = "playground.fx";  // the name the source has in diagnostics

std::string Dump(const json& j) { return j.dump(-1, ' ', false, json::error_handler_t::replace); }

Response Error(int status, const std::string& message) {
  return {status, "application/json", Dump(json{{"ok", false}, {"error", message}})};
}

Response Ok(const json& j) { return {200, "application/json", Dump(j)}; }

// The source is served from memory; every other file (an #include) is refused.
std::optional<std::string> ReadOnlySource(const std::string& source, const std::string& path) {
  if (path == kFile) return source;
  errno = EACCES;
  return std::nullopt;
}

struct Common {
  std::string source;
  std::vector<std::pair<std::string, std::string>> defines;
};

// Parses the body and the fields every endpoint shares. Returns an error response, or nullopt on success.
std::optional<Response> ParseCommon(const std::string& body, const Limits& limits, json& req, Common& c) {
  req = json::parse(body, nullptr, false);
  if (req.is_discarded()) return Error(400, "the request body is not valid JSON");
  if (!req.is_object()) return Error(400, "the request body must be a JSON object");
  if (!req.contains("source") || !req["source"].is_string()) return Error(400, "'source' (a string) is required");
  c.source = req["source"].get<std::string>();
  if (c.source.size() > limits.maxSource)
    return Error(400, fmt::format("'source' is {} bytes, over the limit of {}", c.source.size(), limits.maxSource));
  if (req.contains("defines")) {
    const json& d = req["defines"];
    if (!d.is_object()) return Error(400, "'defines' must be an object {\"NAME\": \"value\"}");
    for (auto it = d.begin(); it != d.end(); ++it) {
      if (it.value().is_string()) c.defines.emplace_back(it.key(), it.value().get<std::string>());
      else if (it.value().is_number()) c.defines.emplace_back(it.key(), it.value().dump());
      else return Error(400, fmt::format("define '{}' must be a string or a number", it.key()));
    }
  }
  return std::nullopt;
}

// Reads an optional string field; an error response when it has the wrong type.
std::optional<Response> StringField(const json& req, const char* key, std::string& out) {
  if (!req.contains(key)) return std::nullopt;
  if (!req[key].is_string()) return Error(400, fmt::format("'{}' must be a string", key));
  out = req[key].get<std::string>();
  return std::nullopt;
}

const char* SeverityName(Severity s) { return s == Severity::Error ? "error" : s == Severity::Warning ? "warning" : "note"; }

json Diagnostics(const SourceManager& sm, const DiagEngine& diags) {
  json out = json::array();
  for (const Diagnostic& d : diags.All()) {
    json j{{"file", d.loc.Valid() ? sm.Name(d.loc.file) : ""},
           {"line", d.loc.line},
           {"col", d.loc.col},
           {"endCol", d.loc.endCol},
           {"code", d.code ? fmt::format("X{}", d.code) : ""},
           {"severity", SeverityName(d.severity)},
           {"message", d.message},
           {"text", diags.Format(d, DiagFormat::Fxc, false)}};
    out.push_back(std::move(j));
  }
  return out;
}

json Slots(const isa::SlotCount& s) {
  return json{{"total", s.Total()}, {"alu", s.arithmetic + s.flow}, {"tex", s.texture}};
}

json ControlsJson(const std::vector<Control>& controls) {
  json out = json::array();
  for (const Control& c : controls)
    out.push_back(json{{"name", c.name}, {"type", c.type}, {"components", c.components}, {"label", c.label},
                       {"widget", c.widget}, {"min", c.min}, {"max", c.max}, {"step", c.step}, {"values", c.values},
                       {"line", c.line}});
  return out;
}

double Millis(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

Response ApiCompile(const std::string& body, const Limits& limits) {
  auto t0 = std::chrono::steady_clock::now();
  json req;
  Common c;
  if (auto e = ParseCommon(body, limits, req, c)) return *e;
  std::string entry = "main", profile;
  if (auto e = StringField(req, "entry", entry)) return *e;
  if (auto e = StringField(req, "profile", profile)) return *e;
  if (profile.empty()) return Error(400, "'profile' (vs_1_1 ... ps_3_0, fx_2_0) is required");
  bool gpp = false;
  if (req.contains("partialPrecision")) {
    if (!req["partialPrecision"].is_boolean()) return Error(400, "'partialPrecision' must be true or false");
    gpp = req["partialPrecision"].get<bool>();
  }
  SourceManager sm;
  DiagEngine diags(sm);
  driver::CompileOptions o;
  o.file = kFile;
  o.target = profile;
  o.entry = entry;
  o.defines = c.defines;
  o.partialPrecision = gpp;
  o.readFile = [&](const std::string& p) { return ReadOnlySource(c.source, p); };
  driver::CompileResult r = driver::Compile(c.source, o, sm, diags);
  json shaders = json::array();
  std::string listing;
  isa::SlotCount total;
  for (const driver::ShaderResult& s : r.shaders) {
    shaders.push_back(json{{"label", s.label}, {"profile", s.profile}, {"entry", s.entry}, {"listing", s.listing},
                           {"slots", Slots(s.slots)}, {"temps", s.temps}, {"fits", s.fits}});
    if (r.shaders.size() > 1) listing += fmt::format("// {}: {} {}\n", s.label, s.entry, s.profile);
    listing += s.listing;
    total.arithmetic += s.slots.arithmetic;
    total.texture += s.slots.texture;
    total.flow += s.slots.flow;
  }
  Outline outline = OutlineOf(c.source, c.defines);
  json out{{"ok", r.ok},
           {"listing", r.ok ? listing : ""},
           {"slots", r.ok ? Slots(total) : json(nullptr)},
           {"shaders", shaders},
           {"diagnostics", Diagnostics(sm, diags)},
           {"functions", outline.functions},
           {"techniques", outline.techniques},
           {"controls", ControlsJson(Controls(c.source, c.defines))},
           {"ms", Millis(t0)}};
  return Ok(out);
}

Response ApiFit(const std::string& body, const Limits& limits) {
  auto t0 = std::chrono::steady_clock::now();
  json req;
  Common c;
  if (auto e = ParseCommon(body, limits, req, c)) return *e;
  driver::FitOptions fo;
  fo.compile.file = kFile;
  fo.compile.defines = c.defines;
  fo.compile.readFile = [&](const std::string& p) { return ReadOnlySource(c.source, p); };
  if (auto e = StringField(req, "entry", fo.entry)) return *e;  // none: every shader of the effect, or main
  std::string stage;
  if (auto e = StringField(req, "stage", stage)) return *e;
  if (stage == "vs") fo.stage = isa::ShaderType::Vertex;
  else if (stage == "ps") fo.stage = isa::ShaderType::Pixel;
  else if (!stage.empty()) return Error(400, "'stage' must be \"vs\" or \"ps\"");
  std::string error;
  std::vector<driver::FitEntry> entries = driver::Fit(c.source, fo, error);
  if (!error.empty()) return Ok(json{{"ok", false}, {"error", error}, {"ms", Millis(t0)}});
  json table = json::parse(driver::FormatFit(kFile, entries, nullptr, true), nullptr, false);
  if (table.is_discarded()) return Error(500, "internal error: the fit report is not valid JSON");
  return Ok(json{{"ok", true}, {"entries", table}, {"ms", Millis(t0)}});
}

std::string Base64(const std::string& in) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  for (size_t i = 0; i < in.size(); i += 3) {
    uint32_t n = uint32_t(uint8_t(in[i])) << 16;
    if (i + 1 < in.size()) n |= uint32_t(uint8_t(in[i + 1])) << 8;
    if (i + 2 < in.size()) n |= uint32_t(uint8_t(in[i + 2]));
    out += kAlphabet[(n >> 18) & 63];
    out += kAlphabet[(n >> 12) & 63];
    out += i + 1 < in.size() ? kAlphabet[(n >> 6) & 63] : '=';
    out += i + 2 < in.size() ? kAlphabet[n & 63] : '=';
  }
  return out;
}

// A JSON number as a float: beyond the float range it is an infinity (a plain conversion would be undefined).
float ToFloat(const json& v) {
  double d = v.get<double>();
  if (d > double(std::numeric_limits<float>::max())) return std::numeric_limits<float>::infinity();
  if (d < -double(std::numeric_limits<float>::max())) return -std::numeric_limits<float>::infinity();
  return float(d);
}

// {"entry": "PS", "profile": "ps_2_0"} into a scene shader slot.
std::optional<Response> ShaderField(const json& req, const char* key, scene::ShaderSource& s) {
  if (!req.contains(key)) return std::nullopt;
  const json& j = req[key];
  if (!j.is_object() || !j.contains("entry") || !j["entry"].is_string() || !j.contains("profile") || !j["profile"].is_string())
    return Error(400, fmt::format("'{}' must be {{\"entry\": \"name\", \"profile\": \"...\"}}", key));
  s.file = kFile;
  s.entry = j["entry"].get<std::string>();
  s.profile = j["profile"].get<std::string>();
  return std::nullopt;
}

// The scene of a render or trade request: the source from memory, a sphere (or the mesh asked for), the
// parameters and a procedural texture for every sampler. `c` must outlive the scene (its reader reads c.source).
std::optional<Response> BuildScene(const json& req, const Common& c, const Limits& limits, scene::Scene& sc) {
  sc.readFile = [&](const std::string& p) { return ReadOnlySource(c.source, p); };
  sc.strictNames = false;
  sc.defines = c.defines;
  sc.segments = {64, 32};
  if (auto e = StringField(req, "technique", sc.technique)) return *e;
  if (auto e = ShaderField(req, "vs", sc.vs)) return *e;
  if (auto e = ShaderField(req, "ps", sc.ps)) return *e;
  if (sc.ps.file.empty() && !sc.vs.file.empty()) return Error(400, "'vs' needs a 'ps'");
  if (sc.ps.file.empty()) sc.effect = kFile;  // an effect: its technique (or the first)
  for (const char* key : {"width", "height"}) {
    if (!req.contains(key)) continue;
    if (!req[key].is_number_integer()) return Error(400, fmt::format("'{}' must be an integer", key));
    long long v = req[key].get<long long>();
    if (v < 1 || v > limits.maxSide) return Error(400, fmt::format("'{}' must be from 1 to {} (got {})", key, limits.maxSide, v));
    (key[0] == 'w' ? sc.width : sc.height) = int(v);
  }
  std::string precision = "fp32", math = "exact", mesh = "sphere";
  if (auto e = StringField(req, "precision", precision)) return *e;
  if (auto e = StringField(req, "math", math)) return *e;
  if (auto e = StringField(req, "mesh", mesh)) return *e;
  auto p = vm::ParsePrecision(precision);
  if (!p) return Error(400, fmt::format("'precision' must be fp32, fp24, fp16, pp or ref (got \"{}\")", precision));
  auto m = vm::ParseMathMode(math);
  if (!m) return Error(400, fmt::format("'math' must be exact or d3d9 (got \"{}\")", math));
  sc.numerics = {*p, *m};
  if (mesh != "sphere" && mesh != "cube" && mesh != "torus" && mesh != "plane" && mesh != "quad")
    return Error(400, fmt::format("'mesh' must be sphere, cube, torus, plane or quad (got \"{}\")", mesh));
  sc.meshKind = mesh;
  sc.quad = mesh == "quad";
  if (req.contains("params")) {
    const json& params = req["params"];
    if (!params.is_object()) return Error(400, "'params' must be an object {\"name\": number or [numbers]}");
    for (auto it = params.begin(); it != params.end(); ++it) {
      scene::Param prm;
      prm.name = it.key();
      const json& v = it.value();
      if (v.is_number()) prm.values.push_back(ToFloat(v));
      else if (v.is_string()) prm.semantic = v.get<std::string>();
      else if (v.is_array() && !v.empty() && v.size() <= 64) {
        for (const json& x : v) {
          if (!x.is_number()) return Error(400, fmt::format("parameter '{}': values must be numbers", prm.name));
          prm.values.push_back(ToFloat(x));
        }
      } else {
        return Error(400, fmt::format("parameter '{}' must be a number, 1-64 numbers or a semantic name", prm.name));
      }
      sc.params.push_back(std::move(prm));
    }
  }
  // Every sampler the source declares gets a procedural texture: checker (a sampler3D samples it as a volume of
  // depth 1), or a cube map for samplerCUBE.
  for (const auto& [name, cube] : OutlineOf(c.source, c.defines).samplers) {
    scene::TextureDesc td;
    td.name = name;
    td.procedural = cube ? "cube" : "checker";
    td.width = td.height = 64;
    sc.textures.push_back(td);
  }
  return std::nullopt;
}

Response ApiRender(const std::string& body, const Limits& limits) {
  auto t0 = std::chrono::steady_clock::now();
  json req;
  Common c;
  if (auto e = ParseCommon(body, limits, req, c)) return *e;
  scene::Scene sc;
  if (auto e = BuildScene(req, c, limits, sc)) return *e;
  scene::RenderResult rr;
  std::string error;
  if (!scene::Render(sc, rr, error))
    return Ok(json{{"ok", false}, {"error", error}, {"diagnostics", rr.diagnostics}, {"ms", Millis(t0)}});
  auto files = scene::EncodeImages("render.png", rr.target, error);
  if (files.empty()) return Ok(json{{"ok", false}, {"error", error}, {"ms", Millis(t0)}});
  const vm::DrawStats& s = rr.stats;
  return Ok(json{{"ok", true},
                 {"image", "data:image/png;base64," + Base64(files[0].second)},
                 {"width", sc.width},
                 {"height", sc.height},
                 {"precision", std::string(vm::PrecisionName(sc.numerics.precision))},
                 {"math", std::string(vm::MathModeName(sc.numerics.math))},
                 {"stats", json{{"vertices", s.vertices}, {"triangles", s.triangles}, {"culled", s.culled},
                                {"pixels", s.pixels}, {"quads", s.quads}, {"instructions", s.instructions}}},
                 {"diagnostics", rr.diagnostics},
                 {"ms", Millis(t0)}});
}

// hlslc trade on the request's scene (compiler/trade): each technique of the effect (or the one named, or the
// pixel shader) at fp32, fp24, fp16 and pp against the reference at ref; its table, JSON rows and SVG plot.
Response ApiTrade(const std::string& body, const Limits& limits) {
  auto t0 = std::chrono::steady_clock::now();
  json req;
  Common c;
  if (auto e = ParseCommon(body, limits, req, c)) return *e;
  if (!req.contains("width") && !req.contains("height")) req["width"] = req["height"] = 128;
  scene::Scene sc;
  if (auto e = BuildScene(req, c, limits, sc)) return *e;
  if (!sc.effect.empty()) {
    std::vector<std::string> techniques = OutlineOf(c.source, c.defines).techniques;
    if (!sc.technique.empty()) techniques = {sc.technique};
    if (techniques.empty()) return Ok(json{{"ok", false}, {"error", "the effect has no technique (or name a pixel shader with 'ps')"}});
    if (techniques.size() > 8) techniques.resize(8);  // at most 8 x 4 variants
    for (const std::string& t : techniques) {
      scene::Variant v;
      v.name = t;
      v.technique = t;
      sc.variants.push_back(v);
    }
  }
  trade::Request tr;
  tr.precisions = {vm::Precision::Fp32, vm::Precision::Fp24, vm::Precision::Fp16, vm::Precision::Pp};
  tr.repeats = 3;
  trade::Report report;
  std::string error;
  if (!trade::Run(sc, tr, report, error)) return Ok(json{{"ok", false}, {"error", error}, {"ms", Millis(t0)}});
  report.scene = kFile;  // names the table and the plot
  return Ok(json{{"ok", true},
                 {"rows", trade::ToJson(report)},
                 {"table", trade::FormatTable(report)},
                 {"svg", trade::PlotSvg(report)},
                 {"reference", report.reference},
                 {"diagnostics", report.diagnostics},
                 {"ms", Millis(t0)}});
}

}  // namespace

Response HandleApi(const std::string& path, const std::string& body, const Limits& limits) {
  if (path == "/api/compile") return ApiCompile(body, limits);
  if (path == "/api/fit") return ApiFit(body, limits);
  if (path == "/api/render") return ApiRender(body, limits);
  if (path == "/api/trade") return ApiTrade(body, limits);
  return Error(404, fmt::format("no endpoint '{}' (known: /api/compile, /api/fit, /api/render, /api/trade)", path));
}

}  // namespace hlslc::serve
