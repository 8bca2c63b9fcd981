// libFuzzer target: TOML scene text -> scene::LoadScene (from a temporary file: the loader reads a path) ->
// scene::Render. The temporary directory holds copies of the samples' effects, so seeds taken from
// samples/*.toml find their .fx files. Harness limits (not defects): the render target is capped at 16x16,
// mesh segments at 24, procedural textures at 32x32, and a scene may only name files inside the directory.
#include <unistd.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "common.h"
#include "compiler/scene/scene.h"

using namespace hlslc;

#ifndef HLSLC_SOURCE_DIR
#error "HLSLC_SOURCE_DIR must name the source tree"
#endif

namespace {

namespace fs = std::filesystem;

const std::string& WorkDir() {
  static const std::string dir = [] {
    char tmpl[] = "/tmp/hlslc-fuzz-scene-XXXXXX";
    if (!mkdtemp(tmpl)) fuzz::Fail("mkdtemp failed");
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(fs::path(HLSLC_SOURCE_DIR) / "samples", ec)) {
      std::string ext = e.path().extension().string();
      if (ext == ".fx" || ext == ".hlsl" || ext == ".obj") fs::copy_file(e.path(), fs::path(tmpl) / e.path().filename(), ec);
    }
    // A plain pixel shader and a vertex shader for [ps]/[vs] scenes.
    std::ofstream(fs::path(tmpl) / "ps.hlsl") << "float4 tint;\nsampler2D s;\n"
        "float4 main(float2 uv : TEXCOORD0) : COLOR { return tint * tex2D(s, uv) + float4(uv, 0, 1); }\n";
    std::ofstream(fs::path(tmpl) / "vs.hlsl") << "float4x4 m : WORLDVIEWPROJECTION;\n"
        "struct O { float4 p : POSITION; float2 t : TEXCOORD0; };\n"
        "O main(float4 p : POSITION, float2 t : TEXCOORD0) { O o; o.p = mul(p, m); o.t = t; return o; }\n";
    return std::string(tmpl);
  }();
  return dir;
}

bool Inside(const std::string& path) {
  if (path.empty()) return true;
  std::string dir = WorkDir() + "/";
  return path.compare(0, dir.size(), dir) == 0 && path.find("/..") == std::string::npos;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > (1 << 14)) return 0;
  const std::string path = WorkDir() + "/fuzz-" + std::to_string(getpid()) + ".toml";
  {
    FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) fuzz::Fail("cannot write " + path);
    std::fwrite(data, 1, size, f);
    std::fclose(f);
  }
  scene::Scene sc;
  std::string error;
  bool ok = scene::LoadScene(path, sc, error);
  std::remove(path.c_str());
  if (!ok) return 0;
  // Only files of the work directory (no /dev/zero, no huge files of the machine).
  if (!Inside(sc.effect) || !Inside(sc.vs.file) || !Inside(sc.ps.file) || !Inside(sc.meshFile)) return 0;
  for (auto& t : sc.textures) {
    if (!t.file.empty()) {
      std::string f = t.file[0] == '/' ? t.file : (fs::path(sc.baseDir) / t.file).lexically_normal().string();
      if (!Inside(f)) return 0;
    }
    t.width = std::clamp(t.width, 1, 32);
    t.height = std::clamp(t.height, 1, 32);
    t.squares = std::clamp(t.squares, 1, 32);
  }
  sc.width = std::min(sc.width, 16);
  sc.height = std::min(sc.height, 16);
  sc.segments[0] = std::clamp(sc.segments[0], -24, 24);
  sc.segments[1] = std::clamp(sc.segments[1], -24, 24);
  scene::RenderResult r;
  (void)scene::Render(sc, r, error);
  return 0;
}
