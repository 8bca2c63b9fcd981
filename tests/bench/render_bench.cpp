// Benchmark (not a test): the reference workload of shared/reference/performance-anchors.md, the 1024x1024
// Phong scene, rendered on the VM, against a baseline measured in the same run: the article's Phong pixel math
// as plain scalar C++ over the same number of fragments (what the interpreter's overhead is measured against).
//   build/tests/hlslc_render_bench [frames]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "compiler/scene/scene.h"

using namespace hlslc;
using Clock = std::chrono::steady_clock;

static double PhongNative(size_t fragments) {
  // Inputs vary per fragment like interpolated vectors; the math is the article's pixel shader.
  volatile float sink = 0;
  auto t0 = Clock::now();
  float acc = 0;
  for (size_t i = 0; i < fragments; ++i) {
    float f = float(i % 1024) / 1024.f, g = float(i / 1024 % 1024) / 1024.f;
    float n[3] = {f - 0.5f, g - 0.5f, 0.7f}, l[3] = {-0.45f, 0.55f, 0.7f}, v[3] = {0.1f * f, 0.2f * g, 1.0f};
    auto norm = [](float* a) {
      float s = 1 / std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
      a[0] *= s, a[1] *= s, a[2] *= s;
    };
    norm(n), norm(l), norm(v);
    float diff = std::fmin(1.f, std::fmax(0.f, n[0] * l[0] + n[1] * l[1] + n[2] * l[2]));
    float r[3] = {2 * diff * n[0] - l[0], 2 * diff * n[1] - l[1], 2 * diff * n[2] - l[2]};
    norm(r);
    float rv = std::fmin(1.f, std::fmax(0.f, r[0] * v[0] + r[1] * v[1] + r[2] * v[2]));
    float spec = std::pow(rv, 8.f);
    acc += 0.1f + diff + spec;
  }
  sink = acc;
  (void)sink;
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

int main(int argc, char** argv) {
  int frames = argc > 1 ? std::atoi(argv[1]) : 3;
  scene::Scene sc;
  std::string error;
  if (!scene::LoadScene(std::string(HLSLC_SOURCE_DIR) + "/samples/phong.toml", sc, error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 1;
  }
  sc.width = sc.height = 1024;
  double best = 1e30;
  scene::RenderResult r;
  for (int f = 0; f < frames; ++f) {
    scene::RenderResult rr;
    auto t0 = Clock::now();
    if (!scene::Render(sc, rr, error)) {
      std::fprintf(stderr, "%s\n", error.c_str());
      return 1;
    }
    best = std::min(best, std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    r = std::move(rr);
  }
  double native = 1e30;
  for (int f = 0; f < frames; ++f) native = std::min(native, PhongNative(r.stats.pixels));
  double perFragVm = best * 1e6 / double(r.stats.pixels), perFragNative = native * 1e6 / double(r.stats.pixels);
  std::printf("fragments %llu, VM instructions %llu (per batch of 16 lanes)\n", (unsigned long long)r.stats.pixels,
              (unsigned long long)r.stats.instructions);
  std::printf("VM render (compile + whole pipeline): %8.1f ms  %7.1f ns/fragment\n", best, perFragVm);
  std::printf("native scalar Phong math baseline:     %8.1f ms  %7.1f ns/fragment\n", native, perFragNative);
  std::printf("ratio VM / native: %.1f\n", best / native);
  return 0;
}
