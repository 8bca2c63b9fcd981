// Benchmark (not a test): how compile time grows with the size of the input. Each generator writes shaders of
// growing size n, compiles each in process (driver::Compile, or driver::Fit for the fit generator), and the
// exponent of time against n is fitted by least squares on log-log axes (1 = linear, 2 = quadratic).
//   build/tests/hlslc_scaling_bench [--quick] [--max N] [--only NAME]
// Prints a table and one JSON line: {"bench": "scaling", "generators": [{"name": ..., "exponent": ...}, ...]}.
//
// Measured (2-core shared machine, RelWithDebInfo; exponents over n = 1k..8k, before -> after issue 9's fixes):
//   dependent_ps30 1.84 -> 0.72 (8k: 3.3 s -> 0.20 s), dependent_vs30 2.03 -> 0.90, independent_ps30 2.17 -> 1.01
//   (8k: 8.7 s -> 0.21 s), functions_ps30 1.86 -> 0.96, long_expressions_ps30 1.74 -> 0.96, literals_ps30
//   2.48 -> 1.07 (8k: 5.2 s -> 0.14 s), branches_ps30 ~2.1 -> 1.10 (8k: 36 s -> 0.39 s), globals_used 1.27 ->
//   1.12; 16k statements now compile in 0.3-0.8 s; 200k unused globals 0.66 s, fit of them 7.4 s (13 compiles,
//   each dominated by preprocessing and parsing; exponent 1.1).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "compiler/driver/driver.h"
#include "compiler/driver/fit.h"

using namespace hlslc;

namespace {

// ---- generators: HLSL text for size n ----

// float x1 = x0 * 1.01 + c.y; ... each statement reads the one before.
std::string Dependent(int n) {
  std::string s = "float4 c;\nfloat4 main() : COLOR {\n  float x0 = c.x;\n";
  for (int i = 1; i < n; ++i) s += "  float x" + std::to_string(i) + " = x" + std::to_string(i - 1) + " * 1.01 + c.y;\n";
  return s + "  return x" + std::to_string(n - 1) + ";\n}\n";
}

// n values computed from the inputs (all live at once), then summed.
std::string Independent(int n) {
  std::string s = "float4 c;\nfloat4 main(float4 t : TEXCOORD0) : COLOR {\n";
  for (int i = 0; i < n; ++i)
    s += "  float y" + std::to_string(i) + " = t.x * " + std::to_string(1 + i % 97) + ".5 + c." + "xyzw"[i % 4] + ";\n";
  s += "  float r = 0;\n";
  for (int i = 0; i < n; ++i) s += "  r += y" + std::to_string(i) + ";\n";
  return s + "  return r;\n}\n";
}

// n uniforms, a handful used.
std::string Globals(int n) {
  std::string s;
  for (int i = 0; i < n; ++i) s += "float4 g" + std::to_string(i) + ";\n";
  s += "float4 main(float4 t : TEXCOORD0) : COLOR {\n  return t * g0 + g" + std::to_string(n / 2) + " * g" +
       std::to_string(n - 1) + ";\n}\n";
  return s;
}

// n uniforms, every one used once (each gets a register).
std::string UsedGlobals(int n) {
  std::string s;
  for (int i = 0; i < n; ++i) s += "float4 g" + std::to_string(i) + ";\n";
  s += "float4 main(float4 t : TEXCOORD0) : COLOR {\n  float4 r = t;\n";
  for (int i = 0; i < n; ++i) s += "  r = r * g" + std::to_string(i) + ";\n";
  return s + "  return r;\n}\n";
}

// n functions, each called once (inlined).
std::string Functions(int n) {
  std::string s = "float4 c;\n";
  for (int i = 0; i < n; ++i)
    s += "float f" + std::to_string(i) + "(float x) { return x * 1.01 + c." + "xyzw"[i % 4] + "; }\n";
  s += "float4 main() : COLOR {\n  float r = c.x;\n";
  for (int i = 0; i < n; ++i) s += "  r = f" + std::to_string(i) + "(r);\n";
  return s + "  return r;\n}\n";
}

// One expression of n terms, in statements of 256 terms (a single 16k-term expression nests 16k deep).
std::string LongExpressions(int n) {
  std::string s = "float4 c;\nfloat4 main(float4 t : TEXCOORD0) : COLOR {\n  float r = 0;\n";
  for (int i = 0; i < n;) {
    s += "  r = r";
    for (int k = 0; k < 256 && i < n; ++k, ++i) s += std::string(" + t.") + "xyzw"[i % 4] + " * c." + "xyzw"[(i / 4) % 4];
    s += ";\n";
  }
  return s + "  return r;\n}\n";
}

// n variables, each conditionally updated by a flattened if.
std::string Branches(int n) {
  std::string s = "float4 c;\nfloat4 main(float4 t : TEXCOORD0) : COLOR {\n";
  for (int i = 0; i < n; ++i) s += "  float v" + std::to_string(i) + " = t.x * " + std::to_string(i % 50) + ".5;\n";
  for (int i = 0; i < n; ++i)
    s += "  if (t.y > " + std::to_string(i % 7) + ".0) v" + std::to_string(i) + " = v" + std::to_string(i) + " + c.x;\n";
  s += "  float r = 0;\n";
  for (int i = 0; i < n; ++i) s += "  r += v" + std::to_string(i) + ";\n";
  return s + "  return r;\n}\n";
}

// Many distinct literal constants (def registers).
std::string Literals(int n) {
  std::string s = "float4 main(float4 t : TEXCOORD0) : COLOR {\n  float r = t.x;\n";
  for (int i = 0; i < n; ++i) s += "  r = r * " + std::to_string(i + 2) + ".25;\n";
  return s + "  return r;\n}\n";
}

struct Generator {
  const char* name;
  std::function<std::string(int)> text;
  const char* target;
  bool fit;  // time driver::Fit (every profile of the stage) instead of one compile
  std::vector<int> sizes;
  std::vector<int> quickSizes;
};

double Seconds(const std::string& src, const Generator& g, int& slots, bool& compiled) {
  auto t0 = std::chrono::steady_clock::now();
  slots = -1;
  compiled = false;
  if (g.fit) {
    driver::FitOptions fo;
    fo.compile.file = "gen.hlsl";
    fo.entry = "main";
    fo.stage = isa::ShaderType::Pixel;
    std::string error;
    auto entries = driver::Fit(src, fo, error);
    for (const auto& e : entries)
      for (const auto& r : e.rows)
        if (r.compiled) {
          compiled = true;
          slots = std::max(slots, r.usage.Total());
        }
  } else {
    SourceManager sm;
    DiagEngine d(sm);
    driver::CompileOptions o;
    o.file = "gen.hlsl";
    o.target = g.target;
    o.entry = "main";
    auto r = driver::Compile(src, o, sm, d);
    if (!r.shaders.empty()) {
      compiled = true;
      slots = r.shaders[0].slots.Total();
    }
  }
  auto t1 = std::chrono::steady_clock::now();
  return std::chrono::duration<double>(t1 - t0).count();
}

// Least-squares slope of log(t) against log(n).
double Exponent(const std::vector<int>& n, const std::vector<double>& t) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int m = 0;
  for (size_t i = 0; i < n.size(); ++i) {
    if (t[i] <= 0) continue;
    double x = std::log(double(n[i])), y = std::log(t[i]);
    sx += x, sy += y, sxx += x * x, sxy += x * y;
    ++m;
  }
  if (m < 2) return 0;
  return (m * sxy - sx * sy) / (m * sxx - sx * sx);
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  int maxN = 1 << 30;
  std::string only;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--quick")) quick = true;
    else if (!std::strcmp(argv[i], "--max") && i + 1 < argc) maxN = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--only") && i + 1 < argc) only = argv[++i];
    else {
      std::fprintf(stderr, "usage: hlslc_scaling_bench [--quick] [--max N] [--only NAME]\n");
      return 2;
    }
  }
  const std::vector<int> statements{1000, 2000, 4000, 8000, 16000}, quickStatements{500, 1000, 2000, 4000};
  const std::vector<Generator> gens = {
      {"dependent_ps30", Dependent, "ps_3_0", false, statements, quickStatements},
      {"dependent_vs30", [](int n) {
         std::string s = Dependent(n);
         s.replace(s.find(": COLOR"), 7, ": POSITION");
         return s;
       }, "vs_3_0", false, statements, quickStatements},
      {"independent_ps30", Independent, "ps_3_0", false, statements, quickStatements},
      {"globals_unused_ps30", Globals, "ps_3_0", false, {10000, 25000, 50000, 100000, 200000}, {5000, 10000, 20000, 40000}},
      {"globals_used_vs30", [](int n) {
         std::string s = UsedGlobals(n);
         s.replace(s.find(": COLOR"), 7, ": POSITION");
         return s;
       }, "vs_3_sw", false, statements, quickStatements},
      {"functions_ps30", Functions, "ps_3_0", false, statements, quickStatements},
      {"long_expressions_ps30", LongExpressions, "ps_3_0", false, statements, quickStatements},
      {"branches_ps30", Branches, "ps_3_0", false, statements, quickStatements},
      {"literals_ps30", Literals, "ps_3_0", false, statements, quickStatements},
      {"fit_globals", Globals, "", true, {10000, 25000, 50000, 100000, 200000}, {5000, 10000, 20000, 40000}},
  };
  std::printf("%-24s %8s %10s %8s\n", "generator", "n", "seconds", "slots");
  std::string json = "{\"bench\": \"scaling\", \"generators\": [";
  bool firstGen = true;
  for (const Generator& g : gens) {
    if (!only.empty() && only != g.name) continue;
    std::vector<int> ns;
    std::vector<double> ts;
    for (int n : quick ? g.quickSizes : g.sizes) {
      if (n > maxN) continue;
      std::string src = g.text(n);
      int slots;
      bool compiled;
      double t = Seconds(src, g, slots, compiled);
      std::printf("%-24s %8d %10.4f %8d%s\n", g.name, n, t, slots, compiled ? "" : "  (no code)");
      std::fflush(stdout);
      ns.push_back(n);
      ts.push_back(t);
    }
    double e = Exponent(ns, ts);
    std::printf("%-24s exponent %.2f\n\n", g.name, e);
    char ebuf[32];
    std::snprintf(ebuf, sizeof ebuf, "%.2f", e);
    json += std::string(firstGen ? "" : ", ") + "{\"name\": \"" + g.name + "\", \"exponent\": " + ebuf + ", \"n\": [";
    for (size_t i = 0; i < ns.size(); ++i) json += (i ? ", " : "") + std::to_string(ns[i]);
    json += "], \"seconds\": [";
    for (size_t i = 0; i < ts.size(); ++i) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.4f", ts[i]);
      json += (i ? ", " : "") + std::string(buf);
    }
    json += "]}";
    firstGen = false;
  }
  json += "]}";
  std::printf("%s\n", json.c_str());
}
