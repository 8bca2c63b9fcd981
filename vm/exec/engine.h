// Where another engine runs shaders instead of the interpreter (vm/jit, the optional LLVM JIT): vm::Draw asks
// a binding's engine for a runner once per draw and sets it as the Machine's runner (Machine::Run's seam); a
// runner executes the program over the batch exactly as the interpreter would (same results, same status).
// An engine that cannot run a program under a model returns no runner, and the interpreter runs it.
#pragma once
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "vm/exec/machine.h"

namespace hlslc::vm {

// The fragment stage of one pixel-shader batch as vm/raster/tile.cpp can hand it to a runner
// (ShaderRunner::PrepareFragments / RunFragments) instead of doing it around Machine::Run: the interpolation of
// the inputs from the planes of each quad's triangle, the pixel shader, then quad by quad in lane order the depth
// test (LESS) against the tile's depth buffer and the colour write (oC0) into its colour buffer where it passed.
// The results must be tile.cpp's bit for bit (its Tile::Interpolate and Tile::Flush say the operations).
//
// Planes (per slot, `planeStride` floats): (c, a, b) of 1/w, then of each component in `comps` (divided by w);
// a lane's value is ((c + a dx) + b dy) * r with r = 1 / q, q the 1/w plane's value ((c + a dx) + b dy; exactly
// 0 counts as 1e-30), and lanes of quads at or past `n` get 0.
struct FragmentLayout {
  struct Comp {
    File file;
    int index;
    int comp;
  };
  std::vector<Comp> comps;  // the interpolated input components, in the order of their planes
  size_t planeStride = 0;   // 3 * (1 + comps.size())
};

// One batch (the layout's): read-only but for the tile buffers and `pixels`. Standard layout: the JIT reads
// the fields by offsetof.
struct FragmentBatch {
  int32_t n;            // quads (1..kLanes / 4)
  const int32_t* slot;  // per quad: its triangle's planes at planes + slot * planeStride
  const float* planes;
  const float* dx;      // per lane: the pixel's integer offsets from its triangle's reference point
  const float* dy;
  const float* z;       // per quad: its four pixels' depths
  const int32_t* qi;    // per quad: its index in the tile buffers (4 depths, then 4 x 4 colours, per quad)
  uint64_t live;        // the covered lanes that passed the early depth test (LaneMask)
  float* depth;
  float* color;
  uint64_t pixels;      // out (added to): the pixels that passed the depth test
};

// A runner executes a program over a Machine's batch (machine.h's ShaderRunner: Draw sets Machine::runner).
using BatchRunner = ShaderRunner;

class ShaderEngine {
 public:
  virtual ~ShaderEngine() = default;
  // A runner for `p` under `n`, or nullptr (the interpreter runs it). `p` outlives the runner.
  virtual std::unique_ptr<BatchRunner> Prepare(const Program& p, const Numerics& n) = 0;
};

}  // namespace hlslc::vm
