// A tile: its triangles' quads (edge functions per row and column, exactly the reference expression), early
// depth rejection, perspective-correct interpolation into the pixel shader's input registers, the pixel shader
// over batches of 16 quads, then the depth test and the colour writes in draw order. Compiled once per SIMD
// target (Highway's dynamic dispatch, like vm/exec/run.cpp); no FMA contraction, so every target gives the
// same bits.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "vm/raster/tile.cpp"
#ifndef HWY_DISABLED_TARGETS
#define HWY_DISABLED_TARGETS (HWY_SSSE3 | HWY_SSE4 | HWY_AVX3_DL)
#endif
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "vm/raster/raster.h"

HWY_BEFORE_NAMESPACE();
namespace hlslc::vm::raster {
namespace HWY_NAMESPACE {
namespace {

constexpr int kQuads = kLanes / 4;

struct Batch {
  int n = 0;
  int qx[kQuads], qy[kQuads];
  uint32_t cover[kQuads];  // 4 bits: the pixels the triangle covers and that passed the early depth test
  float z[kQuads][4];
};

class Tile {
 public:
  Tile(TileWorker& w) : w_(w), ctx_(w.ctx), target_(*ctx_.target) {
    for (const Varying& v : *ctx_.varyings) inputs_.push_back(&w_.vm.Reg(v.psFile, v.psIndex));
    vpos_ = &w_.vm.Reg(File::Misc, 0);
    vface_ = &w_.vm.Reg(File::Misc, 1);
    colorFile_ = ctx_.ps->version.major == 1 ? File::Temp : File::ColorOut;  // ps_1_x: the colour is r0
  }
  bool Run(int tile);

 private:
  void Triangle(const SetupTri& t, int X0, int X1, int Y0, int Y1);
  void Emit(const SetupTri& t, int qx, int qy, uint32_t cover, const double (&w)[3][4]);
  bool Flush();

  TileWorker& w_;
  const DrawContext& ctx_;
  Target& target_;
  std::vector<Vec*> inputs_;
  Vec *vpos_, *vface_;
  File colorFile_;
  Batch b_;
  bool failed_ = false;
};

bool Tile::Run(int tile) {
  const Setup& s = *ctx_.setup;
  int tx = tile % s.tilesX, ty = tile / s.tilesX;
  int X0 = tx * kTile, Y0 = ty * kTile;
  int X1 = std::min(target_.width, X0 + kTile) - 1, Y1 = std::min(target_.height, Y0 + kTile) - 1;
  b_.n = 0;
  for (uint32_t i : s.bins[size_t(tile)]) {
    Triangle(s.tris[i], X0, X1, Y0, Y1);
    if (failed_) return false;
  }
  return Flush();
}

void Tile::Triangle(const SetupTri& t, int X0, int X1, int Y0, int Y1) {
  const int x0 = std::max(t.x0, X0), x1 = std::min(t.x1, X1);
  const int y0 = std::max(t.y0, Y0), y1 = std::min(t.y1, Y1);
  if (x0 > x1 || y0 > y1) return;
  const int W = target_.width, H = target_.height;
  // ex * (y - py) per row and ey * (x - px) per column: the two products of the edge function
  constexpr int kMax = kTile + 2;
  double colTerm[3][kMax];
  const int cols = x1 - x0 + 2;
  for (int e = 0; e < 3; ++e)
    for (int i = 0; i < cols; ++i) colTerm[e][i] = t.ey[e] * (double(x0 + i) - t.px[e]);
  for (int qy = y0; qy <= y1; qy += 2) {
    double rowTerm[3][2];
    for (int e = 0; e < 3; ++e)
      for (int r = 0; r < 2; ++r) rowTerm[e][r] = t.ex[e] * (double(qy + r) - t.py[e]);
    for (int qx = x0; qx <= x1; qx += 2) {
      double w[3][4];
      uint32_t cover = 0;
      for (int p = 0; p < 4; ++p) {
        int ci = qx - x0 + (p & 1);
        for (int e = 0; e < 3; ++e) w[e][p] = rowTerm[e][p >> 1] - colTerm[e][ci];
        bool in = (w[0][p] > 0 || (w[0][p] == 0 && t.topLeft[0])) && (w[1][p] > 0 || (w[1][p] == 0 && t.topLeft[1])) &&
                  (w[2][p] > 0 || (w[2][p] == 0 && t.topLeft[2]));
        int x = qx + (p & 1), y = qy + (p >> 1);
        if (in && x < W && y < H) cover |= 1u << p;
      }
      if (!cover) continue;
      Emit(t, qx, qy, cover, w);
      if (failed_) return;
    }
  }
}

void Tile::Emit(const SetupTri& t, int qx, int qy, uint32_t cover, const double (&w)[3][4]) {
  ++w_.stats.quads;
  w_.stats.depthTested = true;  // every covered pixel goes through the z test
  // perspective-correct weights (l / (1/w interpolated)) and linear z/w, per pixel, in double
  alignas(32) double l[3][4], iw[4];
  alignas(16) float z[4], bary[3][4];
  for (int e = 0; e < 3; ++e)
    for (int p = 0; p < 4; ++p) l[e][p] = w[e][p] / t.area;
  for (int p = 0; p < 4; ++p) {
    double v = l[0][p] * double(t.invW[0]) + l[1][p] * double(t.invW[1]) + l[2][p] * double(t.invW[2]);
    iw[p] = v == 0 ? 1e-30 : v;
  }
  for (int e = 0; e < 3; ++e)
    for (int p = 0; p < 4; ++p) bary[e][p] = float(l[e][p] / iw[p]);
  for (int p = 0; p < 4; ++p) z[p] = float(l[0][p] * double(t.z[0]) + l[1][p] * double(t.z[1]) + l[2][p] * double(t.z[2]));
  // Early depth rejection: a pixel that fails the test now fails it after shading too (depth only decreases
  // and nothing else writes it), so it is shaded only as a helper of its quad, and a quad of such pixels not
  // at all. The test after shading decides.
  const int W = target_.width;
  for (int p = 0; p < 4; ++p)
    if ((cover & (1u << p)) && !(z[p] < target_.depth[size_t(qy + (p >> 1)) * size_t(W) + size_t(qx + (p & 1))])) cover &= ~(1u << p);
  if (!cover) return;
  const int q = b_.n++;
  b_.qx[q] = qx;
  b_.qy[q] = qy;
  b_.cover[q] = cover;
  const float* vary = ctx_.setup->vary.data();
  const float *va = vary + t.vary[0], *vb = vary + t.vary[1], *vc = vary + t.vary[2];
  for (size_t k = 0; k < inputs_.size(); ++k) {
    Vec& r = *inputs_[k];
    for (int c = 0; c < 4; ++c) {
      size_t j = k * 4 + size_t(c);
      float* out = &r[size_t(c)][size_t(q * 4)];
      const float a0 = va[j], a1 = vb[j], a2 = vc[j];
      for (int p = 0; p < 4; ++p) {
        float v = 0;
        v += bary[0][p] * a0;
        v += bary[1][p] * a1;
        v += bary[2][p] * a2;
        out[p] = v;
      }
    }
  }
  // vPos (misc 0): the pixel's integer coordinates (D3D9 samples pixel centres at integers); vFace (misc 1)
  for (int p = 0; p < 4; ++p) {
    size_t lane = size_t(q * 4 + p);
    (*vpos_)[0][lane] = float(qx + (p & 1));
    (*vpos_)[1][lane] = float(qy + (p >> 1));
    (*vpos_)[2][lane] = (*vpos_)[3][lane] = 0;
    for (int c = 0; c < 4; ++c) (*vface_)[size_t(c)][lane] = t.face;
    b_.z[q][p] = z[p];
  }
  if (b_.n == kQuads && !Flush()) failed_ = true;
}

bool Tile::Flush() {
  if (b_.n == 0) return true;
  Machine& vm = w_.vm;
  // The inputs are not cleared by Reset (Machine::SetInputs): the lanes of a partial batch get zeros, so every
  // lane is the same whichever batches ran before (and so whichever thread ran the tile).
  if (b_.n < kQuads) {
    for (Vec* r : inputs_)
      for (auto& c : *r) std::fill(c.begin() + 4 * b_.n, c.end(), 0.f);
    for (Vec* r : {vpos_, vface_})
      for (auto& c : *r) std::fill(c.begin() + 4 * b_.n, c.end(), 0.f);
  }
  LaneMask live = 0;
  for (int q = 0; q < b_.n; ++q) live |= LaneMask(b_.cover[q]) << (4 * q);
  vm.liveMask = live;
  ExecStatus st = vm.Run();
  if (st != ExecStatus::Ok) {
    vm.Reset();
    w_.error = st == ExecStatus::StepLimit
                   ? fmt::format("pixel shader exceeded the step limit ({} instructions per pixel)", vm.stepLimit)
                   : "pixel shader execution failed";
    b_.n = 0;
    return false;
  }
  const Vec& color = vm.Reg(colorFile_, 0);
  const int W = target_.width;
  for (int q = 0; q < b_.n; ++q) {
    for (int p = 0; p < 4; ++p) {
      size_t lane = size_t(q * 4 + p);
      if (!(b_.cover[q] & (1u << p)) || (vm.killed & (LaneMask(1) << lane))) continue;
      size_t at = size_t(b_.qy[q] + (p >> 1)) * size_t(W) + size_t(b_.qx[q] + (p & 1));
      float z = b_.z[q][p];
      if (!(z < target_.depth[at])) continue;
      target_.depth[at] = z;
      for (int c = 0; c < 4; ++c) target_.rgba[at * 4 + size_t(c)] = color[size_t(c)][lane];
      for (int rt = 1; rt <= 3; ++rt) {
        if (!ctx_.writesColor[size_t(rt)]) continue;
        std::vector<float>& buf = target_.extra[size_t(rt - 1)];
        const Vec& o = vm.Reg(File::ColorOut, rt);
        for (int c = 0; c < 4; ++c) buf[at * 4 + size_t(c)] = o[size_t(c)][lane];
      }
      ++w_.stats.pixels;
    }
  }
  vm.Reset();  // after the outputs are read: ready for the next batch's inputs
  b_.n = 0;
  return true;
}

}  // namespace

bool RasterTileTarget(TileWorker& worker, int tile) { return Tile(worker).Run(tile); }

}  // namespace HWY_NAMESPACE
}  // namespace hlslc::vm::raster
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace hlslc::vm::raster {
HWY_EXPORT(RasterTileTarget);
bool RasterTile(TileWorker& worker, int tile) { return HWY_DYNAMIC_DISPATCH(RasterTileTarget)(worker, tile); }
}  // namespace hlslc::vm::raster
#endif
