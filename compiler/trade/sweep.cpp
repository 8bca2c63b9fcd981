// hlslc trade --sweep: one scene knob over a range; at every step each precision model against ref.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "compiler/trade/trade.h"

namespace hlslc::trade {

namespace {

using V3 = std::array<float, 3>;

V3 Sub(V3 a, V3 b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
V3 Cross(V3 a, V3 b) { return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}; }
double Length(V3 a) { return std::sqrt(double(a[0]) * a[0] + double(a[1]) * a[1] + double(a[2]) * a[2]); }

bool ParseNumber(const std::string& s, double& out) {
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return !s.empty() && end == s.c_str() + s.size() && std::isfinite(out);
}

}  // namespace

bool ParseSweep(const std::string& spec, SweepRequest& req, std::string& error) {
  size_t eq = spec.find('='), dots = spec.find("..");
  if (eq == std::string::npos || eq == 0 || dots == std::string::npos || dots < eq) {
    error = fmt::format("--sweep takes NAME=LO..HI[:log] (e.g. world_scale=1e-6..1e6:log), not '{}'", spec);
    return false;
  }
  req.name = spec.substr(0, eq);
  std::string lo = spec.substr(eq + 1, dots - eq - 1), hi = spec.substr(dots + 2);
  req.log = false;
  if (hi.size() > 4 && hi.compare(hi.size() - 4, 4, ":log") == 0) {
    req.log = true;
    hi.resize(hi.size() - 4);
  }
  if (!ParseNumber(lo, req.lo) || !ParseNumber(hi, req.hi)) {
    error = fmt::format("--sweep '{}': LO and HI must be finite numbers", spec);
    return false;
  }
  if (req.log && !(req.lo > 0 && req.hi > 0)) {
    error = fmt::format("--sweep '{}': a :log sweep needs LO and HI above 0", spec);
    return false;
  }
  return true;
}

bool ApplyKnob(scene::Scene& sc, const std::string& name, double value, const std::string& light, std::string& error) {
  // The geometric knobs stay within 1e30 (and world_scale above 1e-30), so the scene's floats stay finite.
  const bool geometric = name == "world_scale" || name == "world_offset" || name == "camera_distance";
  if (geometric && !(std::fabs(value) <= 1e30 && (name != "world_scale" || value >= 1e-30))) {
    error = fmt::format("{} must be within {}1e30 (got {})", name, name == "world_scale" ? "1e-30 .. " : "+-", value);
    return false;
  }
  const float v = float(value);
  if (name == "world_scale") {
    if (!(v > 0) || !std::isfinite(v)) {
      error = fmt::format("world_scale must be above 0 (got {})", value);
      return false;
    }
    if (sc.quad || sc.meshKind == "quad" || sc.meshKind == "obj") {
      error = "world_scale needs a built-in mesh (sphere, plane, cube, torus): a quad or an OBJ file is not scaled";
      return false;
    }
    sc.radius *= v;
    sc.size *= v;
    sc.minorRadius *= v;
    for (size_t k = 0; k < 3; ++k) {
      sc.eye[k] *= v;
      sc.target[k] *= v;
    }
    sc.zNear *= v;
    sc.zFar *= v;
    return true;
  }
  if (name == "world_offset") {
    // The object and the camera moved together to (d, d, d): the picture stays, world coordinates grow.
    if (!std::isfinite(v)) {
      error = fmt::format("world_offset must be finite (got {})", value);
      return false;
    }
    for (size_t k = 0; k < 3; ++k) {
      sc.worldOffset[k] += v;
      sc.eye[k] += v;
      sc.target[k] += v;
    }
    return true;
  }
  if (name == "camera_distance") {
    V3 d = Sub(sc.eye, sc.target);
    double len = Length(d);
    if (!(v > 0) || !(len > 0)) {
      error = fmt::format("camera_distance must be above 0 (got {}) and the eye apart from the target", value);
      return false;
    }
    for (size_t k = 0; k < 3; ++k) sc.eye[k] = sc.target[k] + float(d[k] / len * value);
    return true;
  }
  if (name == "light_angle") {
    auto it = std::find_if(sc.params.begin(), sc.params.end(), [&](const scene::Param& p) { return p.name == light; });
    if (it == sc.params.end() || it->values.size() < 3 || it->values.size() > 4) {
      error = fmt::format("light_angle sets the parameter '{}' ([params], 3 or 4 numbers), which the scene does not give "
                          "(--light NAME names another)", light);
      return false;
    }
    V3 toEye = Sub(sc.eye, sc.target);
    V3 right = Cross(sc.up, toEye);
    double le = Length(toEye), lr = Length(right);
    if (!(le > 0) || !(lr > 0)) {
      error = "light_angle: the camera's up vector is parallel to its view direction";
      return false;
    }
    double a = value * 3.14159265358979323846 / 180;
    for (size_t k = 0; k < 3; ++k) it->values[k] = float(std::cos(a) * toEye[k] / le + std::sin(a) * right[k] / lr);
    return true;
  }
  // A scene parameter: every value set (added when the scene does not bind it, e.g. one with a default value).
  if (name.empty() || !(std::isalpha(static_cast<unsigned char>(name[0])) || name[0] == '_')) {
    error = fmt::format("unknown sweep knob '{}' (world_scale, world_offset, camera_distance, light_angle, or a parameter name)", name);
    return false;
  }
  auto it = std::find_if(sc.params.begin(), sc.params.end(), [&](const scene::Param& p) { return p.name == name; });
  if (it == sc.params.end()) {
    sc.params.push_back({name, {v}, "", ""});
  } else {
    if (!it->semantic.empty()) {
      error = fmt::format("parameter '{}' is bound to the semantic {}, not to numbers", name, it->semantic);
      return false;
    }
    std::fill(it->values.begin(), it->values.end(), v);
  }
  return true;
}

bool Sweep(const SweepRequest& req, SweepReport& report, std::string& error) {
  if (req.steps < 2 || req.steps > 200) {
    error = "error: --steps must be from 2 to 200";
    return false;
  }
  scene::Scene sc;
  if (!scene::LoadScene(req.scenePath, sc, error)) return false;
  if (req.size) {
    sc.width = (*req.size)[0];
    sc.height = (*req.size)[1];
  }
  scene::Variant variant;
  std::string want = !req.variant.empty() ? req.variant : sc.reference;
  if (!sc.variants.empty()) variant = sc.variants.front();
  if (!want.empty()) {
    auto it = std::find_if(sc.variants.begin(), sc.variants.end(), [&](const scene::Variant& v) { return v.name == want; });
    if (it != sc.variants.end()) {
      variant = *it;
    } else if (!sc.effect.empty() && !req.variant.empty()) {  // a technique of the effect
      variant = {};
      variant.name = variant.technique = want;
    } else {
      error = fmt::format("error: the scene has no variant '{}'", want);
      return false;
    }
  }
  report = {};
  report.scene = req.scenePath;
  report.variant = variant.name.empty() ? (sc.technique.empty() ? "the scene" : sc.technique) : variant.name;
  report.name = req.name;
  report.log = req.log;
  report.threshold = req.threshold;
  report.precisions = req.precisions;
  if (report.precisions.empty())
    report.precisions = {vm::Precision::Fp32, vm::Precision::Fp24, vm::Precision::Fp16, vm::Precision::Pp};
  for (int i = 0; i < req.steps; ++i) {
    double t = double(i) / (req.steps - 1);
    double v = req.log ? std::exp(std::log(req.lo) + (std::log(req.hi) - std::log(req.lo)) * t) : req.lo + (req.hi - req.lo) * t;
    if (i == req.steps - 1) v = req.hi;  // exactly, whatever exp/log rounded to
    if (i == 0) v = req.lo;
    report.values.push_back(v);
  }
  const scene::Scene base = scene::WithVariant(sc, variant);
  {  // the knob is checked once, before any render
    scene::Scene probe = base;
    if (!ApplyKnob(probe, req.name, report.values.front(), req.light, error)) {
      error = "error: " + error;
      return false;
    }
  }
  const int total = req.steps * int(1 + report.precisions.size());
  int done = 0;
  report.cells.assign(report.values.size(), std::vector<SweepCell>(report.precisions.size()));
  for (size_t i = 0; i < report.values.size(); ++i) {
    scene::Scene s = base;
    if (!ApplyKnob(s, req.name, report.values[i], req.light, error)) {
      error = "error: " + error;
      return false;
    }
    scene::Scene refScene = s;
    refScene.numerics = {vm::Precision::Ref, vm::MathMode::Exact};
    scene::RenderResult ref;
    std::string refError;
    bool refOk = scene::Render(refScene, ref, refError);
    if (req.progress) req.progress(++done, total);
    for (size_t p = 0; p < report.precisions.size(); ++p) {
      SweepCell& cell = report.cells[i][p];
      if (!refOk) {
        cell.ok = false;
        cell.failure = "reference: " + refError;
        if (req.progress) req.progress(++done, total);
        continue;
      }
      scene::Scene ps = s;
      ps.numerics.precision = report.precisions[p];
      scene::RenderResult r;
      std::string e;
      cell.ok = scene::Render(ps, r, e) && Compare(ref.target, r.target, cell.error, e);
      if (!cell.ok) cell.failure = e;
      if (req.progress) req.progress(++done, total);
    }
  }
  bool any = false;
  for (const auto& row : report.cells)
    for (const SweepCell& c : row) any = any || c.ok;
  if (!any) {  // nothing rendered: a scene or knob error rather than an extreme
    error = report.cells[0][0].failure;
    return false;
  }
  for (size_t p = 0; p < report.precisions.size(); ++p) {
    std::vector<double> over, nonfinite;
    for (size_t i = 0; i < report.values.size(); ++i) {
      const SweepCell& c = report.cells[i][p];
      if (!c.ok) continue;
      if (c.error.maxAbs >= req.threshold) over.push_back(report.values[i]);
      if (c.error.nonfinitePixels > 0) nonfinite.push_back(report.values[i]);
    }
    report.over.push_back(over);
    report.nonfinite.push_back(nonfinite);
  }
  return true;
}

nlohmann::json ToJson(const SweepReport& r) {
  nlohmann::json o;
  o["scene"] = r.scene;
  o["variant"] = r.variant;
  o["knob"] = r.name;
  o["log"] = r.log;
  o["threshold"] = r.threshold;
  nlohmann::json steps = nlohmann::json::array();
  for (size_t i = 0; i < r.values.size(); ++i) {
    nlohmann::json row;
    row["value"] = r.values[i];
    for (size_t p = 0; p < r.precisions.size(); ++p) {
      const SweepCell& c = r.cells[i][p];
      nlohmann::json cell;
      if (!c.ok) {
        cell["error"] = c.failure;
      } else {
        cell["max_abs_error"] = c.error.maxAbs;
        cell["mean_abs_error"] = c.error.meanAbs;
        if (std::isinf(c.error.psnrDb)) cell["psnr_db"] = "inf";
        else cell["psnr_db"] = c.error.psnrDb;
        cell["pixels_off"] = c.error.pixelsOff;
        cell["nonfinite_pixels"] = c.error.nonfinitePixels;
      }
      row[std::string(vm::PrecisionName(r.precisions[p]))] = cell;
    }
    steps.push_back(row);
  }
  o["steps"] = steps;
  nlohmann::json summary;
  for (size_t p = 0; p < r.precisions.size(); ++p) {
    nlohmann::json s;
    s["error_over_threshold_at"] = r.over[p];
    s["nonfinite_at"] = r.nonfinite[p];
    summary[std::string(vm::PrecisionName(r.precisions[p]))] = s;
  }
  o["summary"] = summary;
  return o;
}

std::string FormatTable(const SweepReport& r) {
  std::string s = fmt::format("{}: {} sweep of {} ({} steps{}); max abs error against ref, '!' marks NaN/inf pixels\n",
                              r.scene, r.name, r.variant, r.values.size(), r.log ? ", log" : "");
  const size_t w = std::max<size_t>(12, r.name.size());
  s += fmt::format("{:>{}}", r.name, w);
  for (vm::Precision p : r.precisions) s += fmt::format(" {:>11}", vm::PrecisionName(p));
  s += "\n";
  for (size_t i = 0; i < r.values.size(); ++i) {
    s += fmt::format("{:>{}.4g}", r.values[i], w);
    for (size_t p = 0; p < r.precisions.size(); ++p) {
      const SweepCell& c = r.cells[i][p];
      std::string cell = !c.ok ? "failed" : fmt::format("{:.3e}{}", c.error.maxAbs, c.error.nonfinitePixels ? "!" : " ");
      s += fmt::format(" {:>11}", cell);
    }
    s += "\n";
  }
  for (size_t p = 0; p < r.precisions.size(); ++p) {
    s += fmt::format("{}: ", vm::PrecisionName(r.precisions[p]));
    auto list = [](const std::vector<double>& v) {
      std::string t;
      for (double x : v) t += fmt::format("{}{:.4g}", t.empty() ? "" : ", ", x);
      return t;
    };
    s += r.over[p].empty() ? fmt::format("error under {:.4g} at every step", r.threshold)
                           : fmt::format("error at or over {:.4g} at {} = {}", r.threshold, r.name, list(r.over[p]));
    s += r.nonfinite[p].empty() ? "; no NaN/inf" : fmt::format("; NaN/inf at {} = {}", r.name, list(r.nonfinite[p]));
    s += "\n";
  }
  for (size_t i = 0; i < r.values.size(); ++i)
    for (size_t p = 0; p < r.precisions.size(); ++p)
      if (!r.cells[i][p].ok)
        s += fmt::format("{} = {:.4g}, {}: {}\n", r.name, r.values[i], vm::PrecisionName(r.precisions[p]), r.cells[i][p].failure);
  return s;
}

}  // namespace hlslc::trade
