// Benchmark (not a test; HLSLC_JIT=ON builds): the reference workload of shared/reference/performance-anchors.md,
// the 1024x1024 Phong scene, rendered on the interpreter and on the JIT in the same run, frames alternating; the
// median frame time (whole render: compile, vertex and pixel shading, rasterisation) and the median draw time of
// each, per fragment, and the ratio; the two images must be identical bit for bit.
//   build/tests/hlslc_jit_bench [frames] [scene.toml]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "compiler/scene/scene.h"
#include "vm/jit/jit.h"

using namespace hlslc;
using Clock = std::chrono::steady_clock;

namespace {
double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
}  // namespace

int main(int argc, char** argv) {
  int frames = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;
  std::string path = argc > 2 ? argv[2] : std::string(HLSLC_SOURCE_DIR) + "/samples/phong.toml";
  scene::Scene sc;
  std::string error;
  if (!scene::LoadScene(path, sc, error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 1;
  }
  if (argc <= 2) sc.width = sc.height = 1024;
  auto engine = vm::jit::Engine::Create(error);
  if (!engine) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 1;
  }
  scene::Scene jitted = sc;
  jitted.engine = engine.get();
  // the first JIT frame compiles the shaders (cached after): timed apart
  scene::RenderResult warm;
  auto t0 = Clock::now();
  if (!scene::Render(jitted, warm, error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 1;
  }
  double firstJit = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  std::vector<double> frameI, frameJ, drawI, drawJ;
  scene::RenderResult ri, rj;
  for (int f = 0; f < frames; ++f) {
    for (int k = 0; k < 2; ++k) {
      scene::RenderResult r;
      auto s = Clock::now();
      if (!scene::Render(k ? jitted : sc, r, error)) {
        std::fprintf(stderr, "%s\n", error.c_str());
        return 1;
      }
      double ms = std::chrono::duration<double, std::milli>(Clock::now() - s).count();
      (k ? frameJ : frameI).push_back(ms);
      (k ? drawJ : drawI).push_back(r.drawSeconds * 1e3);
      (k ? rj : ri) = std::move(r);
    }
  }
  bool same = ri.target.rgba.size() == rj.target.rgba.size() &&
              std::memcmp(ri.target.rgba.data(), rj.target.rgba.data(), ri.target.rgba.size() * sizeof(float)) == 0 &&
              std::memcmp(ri.target.depth.data(), rj.target.depth.data(), ri.target.depth.size() * sizeof(float)) == 0;
  double px = double(ri.stats.pixels);
  double fi = Median(frameI), fj = Median(frameJ), di = Median(drawI), dj = Median(drawJ);
  std::printf("fragments %llu; JIT target %s; programs on the JIT %d\n", (unsigned long long)ri.stats.pixels,
              engine->Target().c_str(), engine->prepared);
  for (const std::string& why : engine->fallbacks) std::printf("  interpreter: %s\n", why.c_str());
  std::printf("interpreter: frame %8.1f ms %7.1f ns/fragment, draw %8.1f ms %7.1f ns/fragment\n", fi, fi * 1e6 / px, di,
              di * 1e6 / px);
  std::printf("JIT:         frame %8.1f ms %7.1f ns/fragment, draw %8.1f ms %7.1f ns/fragment (first frame, compiling: %.1f ms)\n",
              fj, fj * 1e6 / px, dj, dj * 1e6 / px, firstJit);
  std::printf("ratio JIT / interpreter: frame %.3f, draw %.3f; images %s\n", fj / fi, dj / di, same ? "identical" : "DIFFER");
  // The pixel shader alone, over as many 64-lane batches as the frame has fragments: interpolated-looking inputs, the
  // constants 0.5 (no texture), the same Machine for both engines.
  std::string lerr;
  auto prog = vm::Load(ri.psTokens, lerr);
  double si = 0, sj = 0;
  if (prog) {
    vm::Constants k;
    k.f.assign(64, {0.5f, 0.25f, 0.75f, 1.f});
    vm::Machine m(*prog);
    m.SetConstants(&k);
    auto setInputs = [&]() {
      for (int r = 0; r < 8; ++r)
        for (int c = 0; c < 4; ++c)
          for (int l = 0; l < vm::kLanes; ++l)
            m.Reg(vm::File::Texture, r)[size_t(c)][size_t(l)] = m.Reg(vm::File::Input, r % 2)[size_t(c)][size_t(l)] =
                0.1f + 0.05f * float(l) + 0.2f * float(c) - 0.03f * float(r);
    };
    std::string why;
    auto runner = engine->Prepare(*prog, vm::Numerics{}, why);
    size_t batches = size_t(px) / vm::kLanes + 1;
    for (int k2 = 0; k2 < 2 && runner; ++k2) {
      std::vector<double> t;
      for (int rep = 0; rep < 3; ++rep) {
        setInputs();
        auto s0 = Clock::now();
        for (size_t b = 0; b < batches; ++b)
          if ((k2 ? runner->Run(m) : m.Run()) != vm::ExecStatus::Ok) return 1;
        t.push_back(std::chrono::duration<double, std::nano>(Clock::now() - s0).count() / double(batches * vm::kLanes));
      }
      (k2 ? sj : si) = Median(t);
    }
    std::printf("pixel shader alone: interpreter %.2f ns/fragment, JIT %.2f ns/fragment, ratio %.3f\n", si, sj, sj / si);
  }
  std::printf("{\"frames\":%d,\"fragments\":%llu,\"interp_frame_ms\":%.2f,\"jit_frame_ms\":%.2f,\"interp_draw_ms\":%.2f,"
              "\"jit_draw_ms\":%.2f,\"jit_first_frame_ms\":%.2f,\"interp_ps_ns\":%.2f,\"jit_ps_ns\":%.2f,\"identical\":%s}\n",
              frames, (unsigned long long)ri.stats.pixels, fi, fj, di, dj, firstJit, si, sj, same ? "true" : "false");
  return same ? 0 : 1;
}
