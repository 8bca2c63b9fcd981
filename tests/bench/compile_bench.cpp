// Benchmark (not a test): microseconds per in-process compile of each sample entry point, with the
// preprocess-only time of the same file measured in the same run as the baseline.
//   build/tests/hlslc_compile_bench [iterations] [filter]
// With a filter ("phong.fx:PS", "phong", "PS") only the matching cases run: for callgrind, one shader at a time.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "compiler/driver/driver.h"

using namespace hlslc;

static double Run(const std::string& src, const std::string& target, const std::string& entry, bool ppOnly, int n) {
  auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < n; ++i) {
    SourceManager sm;
    DiagEngine d(sm);
    driver::CompileOptions o;
    o.file = "bench.fx";
    o.target = target;
    o.entry = entry;
    o.preprocessOnly = ppOnly;
    driver::Compile(src, o, sm, d);
  }
  auto t1 = std::chrono::steady_clock::now();
  return std::chrono::duration<double, std::micro>(t1 - t0).count() / n;
}

int main(int argc, char** argv) {
  int n = argc > 1 ? std::atoi(argv[1]) : 300;
  const char* cases[][3] = {{"ambient.fx", "VS", "vs_1_1"}, {"ambient.fx", "PS", "ps_2_0"},
                            {"diffuse.fx", "VS", "vs_1_1"}, {"diffuse.fx", "PS", "ps_2_0"},
                            {"phong.fx", "VS", "vs_1_1"},   {"phong.fx", "PS", "ps_2_0"},
                            {"selfshadow.fx", "PS", "ps_2_0"}};
  std::printf("%-16s %-3s %-7s %12s %14s %8s\n", "sample", "ep", "profile", "us/compile", "us/preprocess", "ratio");
  const char* filter = argc > 2 ? argv[2] : nullptr;
  for (auto& c : cases) {
    std::string name = std::string(c[0]) + ":" + c[1];
    if (filter && name.find(filter) == std::string::npos) continue;
    std::ifstream in(std::string(HLSLC_SOURCE_DIR) + "/samples/" + c[0]);
    std::stringstream ss;
    ss << in.rdbuf();
    double pp = Run(ss.str(), c[2], c[1], true, n);
    double full = Run(ss.str(), c[2], c[1], false, n);
    std::printf("%-16s %-3s %-7s %12.1f %14.1f %8.1f\n", c[0], c[1], c[2], full, pp, full / pp);
  }
}
