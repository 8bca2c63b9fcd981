// The plots of hlslc trade (SVG, written here: axes with log-scale ticks, a mark and a label per point) and the
// false-colour error heatmaps (PNG through the scene layer's encoder).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include "compiler/trade/trade.h"

namespace hlslc::trade {

namespace {

std::string Escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '&') o += "&amp;";
    else if (c == '"') o += "&quot;";
    else o += c;
  }
  return o;
}

// One axis: a value range mapped onto [p0, p1] pixels, logarithmic or linear, with its ticks.
struct Axis {
  bool log = true;
  double lo = 1, hi = 10;  // the value range (log: both > 0)
  double p0 = 0, p1 = 1;
  std::string zeroLabel;   // log axes: the label of `lo` when it stands for zero

  double Map(double v) const {
    double t = log ? (std::log10(v) - std::log10(lo)) / (std::log10(hi) - std::log10(lo)) : (v - lo) / (hi - lo);
    return p0 + (p1 - p0) * t;
  }
  // Ticks: decades; within a small range also 2x and 5x; linear: about 6 round steps.
  std::vector<std::pair<double, std::string>> Ticks() const {
    std::vector<std::pair<double, std::string>> t;
    auto label = [](double v) {
      if (v != 0 && (std::fabs(v) < 1e-3 || std::fabs(v) >= 1e5)) return fmt::format("{:.0e}", v);
      return fmt::format("{:g}", v);
    };
    if (!log) {
      double span = hi - lo, step = std::pow(10, std::floor(std::log10(span / 5)));
      if (span / step > 12) step *= 2;
      if (span / step > 12) step *= 2.5;
      for (double v = std::ceil(lo / step) * step; v <= hi + step * 1e-9; v += step) t.push_back({v, label(v)});
      return t;
    }
    double decades = std::log10(hi) - std::log10(lo);
    std::vector<double> mult = decades > 3 ? std::vector<double>{1} : decades > 1 ? std::vector<double>{1, 2, 5}
                                                                                  : std::vector<double>{1, 1.5, 2, 3, 5, 7};
    for (int k = int(std::floor(std::log10(lo))) - 1; k <= int(std::ceil(std::log10(hi))); ++k)
      for (double m : mult) {
        double v = m * std::pow(10.0, k);
        if (v >= lo * (1 - 1e-9) && v <= hi * (1 + 1e-9)) t.push_back({v, label(v)});
      }
    if (decades > 8) {  // thin out: every other decade
      std::vector<std::pair<double, std::string>> thin;
      for (size_t i = 0; i < t.size(); i += 2) thin.push_back(t[i]);
      t = thin;
    }
    return t;
  }
};

// A log range that holds [mn, mx] (positive), a little wider.
void LogRange(double mn, double mx, Axis& a) {
  if (!(mn > 0)) mn = 1e-9;
  if (!(mx >= mn)) mx = mn;
  a.lo = std::pow(10, std::floor(std::log10(mn) * 10 - 1.5) / 10);
  a.hi = std::pow(10, std::ceil(std::log10(mx) * 10 + 1.5) / 10);
  if (a.hi / a.lo < 2) {
    a.lo /= 1.25;
    a.hi *= 1.25;
  }
}

constexpr int kW = 760, kH = 500, kLeft = 80, kRight = 190, kTop = 40, kBottom = 60;

std::string Frame(const std::string& title, const Axis& x, const Axis& y, const std::string& xLabel, const std::string& yLabel) {
  std::string s = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" viewBox=\"0 0 {0} {1}\" "
      "font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"{0}\" height=\"{1}\" fill=\"white\"/>\n"
      "<text x=\"{2}\" y=\"22\" font-size=\"15\">{3}</text>\n",
      kW, kH, kLeft, Escape(title));
  s += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#444\"/>\n", kLeft, kTop,
                   kW - kLeft - kRight, kH - kTop - kBottom);
  for (auto& [v, l] : x.Ticks()) {
    double px = x.Map(v);
    s += fmt::format("<line x1=\"{0:.1f}\" y1=\"{1}\" x2=\"{0:.1f}\" y2=\"{2}\" stroke=\"#ddd\"/>"
                     "<text x=\"{0:.1f}\" y=\"{3}\" text-anchor=\"middle\">{4}</text>\n",
                     px, kTop, kH - kBottom, kH - kBottom + 16, Escape(l));
  }
  for (auto& [v, l] : y.Ticks()) {
    double py = y.Map(v);
    std::string text = (!y.zeroLabel.empty() && std::fabs(v - y.lo) < y.lo * 1e-9) ? y.zeroLabel : l;
    s += fmt::format("<line x1=\"{0}\" y1=\"{1:.1f}\" x2=\"{2}\" y2=\"{1:.1f}\" stroke=\"#ddd\"/>"
                     "<text x=\"{3}\" y=\"{4:.1f}\" text-anchor=\"end\">{5}</text>\n",
                     kLeft, py, kW - kRight, kLeft - 6, py + 4, Escape(text));
  }
  if (!y.zeroLabel.empty() && y.Ticks().empty() == false && std::fabs(y.Ticks().front().first - y.lo) > y.lo * 1e-9)
    s += fmt::format("<text x=\"{}\" y=\"{:.1f}\" text-anchor=\"end\">{}</text>\n", kLeft - 6, y.Map(y.lo) + 4,
                     Escape(y.zeroLabel));
  s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n", (kLeft + kW - kRight) / 2, kH - 18,
                   Escape(xLabel));
  s += fmt::format("<text transform=\"translate(18,{}) rotate(-90)\" text-anchor=\"middle\">{}</text>\n",
                   (kTop + kH - kBottom) / 2, Escape(yLabel));
  return s;
}

const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf"};

}  // namespace

std::string PlotSvg(const Report& report) {
  // y: the mean absolute error; an identical image (error 0) sits on the bottom line, labelled "0".
  double minPos = std::numeric_limits<double>::infinity(), maxErr = 0, minX = std::numeric_limits<double>::infinity(), maxX = 0;
  bool zero = false;
  for (const VariantResult& v : report.variants) {
    if (v.error.meanAbs > 0) minPos = std::min(minPos, v.error.meanAbs);
    else zero = true;
    maxErr = std::max(maxErr, v.error.meanAbs);
    minX = std::min(minX, v.timeRatio);
    maxX = std::max(maxX, v.timeRatio);
  }
  Axis x, y;
  x.p0 = kLeft;
  x.p1 = kW - kRight;
  y.p0 = kH - kBottom;
  y.p1 = kTop;
  LogRange(minX, maxX, x);
  if (!std::isfinite(minPos)) minPos = maxErr > 0 ? maxErr : 1e-6;
  double floorErr = zero ? minPos / 10 : minPos;
  LogRange(floorErr, std::max(maxErr, floorErr), y);
  if (zero) {
    y.lo = floorErr;
    y.zeroLabel = "0";
  }
  auto yOf = [&](double e) { return y.Map(std::max(e, y.lo)); };
  std::string s = Frame(fmt::format("{}: error against cost", report.scene), x, y,
                        "draw time / the cheapest variant's (log scale)",
                        fmt::format("mean absolute error against {} at ref (log scale)", report.reference));
  // The Pareto front: sorted by cost, each variant with a lower error than every cheaper one.
  std::vector<size_t> order(report.variants.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    const auto &va = report.variants[a], &vb = report.variants[b];
    return va.timeRatio != vb.timeRatio ? va.timeRatio < vb.timeRatio : va.error.meanAbs < vb.error.meanAbs;
  });
  std::vector<bool> front(order.size(), false);
  double best = std::numeric_limits<double>::infinity();
  std::string points;
  for (size_t i : order)
    if (report.variants[i].error.meanAbs < best) {
      best = report.variants[i].error.meanAbs;
      front[i] = true;
      points += fmt::format("{:.1f},{:.1f} ", x.Map(report.variants[i].timeRatio), yOf(best));
    }
  s += fmt::format("<polyline points=\"{}\" fill=\"none\" stroke=\"#d62728\" stroke-width=\"1.5\" stroke-dasharray=\"5,3\"/>\n",
                   points);
  // Marks: the front last (filled, on top); variants at nearly the same spot (labels that would overlap) share one label, a
  // name per line.
  struct Spot {
    double x, y;
    std::vector<std::string> names;
  };
  std::vector<Spot> spots;
  for (int pass = 0; pass < 2; ++pass)
    for (size_t i : order) {
      if (front[i] != (pass == 1)) continue;
      const VariantResult& v = report.variants[i];
      double px = x.Map(v.timeRatio), py = yOf(v.error.meanAbs);
      s += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"4\" fill=\"{}\" stroke=\"#1f77b4\" stroke-width=\"1.5\"/>\n",
                       px, py, front[i] ? "#1f77b4" : "white");
      auto near = std::find_if(spots.begin(), spots.end(),
                               [&](const Spot& sp) { return std::fabs(sp.x - px) < 40 && std::fabs(sp.y - py) < 9; });
      if (near == spots.end()) spots.push_back({px, py, {v.name}});
      else near->names.push_back(v.name);
    }
  for (const Spot& sp : spots) {
    double top = sp.y - 4 - 11.0 * double(sp.names.size() - 1) / 2;
    top = std::clamp(top, double(kTop) + 8, double(kH - kBottom) - 11.0 * double(sp.names.size()));
    size_t longest = 0;
    for (const std::string& n : sp.names) longest = std::max(longest, n.size());
    // A label that would run past the plot's right edge goes on the left of its mark (about 5.5 px a character).
    const bool left = sp.x + 7 + 5.5 * double(longest) > double(kW - kRight);
    for (size_t k = 0; k < sp.names.size(); ++k)
      s += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"10\"{}>{}</text>\n", left ? sp.x - 7 : sp.x + 7,
                       top + 11.0 * double(k) + 4, left ? " text-anchor=\"end\"" : "", Escape(sp.names[k]));
  }
  s += fmt::format("<text x=\"{}\" y=\"{}\" font-size=\"11\">filled: the Pareto front</text>\n", kW - kRight + 10, kTop + 10);
  s += fmt::format("<text x=\"{}\" y=\"{}\" font-size=\"11\">(no variant is both</text>\n", kW - kRight + 10, kTop + 26);
  s += fmt::format("<text x=\"{}\" y=\"{}\" font-size=\"11\">cheaper and more exact)</text>\n", kW - kRight + 10, kTop + 40);
  s += fmt::format("<text x=\"{}\" y=\"{}\" font-size=\"11\">{}x{}, median of {} draws</text>\n", kW - kRight + 10,
                   kTop + 62, report.width, report.height, report.repeats);
  s += "</svg>\n";
  return s;
}

std::string PlotSvg(const SweepReport& r) {
  double minPos = std::numeric_limits<double>::infinity(), maxErr = 0;
  bool zero = false;
  for (const auto& row : r.cells)
    for (const SweepCell& c : row) {
      if (!c.ok) continue;
      if (c.error.maxAbs > 0) minPos = std::min(minPos, c.error.maxAbs);
      else zero = true;
      maxErr = std::max(maxErr, c.error.maxAbs);
    }
  Axis x, y;
  x.p0 = kLeft;
  x.p1 = kW - kRight;
  y.p0 = kH - kBottom;
  y.p1 = kTop;
  x.log = r.log;
  double lo = r.values.empty() ? 0 : *std::min_element(r.values.begin(), r.values.end());
  double hi = r.values.empty() ? 1 : *std::max_element(r.values.begin(), r.values.end());
  if (x.log) {
    x.lo = lo;
    x.hi = hi > lo ? hi : lo * 10;
  } else {
    x.lo = lo;
    x.hi = hi > lo ? hi : lo + 1;
  }
  if (!std::isfinite(minPos)) minPos = maxErr > 0 ? maxErr : 1e-6;
  double floorErr = zero ? minPos / 10 : minPos;
  LogRange(floorErr, std::max({maxErr, floorErr, r.threshold}), y);
  if (zero) {
    y.lo = floorErr;
    y.zeroLabel = "0";
  }
  auto yOf = [&](double e) { return y.Map(std::clamp(e, y.lo, y.hi)); };
  std::string s = Frame(fmt::format("{}: {} sweep of {}", r.scene, r.name, r.variant), x, y,
                        fmt::format("{}{}", r.name, r.log ? " (log scale)" : ""),
                        "max absolute error against ref (log scale)");
  double ty = yOf(r.threshold);
  s += fmt::format("<line x1=\"{}\" y1=\"{:.1f}\" x2=\"{}\" y2=\"{:.1f}\" stroke=\"#888\" stroke-dasharray=\"4,4\"/>"
                   "<text x=\"{}\" y=\"{:.1f}\" font-size=\"10\" fill=\"#666\">threshold {:.4g}</text>\n",
                   kLeft, ty, kW - kRight, ty, kLeft + 4, ty - 4, r.threshold);
  for (size_t p = 0; p < r.precisions.size(); ++p) {
    const char* colour = kColours[p % std::size(kColours)];
    std::string points, marks;
    for (size_t i = 0; i < r.values.size(); ++i) {
      const SweepCell& c = r.cells[i][p];
      if (!c.ok) continue;
      double px = x.Map(r.values[i]), py = yOf(c.error.maxAbs);
      points += fmt::format("{:.1f},{:.1f} ", px, py);
      if (c.error.nonfinitePixels > 0)  // NaN or inf in the image: a cross
        marks += fmt::format("<path d=\"M{0:.1f},{1:.1f} l8,8 m-8,0 l8,-8\" stroke=\"{2}\" stroke-width=\"2\"/>\n", px - 4,
                             py - 4, colour);
      else
        marks += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"3\" fill=\"{}\"/>\n", px, py, colour);
    }
    s += fmt::format("<polyline points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"1.5\"/>\n", points, colour);
    s += marks;
    s += fmt::format("<line x1=\"{0}\" y1=\"{1}\" x2=\"{2}\" y2=\"{1}\" stroke=\"{3}\" stroke-width=\"2\"/>"
                     "<text x=\"{4}\" y=\"{5}\">{6}</text>\n",
                     kW - kRight + 10, kTop + 10 + int(p) * 18, kW - kRight + 30, colour, kW - kRight + 36,
                     kTop + 14 + int(p) * 18, vm::PrecisionName(r.precisions[p]));
  }
  s += fmt::format("<text x=\"{}\" y=\"{}\" font-size=\"11\">x: NaN or inf pixels</text>\n", kW - kRight + 10,
                   kTop + 24 + int(r.precisions.size()) * 18);
  s += "</svg>\n";
  return s;
}

std::array<float, 3> HeatColour(float e) {
  if (std::isnan(e) || std::isinf(e)) return {0, 1, 0};  // NaN or inf in the variant's pixel: green
  if (e <= 0) return {0, 0, 0};
  // t = 0 at 1e-6 (and below), 1 at an error of 1; black -> blue -> red -> yellow -> white
  float t = std::clamp((std::log10(e) + 6.f) / 6.f, 0.f, 1.f);
  struct Stop {
    float t, r, g, b;
  };
  constexpr Stop stops[] = {{0, 0, 0, 0}, {1.f / 3, 0, 0, 1}, {2.f / 3, 1, 0, 0}, {5.f / 6, 1, 1, 0}, {1, 1, 1, 1}};
  for (size_t i = 1; i < std::size(stops); ++i)
    if (t <= stops[i].t) {
      const Stop &a = stops[i - 1], &b = stops[i];
      float k = (t - a.t) / (b.t - a.t);
      return {a.r + (b.r - a.r) * k, a.g + (b.g - a.g) * k, a.b + (b.b - a.b) * k};
    }
  return {1, 1, 1};
}

bool Heatmaps(const Report& report, const std::string& dir, std::vector<std::pair<std::string, std::string>>& files,
              std::string& error) {
  std::vector<std::string> used;
  for (const VariantResult& v : report.variants) {
    if (v.errorImage.size() != size_t(report.width) * size_t(report.height)) {
      error = fmt::format("variant '{}' has no error image (Request::keepErrorImages)", v.name);
      return false;
    }
    std::string safe;
    for (char c : v.name) safe += std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.' ? c : '_';
    while (std::find(used.begin(), used.end(), safe) != used.end()) safe += "_";
    used.push_back(safe);
    vm::Target t;
    t.Resize(report.width, report.height, {0, 0, 0, 1});
    for (size_t i = 0; i < v.errorImage.size(); ++i) {
      std::array<float, 3> c = HeatColour(v.errorImage[i]);
      for (size_t k = 0; k < 3; ++k) t.rgba[i * 4 + k] = c[k];
    }
    auto f = scene::EncodeImages((std::filesystem::path(dir) / (safe + ".png")).string(), t, error);
    if (f.empty()) return false;
    files.insert(files.end(), f.begin(), f.end());
  }
  return true;
}

}  // namespace hlslc::trade
