// Benchmark (not a test): microseconds per in-process compile of each sample entry point, with the
// preprocess-only time of the same file measured in the same run as the baseline.
//   build/tests/hlslc_compile_bench [iterations] [filter] [--stages] [--lines] [--copies K]
// With a filter ("phong.fx:PS", "phong", "PS") only the matching cases run: for callgrind, one shader at a time.
// --stages adds the split of a compile over its stages (µs per compile: preprocess, parse, sema = LowerEntry,
// opt = the pass pipeline, codegen = Select + register allocation, emit = program, bytecode and listing, check =
// the profile checker; rest = everything else, e.g. freeing the AST).
// --lines compiles a generated shader of 1x, 4x, 16x, 64x and 256x copies of phong.fx's pixel shader (each copy
// its own function, all called from the entry point; 256 copies are about 2,800 lines and 2,600 statements) and
// prints µs per source line: flat when the compiler is linear. --copies K runs only K copies (with --lines), for
// callgrind: instructions per line do not move with the machine's load.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "compiler/driver/driver.h"

using namespace hlslc;

namespace {

double Run(const std::string& src, const std::string& target, const std::string& entry, bool ppOnly, int n,
           driver::StageTimes* stages = nullptr) {
  auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < n; ++i) {
    SourceManager sm;
    DiagEngine d(sm);
    driver::CompileOptions o;
    o.file = "bench.fx";
    o.target = target;
    o.entry = entry;
    o.preprocessOnly = ppOnly;
    o.stageTimes = stages;
    driver::Compile(src, o, sm, d);
  }
  auto t1 = std::chrono::steady_clock::now();
  return std::chrono::duration<double, std::micro>(t1 - t0).count() / n;
}

std::string ReadSample(const char* name) {
  std::ifstream in(std::string(HLSLC_SOURCE_DIR) + "/samples/" + name);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// k copies of phong.fx's pixel shader, copy i named PS<i> and scaled by its own uniform, summed by main.
std::string Copies(int k) {
  std::string s;
  for (int i = 0; i < k; ++i) {
    std::string n = std::to_string(i);
    s += "float4 tint" + n + ";\n";
    s += "float4 PS" + n + "(float3 Light, float3 Norm, float3 View)\n{\n";
    s += "    float4 diffuse = { 1.0f, 0.0f, 0.0f, 1.0f};\n";
    s += "    float4 ambient = { 0.1f, 0.0f, 0.0f, 1.0f};\n";
    s += "    float3 Normal = normalize(Norm);\n";
    s += "    float3 LightDir = normalize(Light);\n";
    s += "    float3 ViewDir = normalize(View);\n";
    s += "    float4 diff = saturate(dot(Normal, LightDir)); // diffuse component\n";
    s += "    float3 Reflect = normalize(2 * diff * Normal - LightDir);\n";
    s += "    float4 specular = pow(saturate(dot(Reflect, ViewDir)), 8); // R.V^n\n";
    s += "    return (ambient + diffuse * diff + specular) * tint" + n + ";\n}\n\n";
  }
  s += "float4 main(float3 Light: TEXCOORD0, float3 Norm : TEXCOORD1, float3 View : TEXCOORD2) : COLOR\n{\n";
  s += "    float4 c = 0;\n";
  for (int i = 0; i < k; ++i) s += "    c += PS" + std::to_string(i) + "(Light, Norm, View);\n";
  return s + "    return c;\n}\n";
}

}  // namespace

int main(int argc, char** argv) {
  int n = 300;
  const char* filter = nullptr;
  bool stages = false, lines = false;
  int onlyCopies = 0;
  int positional = 0;
  for (int a = 1; a < argc; ++a) {
    if (std::strcmp(argv[a], "--stages") == 0) stages = true;
    else if (std::strcmp(argv[a], "--lines") == 0) lines = true;
    else if (std::strcmp(argv[a], "--copies") == 0 && a + 1 < argc) onlyCopies = std::atoi(argv[++a]);
    else if (positional++ == 0) n = std::max(1, std::atoi(argv[a]));
    else filter = argv[a];
  }
  const char* cases[][3] = {{"ambient.fx", "VS", "vs_1_1"}, {"ambient.fx", "PS", "ps_2_0"},
                            {"diffuse.fx", "VS", "vs_1_1"}, {"diffuse.fx", "PS", "ps_2_0"},
                            {"phong.fx", "VS", "vs_1_1"},   {"phong.fx", "PS", "ps_2_0"},
                            {"selfshadow.fx", "PS", "ps_2_0"}};
  std::printf("%-16s %-3s %-7s %12s %14s %8s", "sample", "ep", "profile", "us/compile", "us/preprocess", "ratio");
  if (stages) std::printf(" %7s %7s %7s %7s %7s %7s %7s %7s", "pp", "parse", "sema", "opt", "codegen", "emit", "check", "rest");
  std::printf("\n");
  for (auto& c : cases) {
    std::string name = std::string(c[0]) + ":" + c[1];
    if (filter && name.find(filter) == std::string::npos) continue;
    std::string src = ReadSample(c[0]);
    double pp = Run(src, c[2], c[1], true, n);
    driver::StageTimes st;
    double full = Run(src, c[2], c[1], false, n, stages ? &st : nullptr);
    std::printf("%-16s %-3s %-7s %12.1f %14.1f %8.1f", c[0], c[1], c[2], full, pp, full / pp);
    if (stages) {
      double k = 1e-3 / n;  // ns in total -> µs per compile
      double sum = st.pp + st.parse + st.sema + st.opt + st.codegen + st.emit + st.check;
      std::printf(" %7.1f %7.1f %7.1f %7.1f %7.1f %7.1f %7.1f %7.1f", st.pp * k, st.parse * k, st.sema * k,
                  st.opt * k, st.codegen * k, st.emit * k, st.check * k, full - sum * k);
    }
    std::printf("\n");
  }
  if (lines) {
    std::printf("\n%-8s %8s %12s %10s\n", "copies", "lines", "us/compile", "us/line");
    for (int k : {1, 4, 16, 64, 256}) {
      if (onlyCopies > 0 && k != onlyCopies) continue;
      std::string src = Copies(k);
      size_t lineCount = size_t(std::count(src.begin(), src.end(), '\n'));
      int reps = std::max(1, n / k);
      double us = Run(src, "ps_3_sw", "main", false, reps);
      std::printf("%-8d %8zu %12.1f %10.3f\n", k, lineCount, us, us / double(lineCount));
    }
  }
}
