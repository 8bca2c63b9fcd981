// hlslc trade: the variants of a scene, their cost (slots, texture fetches, draw time) and their error against
// the reference render. Output forms (JSON, table) are here; plots and heatmaps in plot.cpp, --sweep in sweep.cpp.
#include "compiler/trade/trade.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "compiler/driver/driver.h"
#include "compiler/support/files.h"
#include "profiles/check.h"

namespace hlslc::trade {

namespace {

constexpr vm::Precision kModels[] = {vm::Precision::Fp32, vm::Precision::Fp24, vm::Precision::Fp16, vm::Precision::Pp};

// The techniques of the scene's effect, in file order.
bool Techniques(const scene::Scene& sc, std::vector<std::string>& out, std::string& error) {
  std::string src, diagnostics;
  driver::CompileResult r;
  if (!scene::CompileEffect(sc, src, r, diagnostics, error)) {
    error = diagnostics + "error: " + error;
    return false;
  }
  for (const auto& s : r.shaders)
    if (std::find(out.begin(), out.end(), s.technique) == out.end()) out.push_back(s.technique);
  return true;
}

struct Cost {
  std::string profile;
  int slots = 0, texture = 0;
};

Cost Measure(const std::vector<uint32_t>& tokens) {
  Cost c;
  isa::DecodeError de;
  auto p = isa::Decode(tokens, de);
  if (!p) return c;
  c.profile = p->version.Name();
  if (const profiles::Profile* prof = profiles::FindProfile(c.profile)) {
    profiles::Usage u = profiles::Check(*p, *prof).usage;
    c.slots = u.Total();
    c.texture = u.texture;
  } else {
    isa::SlotCount s = isa::CountSlots(*p);
    c.slots = s.Total();
    c.texture = s.texture;
  }
  return c;
}

std::string What(const scene::Scene& s) {
  if (!s.ps.file.empty()) return fmt::format("{}:{}", s.ps.file, s.ps.entry);
  return s.technique.empty() ? s.effect : "technique " + s.technique;
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  size_t n = v.size();
  return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

std::string Num(double v, const char* spec) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return fmt::format(fmt::runtime(spec), v);
}

}  // namespace

bool Compare(const vm::Target& ref, const vm::Target& img, ErrorStats& out, std::string& error, std::vector<float>* perPixel) {
  if (ref.width != img.width || ref.height != img.height || ref.rgba.size() != img.rgba.size()) {
    error = fmt::format("images differ in size ({}x{} against {}x{})", img.width, img.height, ref.width, ref.height);
    return false;
  }
  out = {};
  const size_t n = size_t(ref.width) * size_t(ref.height);
  if (perPixel) perPixel->assign(n, 0.f);
  double sum = 0, sq = 0;
  for (size_t i = 0; i < n; ++i) {
    double worst = 0;
    bool nonfinite = false;
    for (size_t c = 0; c < 3; ++c) {
      float a = img.rgba[i * 4 + c], b = ref.rgba[i * 4 + c];
      nonfinite = nonfinite || !std::isfinite(a);
      double e;
      if (std::isnan(a) || std::isnan(b)) {
        e = std::isnan(a) && std::isnan(b) ? 0 : 1;
      } else {
        double ca = std::clamp(double(a), 0.0, 1.0), cb = std::clamp(double(b), 0.0, 1.0);
        e = std::fabs(ca - cb);
      }
      worst = std::max(worst, e);
      sum += e;
      sq += e * e;
    }
    out.maxAbs = std::max(out.maxAbs, worst);
    if (worst >= 1.0 / 255) ++out.pixelsOff;
    if (nonfinite) ++out.nonfinitePixels;
    if (perPixel) (*perPixel)[i] = nonfinite ? std::numeric_limits<float>::quiet_NaN() : float(worst);
  }
  const double count = double(n) * 3;
  out.meanAbs = n ? sum / count : 0;
  out.mse = n ? sq / count : 0;
  out.psnrDb = out.mse > 0 ? 10 * std::log10(1 / out.mse) : std::numeric_limits<double>::infinity();
  return true;
}

bool ExpandVariants(const scene::Scene& sc, const Request& req, std::vector<scene::Variant>& out, std::string& error) {
  std::vector<scene::Variant> base = sc.variants;
  const bool fromScene = !base.empty();
  if (!fromScene) {
    std::vector<std::string> techniques;
    if (!sc.effect.empty()) {
      if (!Techniques(sc, techniques, error)) return false;
      if (!sc.technique.empty()) techniques = {sc.technique};  // the scene names one
    }
    if (techniques.empty()) {
      scene::Variant v;
      v.name = sc.ps.file.empty() ? "scene" : std::filesystem::path(sc.ps.file).stem().string();
      base.push_back(v);
    }
    for (const std::string& t : techniques) {
      scene::Variant v;
      v.name = t;
      v.technique = t;
      base.push_back(v);
    }
  }
  std::vector<vm::Precision> models = req.precisions;
  if (models.empty() && !fromScene) models.assign(std::begin(kModels), std::end(kModels));
  out.clear();
  for (const scene::Variant& v : base) {
    if (v.precision || models.empty()) {
      out.push_back(v);
      continue;
    }
    for (vm::Precision p : models) {
      scene::Variant e = v;
      e.name = fmt::format("{}/{}", v.name, vm::PrecisionName(p));
      e.precision = p;
      out.push_back(e);
    }
  }
  if (!req.only.empty()) {
    std::vector<scene::Variant> kept;
    for (const std::string& name : req.only) {
      auto it = std::find_if(out.begin(), out.end(), [&](const scene::Variant& v) { return v.name == name; });
      if (it == out.end()) {
        std::string names;
        for (const auto& v : out) names += (names.empty() ? "" : ", ") + v.name;
        error = fmt::format("error: no variant '{}' (the variants: {})", name, names);
        return false;
      }
      kept.push_back(*it);
    }
    out = kept;
  }
  if (out.empty()) {
    error = "error: the scene has no variants to render";
    return false;
  }
  return true;
}

bool Run(const Request& req, Report& report, std::string& error) {
  scene::Scene sc;
  if (!scene::LoadScene(req.scenePath, sc, error)) return false;
  if (!Run(sc, req, report, error)) return false;
  report.scene = req.scenePath;
  return true;
}

bool Run(const scene::Scene& scene0, const Request& req, Report& report, std::string& error) {
  if (req.repeats < 1 || req.repeats > 1000) {
    error = "error: repeats must be from 1 to 1000";
    return false;
  }
  scene::Scene sc = scene0;
  if (req.size) {
    sc.width = (*req.size)[0];
    sc.height = (*req.size)[1];
  }
  std::vector<scene::Variant> variants;
  if (!ExpandVariants(sc, req, variants, error)) return false;
  // The reference: the scene's reference variant (else its first, else the scene itself) at precision ref.
  scene::Variant refVariant;
  if (!sc.variants.empty()) {
    refVariant = sc.variants.front();
    for (const scene::Variant& v : sc.variants)
      if (v.name == sc.reference) refVariant = v;
  } else {
    refVariant = variants.front();
  }
  report = {};
  report.width = sc.width;
  report.height = sc.height;
  report.repeats = req.repeats;
  std::string refName = refVariant.name;
  if (sc.variants.empty() && refName.find('/') != std::string::npos) refName.resize(refName.find('/'));
  report.reference = refName;
  const int total = 1 + int(variants.size()) * req.repeats;
  int done = 0;
  auto tick = [&] {
    ++done;
    if (req.progress) req.progress(done, total);
  };
  auto addDiagnostics = [&](const std::string& d) {
    if (!d.empty() && report.diagnostics.find(d) == std::string::npos) report.diagnostics += d;
  };
  scene::Scene refScene = scene::WithVariant(sc, refVariant);
  refScene.numerics = {vm::Precision::Ref, vm::MathMode::Exact};
  scene::RenderResult ref;
  if (!scene::Render(refScene, ref, error)) {
    error = fmt::format("reference variant '{}': {}", refName, error);
    return false;
  }
  addDiagnostics(ref.diagnostics);
  tick();
  std::vector<scene::Scene> scenes;
  for (const scene::Variant& v : variants) scenes.push_back(scene::WithVariant(sc, v));
  std::vector<std::vector<double>> times(variants.size());
  report.variants.resize(variants.size());
  // Round robin: every round renders each variant once, so a slow moment of the machine costs all alike.
  for (int round = 0; round < req.repeats; ++round) {
    for (size_t i = 0; i < variants.size(); ++i) {
      scene::RenderResult r;
      if (!scene::Render(scenes[i], r, error)) {
        error = fmt::format("variant '{}': {}", variants[i].name, error);
        return false;
      }
      times[i].push_back(r.drawSeconds * 1000);
      if (round == 0) {
        VariantResult& vr = report.variants[i];
        addDiagnostics(r.diagnostics);
        vr.name = variants[i].name;
        vr.what = What(scenes[i]);
        vr.numerics = scenes[i].numerics;
        Cost vc = Measure(r.vsTokens), pc = Measure(r.psTokens);
        vr.vsProfile = vc.profile;
        vr.psProfile = pc.profile;
        vr.vsSlots = vc.slots;
        vr.psSlots = pc.slots;
        vr.textureFetches = vc.texture + pc.texture;
        if (!Compare(ref.target, r.target, vr.error, error, req.keepErrorImages ? &vr.errorImage : nullptr)) {
          error = fmt::format("variant '{}': {}", variants[i].name, error);
          return false;
        }
      }
      tick();
    }
  }
  double cheapest = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < variants.size(); ++i) {
    report.variants[i].frameMs = Median(times[i]);
    cheapest = std::min(cheapest, report.variants[i].frameMs);
  }
  for (VariantResult& v : report.variants) v.timeRatio = cheapest > 0 ? v.frameMs / cheapest : 1;
  return true;
}

nlohmann::json ToJson(const Report& report) {
  nlohmann::json list = nlohmann::json::array();
  for (const VariantResult& v : report.variants) {
    nlohmann::json o;
    o["variant"] = v.name;
    o["profiles"] = {v.vsProfile, v.psProfile};
    o["precision"] = std::string(vm::PrecisionName(v.numerics.precision));
    o["math"] = std::string(vm::MathModeName(v.numerics.math));
    o["slots"] = v.vsSlots + v.psSlots;
    o["vs_slots"] = v.vsSlots;
    o["ps_slots"] = v.psSlots;
    o["texture_fetches"] = v.textureFetches;
    o["frame_ms"] = v.frameMs;
    o["time_ratio"] = v.timeRatio;
    o["max_abs_error"] = v.error.maxAbs;
    o["mean_abs_error"] = v.error.meanAbs;
    if (std::isinf(v.error.psnrDb)) o["psnr_db"] = "inf";
    else o["psnr_db"] = v.error.psnrDb;
    o["pixels_off"] = v.error.pixelsOff;
    o["nonfinite_pixels"] = v.error.nonfinitePixels;
    o["reference"] = report.reference;
    list.push_back(o);
  }
  return list;
}

std::string FormatTable(const Report& report) {
  size_t nameW = 7, profW = 8;
  for (const VariantResult& v : report.variants) {
    nameW = std::max(nameW, v.name.size());
    profW = std::max(profW, v.vsProfile.size() + 1 + v.psProfile.size());
  }
  std::string s = fmt::format("{}: {} variant{} at {}x{}; reference: {} at precision ref; frame time: median of {} draws\n",
                              report.scene, report.variants.size(), report.variants.size() == 1 ? "" : "s", report.width, report.height, report.reference,
                              report.repeats);
  s += fmt::format("{:<{}}  {:<{}}  {:>5} {:>3} {:>3} {:>3}  {:>8} {:>6}  {:>9} {:>9} {:>7} {:>10}\n", "variant", nameW,
                   "profiles", profW, "slots", "vs", "ps", "tex", "frame_ms", "ratio", "max_err", "mean_err", "psnr_db",
                   "pixels_off");
  for (const VariantResult& v : report.variants)
    s += fmt::format("{:<{}}  {:<{}}  {:>5} {:>3} {:>3} {:>3}  {:>8} {:>6}  {:>9} {:>9} {:>7} {:>10}\n", v.name, nameW,
                     v.vsProfile + " " + v.psProfile, profW, v.vsSlots + v.psSlots, v.vsSlots, v.psSlots,
                     v.textureFetches, Num(v.frameMs, "{:.2f}"), Num(v.timeRatio, "{:.2f}"), Num(v.error.maxAbs, "{:.6f}"),
                     Num(v.error.meanAbs, "{:.2e}"), Num(v.error.psnrDb, "{:.1f}"), v.error.pixelsOff);
  bool nonfinite = false;
  for (const VariantResult& v : report.variants) nonfinite = nonfinite || v.error.nonfinitePixels > 0;
  if (nonfinite)
    for (const VariantResult& v : report.variants)
      if (v.error.nonfinitePixels)
        s += fmt::format("{}: {} pixels are NaN or infinite\n", v.name, v.error.nonfinitePixels);
  return s;
}

}  // namespace hlslc::trade
