// The part of the Direct3D 9 pipeline that scenes need: vertex fetch, the vertex shader per vertex (in
// batches), near-plane clipping, perspective divide, the viewport (D3D9: pixel centres at integer
// coordinates), back-face culling, top-left rasterisation, perspective-correct varyings, a z-buffer, the pixel
// shader per 2x2 quad, texkill, and a float RGBA target. Anything a scene asks for beyond this is an error.
#pragma once
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vm/exec/engine.h"
#include "vm/exec/machine.h"

namespace hlslc::vm {

struct Attribute {
  isa::DclUsage usage;
  int index;
  std::vector<std::array<float, 4>> data;  // one per vertex
};

enum class Topology { TriangleList, TriangleStrip };

struct Mesh {
  std::vector<Attribute> attributes;
  std::vector<uint32_t> indices;  // triangle list, or strip (every other triangle has its winding reversed)
  Topology topology = Topology::TriangleList;
  size_t VertexCount() const { return attributes.empty() ? 0 : attributes[0].data.size(); }
};

enum class Cull { None, CW, CCW };

namespace raster {
struct Scratch;
}
// The buffers a draw keeps for the next draw into the same target (vertices, triangles, bins; vm/raster/raster.h),
// so that frames after the first allocate nothing and touch no fresh pages. Not copied with the target: a copy
// starts empty (two targets never share them, so draws into different targets may run at once).
class DrawScratch {
 public:
  DrawScratch();
  DrawScratch(const DrawScratch&);
  DrawScratch(DrawScratch&&) noexcept;
  DrawScratch& operator=(const DrawScratch&);
  DrawScratch& operator=(DrawScratch&&) noexcept;
  ~DrawScratch();
  raster::Scratch& Get();
  int Threads() const;  // the thread count of the last draw that used it (1 before any)

 private:
  std::unique_ptr<raster::Scratch> p_;
};

struct Target {
  int width = 0, height = 0;
  std::vector<float> rgba;   // width * height * 4 (oC0)
  std::array<std::vector<float>, 3> extra;  // oC1..oC3, allocated when the pixel shader writes them
  std::vector<float> depth;  // width * height
  DrawScratch scratch;
  // Sizes the buffers and clears them (colour to `clear`, depth to 1); the storage is kept when the size repeats.
  void Resize(int w, int h, std::array<float, 4> clear);
  // Sizes the buffers without clearing them, for a draw with DrawOptions::clear (which clears each tile as it
  // rasterises it); until such a draw the pixels are unspecified.
  void SetSize(int w, int h);
};

struct ShaderBinding {
  const Program* program = nullptr;
  Constants constants;
  std::array<SamplerState, 16> samplers{};
};

struct DrawStats {
  uint64_t vertices = 0, pixels = 0, quads = 0, instructions = 0, triangles = 0, culled = 0, clipped = 0;
  // What the draw modelled (hlslc render --stats "modeled"): the precision each stage ran at, whether pixels
  // went through the depth test, whether the pixel shader took derivatives (dsx/dsy or an implicit-LOD
  // texture read) and whether it sampled a bound texture (filtering).
  Precision vsPrecision = Precision::Fp32, psPrecision = Precision::Fp32;
  bool depthTested = false, derivatives = false, filtered = false;
};

struct DrawOptions {
  // The model both shaders run under (vm::Machine applies it: the pixel shader gets the precision model, the
  // vertex shader fp32, or double under ref; docs/vm.md "Precision models and numeric rules").
  Numerics numerics;
  // Threads that shade and rasterise (1: the calling thread only; 0: std::thread::hardware_concurrency()).
  // The image is the same bits for every count (docs/vm.md "Threads").
  int threads = 1;
  // Where shaders run (the seam for vm/jit): when set, each Machine of the draw (the vertex stage, one per
  // thread for the pixel stage) gets a runner made here for its program (null: the interpreter).
  std::function<std::unique_ptr<ShaderRunner>(const Program&, const Numerics&)> runners;
  // Clear the target first, colour to this and depth to 1: the same pixels as Target::Resize's clear before the
  // draw, but each tile is cleared in the tile buffer that rasterises it (docs/vm.md "Threads and the batch
  // layout"), so the clear costs no pass of its own over the target. Also when the draw fails: every pixel is
  // then cleared or drawn.
  std::optional<std::array<float, 4>> clear;
};

// Draws; returns false with `error` when the shaders and the mesh do not fit together or execution fails.
bool Draw(const Mesh& mesh, ShaderBinding& vs, ShaderBinding& ps, Cull cull, Target& target, DrawStats& stats,
          std::string& error, const DrawOptions& options);
inline bool Draw(const Mesh& mesh, ShaderBinding& vs, ShaderBinding& ps, Cull cull, Target& target, DrawStats& stats,
                 std::string& error, const Numerics& numerics = {}) {
  DrawOptions o;
  o.numerics = numerics;
  return Draw(mesh, vs, ps, cull, target, stats, error, o);
}

}  // namespace hlslc::vm
