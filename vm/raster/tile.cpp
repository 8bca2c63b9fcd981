// A tile: its triangles' quads, early depth rejection, perspective-correct interpolation into the pixel shader's
// input registers, the pixel shader over batches of 16 quads, then the depth test and the colour writes in draw
// order. Compiled once per SIMD target (Highway's dynamic dispatch, like vm/exec/run.cpp); no FMA contraction
// and only lane-wise IEEE operations, so every target (whatever its vector length) gives the same bits.
//
// Coverage is exact: per edge (p, q) of the triangle, w = double(q.x - p.x) * (y - p.y) - double(q.y - p.y) *
// (x - p.x) (raster.h), the two products each rounded once, then their difference, evaluated for a pixel row of
// the triangle's columns at once in double vectors; a pixel is covered when w > 0 for all three edges, or w == 0
// on an edge that is a top or left edge (the tie rule; setup.cpp). z and the varyings come from plane equations
// set up in double once per triangle and tile and evaluated in float (PlaneSetup, Interpolate; docs/vm.md "The
// pipeline"). A pixel shader's runner may take a batch's whole fragment stage instead (interpolation, shading,
// depth test and colour writes: ShaderRunner::PrepareFragments, vm/jit's fused function) with the same bits.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "vm/raster/tile.cpp"
#ifndef HWY_DISABLED_TARGETS
#define HWY_DISABLED_TARGETS (HWY_SSSE3 | HWY_SSE4 | HWY_AVX3_DL)
#endif
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/cache_control.h>
#include <hwy/highway.h>

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>

#include "vm/raster/raster.h"

HWY_BEFORE_NAMESPACE();
namespace hlslc::vm::raster {
namespace HWY_NAMESPACE {
namespace {

namespace hn = hwy::HWY_NAMESPACE;

constexpr int kQuads = kLanes / 4;

struct Batch {
  int n = 0;
  int qx[kQuads], qy[kQuads];
  int32_t qi[kQuads];      // the quad's index in the tile buffers (TileBuffers)
  uint32_t cover[kQuads];  // 4 bits: the pixels the triangle covers and that passed the early depth test
  float z[kQuads][4];
  int32_t slot[kQuads] = {};  // the quad's triangle: its planes in Tile::planes_ (one slot per run of a triangle)
  // each lane's pixel relative to its triangle's reference point (Planes): small integers, exact
  alignas(64) float dx[kLanes] = {}, dy[kLanes] = {};
  int slots = 0;
};

// One quad row (two pixel rows) of a triangle inside a tile: the coverage per pixel column from the triangle's
// first column (at most kTile columns).
using q4 = hn::CappedTag<float, 4>;
struct QuadRow {
  uint64_t cover[2];  // bit i: pixel column i of the row is covered (and inside the target)
};

class Tile {
 public:
  Tile(TileWorker& w)
      : w_(w), ctx_(w.ctx), target_(*ctx_.target), tz_(w.buffers->depth.data()), tc_(w.buffers->color.data()) {
    for (size_t k = 0; k < ctx_.varyings->size(); ++k) {
      const Varying& v = (*ctx_.varyings)[k];
      Vec* r = &w_.vm.Reg(v.psFile, v.psIndex);
      inputs_.push_back(r);
      for (int c = 0; c < 4; ++c)
        if ((v.psReads >> c) & 1) comps_.push_back({(*r)[size_t(c)].data(), k * 4 + size_t(c)});
    }
    vpos_ = &w_.vm.Reg(File::Misc, 0);
    vface_ = &w_.vm.Reg(File::Misc, 1);
    colorFile_ = ctx_.ps->version.major == 1 ? File::Temp : File::ColorOut;  // ps_1_x: the colour is r0
    planeStride_ = 3 * (1 + comps_.size());
    planes_.assign(size_t(kQuads) * planeStride_, 0.f);
    cur_.assign(planeStride_, 0.f);
    // The seam for vm/jit's fused fragment stage (ShaderRunner::PrepareFragments, vm/exec/engine.h): the runner
    // then interpolates, shades, tests depth and writes colour in one call per batch (Flush). Only oC0: a
    // shader writing more render targets keeps this file's path.
    const bool extra = ctx_.writesColor[1] || ctx_.writesColor[2] || ctx_.writesColor[3];
    if (ShaderRunner* runner = w_.vm.runner; runner && !extra && colorFile_ == File::ColorOut) {
      FragmentLayout layout;
      layout.planeStride = planeStride_;
      for (size_t k = 0; k < ctx_.varyings->size(); ++k) {
        const Varying& v = (*ctx_.varyings)[k];
        for (int c = 0; c < 4; ++c)
          if ((v.psReads >> c) & 1) layout.comps.push_back({v.psFile, v.psIndex, c});
      }
      fused_ = runner->PrepareFragments(layout);
    }
  }
  // Rasterises tile `tile` into the tile buffers and writes them to the target (also when the shader fails:
  // the tile's pixels are then final either way). False with the worker's error when the shader fails.
  bool Run(int tile);

 private:
  void Triangle(const SetupTri& t, int X0, int X1, int Y0, int Y1);
  void Planes(const SetupTri& t, float* out) const;
  void Emit(const SetupTri& t, int qx, int qy, uint32_t cover);
  void Interpolate();
  bool Flush();
  void ClearBuffers();
  void LoadBuffers();
  void WriteBack();
  void FillTarget();

  TileWorker& w_;
  const DrawContext& ctx_;
  Target& target_;
  float* tz_;  // the tile's depth and colour (TileBuffers)
  float* tc_;
  int X0_ = 0, Y0_ = 0, w_px_ = 0, h_px_ = 0;  // the tile's first pixel and its size inside the target
  std::vector<Vec*> inputs_;
  // the input components the pixel shader reads (Varying::psReads): the row to interpolate into and the
  // component's offset in a vertex's varyings
  struct Comp {
    float* out;
    size_t at;
  };
  std::vector<Comp> comps_;
  Vec *vpos_, *vface_;
  File colorFile_;
  Batch b_;
  QuadRow row_;
  // The planes of the batch's triangles, kPlaneStride floats a slot: per plane (c, a, b) with f(x, y) = (c + a *
  // (x - rx)) + b * (y - ry) about the triangle's reference point (rx, ry) in the tile, first 1/w, then each
  // component of comps_ divided by w. The current triangle's are in cur_ (planesReady_: computed).
  size_t planeStride_ = 0;
  std::vector<float> planes_, cur_;
  bool planesReady_ = false;
  const SetupTri* slotTri_ = nullptr;  // the triangle of the batch's last slot
  int rx_ = 0, ry_ = 0;                // the current triangle's reference point (integers)
  float zPlane_[3] = {};               // its z plane
  bool failed_ = false;
  bool fused_ = false;  // the runner does the fragment stage (Flush)
};

bool Tile::Run(int tile) {
  const Setup& s = *ctx_.setup;
  int tx = tile % s.tilesX, ty = tile / s.tilesX;
  X0_ = tx * kTile;
  Y0_ = ty * kTile;
  const int X1 = std::min(target_.width, X0_ + kTile) - 1, Y1 = std::min(target_.height, Y0_ + kTile) - 1;
  w_px_ = X1 - X0_ + 1;
  h_px_ = Y1 - Y0_ + 1;
  if (s.binSize[size_t(tile)] == 0) {  // (the schedule hands out an empty tile only when the draw clears)
    if (ctx_.clear) FillTarget();
    return true;
  }
  if (ctx_.clear)
    ClearBuffers();
  else
    LoadBuffers();
  b_.n = 0;
  b_.slots = 0;
  slotTri_ = nullptr;
  failed_ = false;
  for (const SetupRun& r : s.runs) {  // the runs in draw order, each run's triangles of the tile in draw order
    const uint32_t* bin = r.binTris.data();
    for (uint32_t k = r.binStart[size_t(tile)], e = r.binStart[size_t(tile) + 1]; k < e && !failed_; ++k)
      Triangle(r.tris[bin[k]], X0_, X1, Y0_, Y1);
    if (failed_) break;
  }
  const bool ok = !failed_ && Flush();
  WriteBack();
  return ok;
}

// ---- the tile buffers (TileBuffers: quad (i, j) of the tile at i + j * kTile / 2; depth as its four pixels,
// colour as four channel rows of its four pixels) ----

constexpr size_t kQuadsPerRow = kTile / 2;

// n floats from src to dst (dst 16-byte aligned from some element on: every pixel of an RGBA row is) with
// streaming stores where dst is aligned: the target is written once a frame and not read during the draw.
void PutRow(float* dst, const float* src, size_t n) {
  const hn::CappedTag<float, 4> d4;
  const size_t n4 = hn::Lanes(d4);
  size_t i = 0;
  for (; i < n && (reinterpret_cast<uintptr_t>(dst + i) % 16) != 0; ++i) dst[i] = src[i];
  for (; i + 4 <= n; i += 4)
    for (size_t k = 0; k < 4; k += n4) hn::Stream(hn::LoadU(d4, src + i + k), d4, dst + i + k);
  for (; i < n; ++i) dst[i] = src[i];
}

void Tile::ClearBuffers() {
  const std::array<float, 4>& clear = *ctx_.clear;
  alignas(64) float quad[16];
  for (size_t c = 0; c < 4; ++c)
    for (size_t p = 0; p < 4; ++p) quad[c * 4 + p] = clear[c];
  const size_t rows = size_t(h_px_ + 1) / 2, cols = size_t(w_px_ + 1) / 2;
  for (size_t qr = 0; qr < rows; ++qr) {
    for (size_t qc = 0; qc < cols; ++qc) {
      const size_t qi = qr * kQuadsPerRow + qc;
      std::memcpy(tc_ + qi * 16, quad, sizeof quad);
      for (size_t p = 0; p < 4; ++p) tz_[qi * 4 + p] = 1.0f;
    }
  }
}

void Tile::LoadBuffers() {
  const size_t W = size_t(target_.width);
  if (w_px_ < kTile || h_px_ < kTile) {  // pixels outside the target: never covered, defined anyway
    std::fill_n(tz_, size_t(kTile * kTile), 0.f);
    std::fill_n(tc_, size_t(kTile * kTile * 4), 0.f);
  }
  for (int ly = 0; ly < h_px_; ++ly) {
    const size_t at = size_t(Y0_ + ly) * W + size_t(X0_);
    const float* d = target_.depth.data() + at;
    const float* c = target_.rgba.data() + at * 4;
    for (int lx = 0; lx < w_px_; ++lx) {
      const size_t qi = size_t(ly / 2) * kQuadsPerRow + size_t(lx / 2), p = size_t((lx & 1) + 2 * (ly & 1));
      tz_[qi * 4 + p] = d[lx];
      for (size_t k = 0; k < 4; ++k) tc_[qi * 16 + k * 4 + p] = c[size_t(lx) * 4 + k];
    }
  }
}

void Tile::WriteBack() {
  const size_t W = size_t(target_.width), w = size_t(w_px_);
  // (each pixel row of a quad interleaved straight into its row: no staging of the quad's 16 floats, whose
  // halves read back as wider loads would stall store forwarding)
  const hn::CappedTag<float, 2> d2;
  const size_t n2 = hn::Lanes(d2);
  alignas(64) float rowC[2][kTile * 4];
  alignas(64) float rowD[2][kTile];
  for (int ly = 0; ly < h_px_; ly += 2) {
    const size_t qr = size_t(ly / 2);
    for (size_t qc = 0; qc < (w + 1) / 2; ++qc) {
      const size_t qi = qr * kQuadsPerRow + qc;
      const float* q = tc_ + qi * 16;
      for (size_t r = 0; r < 2; ++r)
        for (size_t i = 0; i < 2; i += n2) {
          const size_t p = 2 * r + i;
          hn::StoreInterleaved4(hn::Load(d2, q + p), hn::Load(d2, q + 4 + p), hn::Load(d2, q + 8 + p), hn::Load(d2, q + 12 + p),
                                d2, &rowC[r][qc * 8 + 4 * i]);
        }
      rowD[0][qc * 2] = tz_[qi * 4];
      rowD[0][qc * 2 + 1] = tz_[qi * 4 + 1];
      rowD[1][qc * 2] = tz_[qi * 4 + 2];
      rowD[1][qc * 2 + 1] = tz_[qi * 4 + 3];
    }
    for (int r = 0; r < 2 && ly + r < h_px_; ++r) {
      const size_t at = size_t(Y0_ + ly + r) * W + size_t(X0_);
      PutRow(target_.rgba.data() + at * 4, rowC[r], w * 4);
      PutRow(target_.depth.data() + at, rowD[r], w);
    }
  }
}

void Tile::FillTarget() {
  const std::array<float, 4>& clear = *ctx_.clear;
  const size_t W = size_t(target_.width), w = size_t(w_px_);
  alignas(64) float rowC[kTile * 4];
  alignas(64) float rowD[kTile];
  for (size_t i = 0; i < w; ++i) {
    for (size_t c = 0; c < 4; ++c) rowC[i * 4 + c] = clear[c];
    rowD[i] = 1.0f;
  }
  for (int ly = 0; ly < h_px_; ++ly) {
    const size_t at = size_t(Y0_ + ly) * W + size_t(X0_);
    PutRow(target_.rgba.data() + at * 4, rowC, w * 4);
    PutRow(target_.depth.data() + at, rowD, w);
  }
}

// The planes f(x, y) = (c + a * (x - rx)) + b * (y - ry) through the values f0, f1, f2 at a triangle's vertices,
// about the reference point (rx, ry): the coefficients computed in double from the vertices' float coordinates
// (one reciprocal of the determinant per triangle) and rounded to float once.
struct PlaneSetup {
  double dx1, dy1, dx2, dy2, inv, ox, oy;  // edges from vertex 0, 1 / det, (rx, ry) - vertex 0
  PlaneSetup(const SetupTri& t, int rx, int ry) {
    const double x0 = t.x[0], y0 = t.y[0];
    dx1 = double(t.x[1]) - x0, dy1 = double(t.y[1]) - y0, dx2 = double(t.x[2]) - x0, dy2 = double(t.y[2]) - y0;
    const double det = dx1 * dy2 - dx2 * dy1;
    inv = det != 0 ? 1 / det : 0;
    ox = double(rx) - x0;
    oy = double(ry) - y0;
  }
  void Plane(double f0, double f1, double f2, float* out) const {
    const double d1 = f1 - f0, d2 = f2 - f0;
    const double a = (d1 * dy2 - d2 * dy1) * inv, b = (d2 * dx1 - d1 * dx2) * inv;
    out[0] = float(f0 + a * ox + b * oy);
    out[1] = float(a);
    out[2] = float(b);
  }
};

void Tile::Planes(const SetupTri& t, float* out) const {
  const PlaneSetup ps(t, rx_, ry_);
  ps.Plane(t.invW[0], t.invW[1], t.invW[2], out);
  const float* vary = t.varyBase;
  const float *va = vary + t.vary[0], *vb = vary + t.vary[1], *vc = vary + t.vary[2];
  for (size_t k = 0; k < comps_.size(); ++k) {
    const size_t j = comps_[k].at;
    ps.Plane(va[j], vb[j], vc[j], out + 3 * (k + 1));
  }
}

// The coverage bits of a pixel row: per edge e, with R_e = ex * (y - py) (one per row) and C_e = ey * (x - px)
// (per column, colTerm), the edge function is w_e = R_e - C_e, and since a difference of finite doubles is
// positive exactly when R_e > C_e and zero exactly when they are equal, "w_e > 0, or w_e == 0 on a top or left
// edge" (kTL bit e) is R_e > C_e, or R_e >= C_e: one compare per edge instead of the subtraction and three
// compares, the same bits.
template <int kTL> uint64_t RowCover(const double (&colTerm)[3][kTile], double R0, double R1, double R2, int padded) {
  const hn::ScalableTag<double> d;
  const int N = int(hn::Lanes(d));
  const auto r0 = hn::Set(d, R0), r1 = hn::Set(d, R1), r2 = hn::Set(d, R2);
  uint64_t bits = 0;
  for (int i = 0; i < padded; i += N) {
    const auto c0 = hn::Load(d, colTerm[0] + i), c1 = hn::Load(d, colTerm[1] + i), c2 = hn::Load(d, colTerm[2] + i);
    const auto in0 = (kTL & 1) ? hn::Ge(r0, c0) : hn::Gt(r0, c0);
    const auto in1 = (kTL & 2) ? hn::Ge(r1, c1) : hn::Gt(r1, c1);
    const auto in2 = (kTL & 4) ? hn::Ge(r2, c2) : hn::Gt(r2, c2);
    uint8_t m[8] = {};
    hn::StoreMaskBits(d, hn::And(in0, hn::And(in1, in2)), m);
    bits |= uint64_t(m[0]) << i;
  }
  return bits;
}

using RowCoverFn = uint64_t (*)(const double (&)[3][kTile], double, double, double, int);
constexpr RowCoverFn kRowCover[8] = {RowCover<0>, RowCover<1>, RowCover<2>, RowCover<3>,
                                     RowCover<4>, RowCover<5>, RowCover<6>, RowCover<7>};

// Coverage: the edge function w_e = ex * (y - py) - ey * (x - px) of each edge, in double, exactly the
// reference expression (the two products rounded once each, then the difference; no FMA), for a whole pixel row
// of the triangle's columns in vectors (RowCover); a pixel is covered when every w_e > 0, or w_e == 0 on a top
// or left edge.
// z follows per covered quad (Emit) from the triangle's z plane in float (PlaneSetup: (c + a dx) + b dy, with dx,
// dy the pixel's integer offsets from the reference point); the varyings are interpolated when the batch is
// flushed (Interpolate).
void Tile::Triangle(const SetupTri& t, int X0, int X1, int Y0, int Y1) {
  const int x0 = std::max(t.x0, X0), x1 = std::min(t.x1, X1);
  const int y0 = std::max(t.y0, Y0), y1 = std::min(t.y1, Y1);
  if (x0 > x1 || y0 > y1) return;
  const int W = target_.width, H = target_.height;
  const hn::ScalableTag<double> d;
  const int N = int(hn::Lanes(d));
  const int cols = (x1 - x0) / 2 * 2 + 2;  // whole quads: at most kTile (x0 is even, the tile kTile wide)
  const int padded = (cols + N - 1) / N * N;
  rx_ = x0;
  ry_ = y0;
  planesReady_ = false;
  // ey * (x - px) per column: the second product of the edge function
  alignas(64) double colTerm[3][kTile];
  const auto iotaD = hn::Iota(d, double(x0));
  for (int e = 0; e < 3; ++e) {
    const auto ey = hn::Set(d, t.ey[e]), px = hn::Set(d, t.px[e]);
    for (int i = 0; i < padded; i += N) hn::Store(hn::Mul(ey, hn::Sub(hn::Add(iotaD, hn::Set(d, double(i))), px)), d, colTerm[e] + i);
  }
  const int inside = std::min(cols, W - x0);  // columns inside the target
  const uint64_t colValid = inside >= 64 ? ~uint64_t(0) : (uint64_t(1) << inside) - 1;
  const RowCoverFn rowCover = kRowCover[(t.topLeft[0] ? 1 : 0) | (t.topLeft[1] ? 2 : 0) | (t.topLeft[2] ? 4 : 0)];
  PlaneSetup(t, rx_, ry_).Plane(t.z[0], t.z[1], t.z[2], zPlane_);
  QuadRow& row = row_;
  for (int qy = y0; qy <= y1; qy += 2) {
    for (int r = 0; r < 2; ++r) {
      // a row below the target is covered nowhere but gives its quads' helper pixels their values
      const int y = qy + r;
      // ex * (y - py): the first product, one per row
      const uint64_t bits = rowCover(colTerm, t.ex[0] * (double(y) - t.py[0]), t.ex[1] * (double(y) - t.py[1]),
                                     t.ex[2] * (double(y) - t.py[2]), padded);
      row.cover[r] = y < H ? bits & colValid : 0;
    }
    const uint64_t any = row.cover[0] | row.cover[1];
    if (!any) continue;
    const uint64_t quads = (any | (any >> 1)) & 0x5555555555555555ull;  // bit 2j: quad j has a covered pixel
    for (uint64_t q = quads; q; q &= q - 1) {
      const int col = std::countr_zero(q);
      const uint32_t cover = uint32_t((row.cover[0] >> col) & 3) | uint32_t(((row.cover[1] >> col) & 3) << 2);
      Emit(t, x0 + col, qy, cover);
      if (failed_) return;
    }
  }
}

void Tile::Emit(const SetupTri& t, int qx, int qy, uint32_t cover) {
  ++w_.stats.quads;
  w_.stats.depthTested = true;  // every covered pixel goes through the z test
  // z of the quad's pixels from the triangle's z plane, (c + a dx) + b dy with the pixels' integer offsets
  // from the reference point; early depth rejection: a pixel that fails the test now fails it after shading too
  // (depth only decreases and nothing else writes it), so it is shaded only as a helper of its quad, and a quad
  // of such pixels not at all. The test after shading decides.
  const int qi = ((qy - Y0_) >> 1) * int(kQuadsPerRow) + ((qx - X0_) >> 1);
  const float* depth = tz_ + size_t(qi) * 4;  // (the tile buffer: uncovered pixels compare too, then drop out)
  // (the offsets as vectors from constants: a vector load of a quad's four scalars just stored would stall store
  // forwarding)
  const q4 d4;
  const size_t n4 = hn::Lanes(d4);
  alignas(16) static constexpr float kOffX[4] = {0, 1, 0, 1}, kOffY[4] = {0, 0, 1, 1};
  const auto zc = hn::Set(d4, zPlane_[0]), za = hn::Set(d4, zPlane_[1]), zb = hn::Set(d4, zPlane_[2]);
  const auto dx = hn::Set(d4, float(qx - rx_)), dy = hn::Set(d4, float(qy - ry_));
  const int q = b_.n;  // the quad's place in the batch if it survives the early depth test
  uint32_t pass = 0;
  for (size_t i = 0; i < 4; i += n4) {
    const auto qdx = hn::Add(dx, hn::Load(d4, kOffX + i)), qdy = hn::Add(dy, hn::Load(d4, kOffY + i));
    const auto zv = hn::Add(hn::Add(zc, hn::Mul(za, qdx)), hn::Mul(zb, qdy));
    hn::StoreU(zv, d4, &b_.z[q][i]);
    hn::StoreU(qdx, d4, &b_.dx[size_t(q) * 4 + i]);
    hn::StoreU(qdy, d4, &b_.dy[size_t(q) * 4 + i]);
    uint8_t bits[8] = {};
    hn::StoreMaskBits(d4, hn::Lt(zv, hn::Load(d4, depth + i)), bits);
    pass |= uint32_t(bits[0]) << i;
  }
  cover &= pass;
  if (!cover) return;
  if (slotTri_ != &t) {  // the first quad of this triangle in the batch: a slot for its planes
    if (!planesReady_) {
      Planes(t, cur_.data());
      planesReady_ = true;
    }
    std::copy(cur_.begin(), cur_.end(), planes_.begin() + std::ptrdiff_t(size_t(b_.slots) * planeStride_));
    ++b_.slots;
    slotTri_ = &t;
  }
  ++b_.n;
  b_.qx[q] = qx;
  b_.qy[q] = qy;
  b_.qi[q] = qi;
  b_.cover[q] = cover;
  b_.slot[q] = b_.slots - 1;
  // vPos (misc 0): the pixel's integer coordinates (D3D9 samples pixel centres at integers); vFace (misc 1)
  if (ctx_.readsMisc) {
    for (int p = 0; p < 4; ++p) {
      size_t lane = size_t(q * 4 + p);
      (*vpos_)[0][lane] = float(qx + (p & 1));
      (*vpos_)[1][lane] = float(qy + (p >> 1));
      (*vpos_)[2][lane] = (*vpos_)[3][lane] = 0;
      for (int c = 0; c < 4; ++c) (*vface_)[size_t(c)][lane] = t.face;
    }
  }
  if (b_.n == kQuads && !Flush()) failed_ = true;
}

// The varyings of the batch's lanes, perspective-correct from the planes of the lane's triangle (Planes): with
// q = (c + a dx) + b dy of the 1/w plane (a zero q, only outside the triangle, taken as 1e-30) and r = 1 / q,
// each component is ((c + a dx) + b dy) * r of its plane of the values divided by w, in float. Runs of quads of
// one triangle (most of a batch) go in whole vectors: a vector that starts before the run keeps the lanes of the
// run before it; lanes after the run get values the next run (or the zeros of a partial batch) overwrites. Only
// the components the pixel shader reads (Varying::psReads; the Phong shader's t0-t2 .xyz) are interpolated.
void Tile::Interpolate() {
  const hn::ScalableTag<float> df;
  const int N = int(hn::Lanes(df));
  const auto zero = hn::Zero(df), one = hn::Set(df, 1.f), guard = hn::Set(df, 1e-30f);
  alignas(64) float rcp[kLanes];
  for (int q = 0; q < b_.n;) {
    int e = q + 1;
    while (e < b_.n && b_.slot[e] == b_.slot[q]) ++e;
    const float* pl = planes_.data() + size_t(b_.slot[q]) * planeStride_;
    const int first = 4 * q, end = 4 * e, start = first / N * N;
    const auto keep = hn::FirstN(df, size_t(first - start));  // lanes of the run before
    {
      const auto c = hn::Set(df, pl[0]), a = hn::Set(df, pl[1]), b = hn::Set(df, pl[2]);
      for (int i = start; i < end; i += N) {
        auto iw = hn::Add(hn::Add(c, hn::Mul(a, hn::Load(df, &b_.dx[i]))), hn::Mul(b, hn::Load(df, &b_.dy[i])));
        iw = hn::IfThenElse(hn::Eq(iw, zero), guard, iw);
        hn::Store(hn::Div(one, iw), df, rcp + i);
      }
    }
    for (size_t k = 0; k < comps_.size(); ++k) {
      const float* cp = pl + 3 * (k + 1);
      const auto c = hn::Set(df, cp[0]), a = hn::Set(df, cp[1]), b = hn::Set(df, cp[2]);
      float* out = comps_[k].out;
      for (int i = start; i < end; i += N) {
        const auto p = hn::Add(hn::Add(c, hn::Mul(a, hn::Load(df, &b_.dx[i]))), hn::Mul(b, hn::Load(df, &b_.dy[i])));
        auto v = hn::Mul(p, hn::Load(df, rcp + i));
        if (i == start && first != start) v = hn::IfThenElse(keep, hn::Load(df, out + i), v);
        hn::Store(v, df, out + i);
      }
    }
    q = e;
  }
}

bool Tile::Flush() {
  if (b_.n == 0) return true;
  Machine& vm = w_.vm;
  if (!fused_) Interpolate();
  // The inputs are not cleared by Reset (Machine::SetInputs): the lanes of a partial batch get zeros, so every
  // lane is the same whichever batches ran before (and so whichever thread ran the tile). (The fused stage
  // gives the interpolated components of those lanes zeros itself.)
  if (b_.n < kQuads) {
    if (!fused_)
      for (Vec* r : inputs_)
        for (auto& c : *r) std::fill(c.begin() + 4 * b_.n, c.end(), 0.f);
    if (ctx_.readsMisc)
      for (Vec* r : {vpos_, vface_})
        for (auto& c : *r) std::fill(c.begin() + 4 * b_.n, c.end(), 0.f);
  }
  LaneMask live = 0;
  for (int q = 0; q < b_.n; ++q) live |= LaneMask(b_.cover[q]) << (4 * q);
  vm.liveMask = live;
  FragmentBatch fb{};
  if (fused_) {
    fb.n = b_.n;
    fb.slot = b_.slot;
    fb.planes = planes_.data();
    fb.dx = b_.dx;
    fb.dy = b_.dy;
    fb.z = &b_.z[0][0];
    fb.qi = b_.qi;
    fb.live = live;
    fb.depth = tz_;
    fb.color = tc_;
  }
  ExecStatus st = fused_ ? vm.runner->RunFragments(vm, fb) : vm.Run();
  if (st != ExecStatus::Ok) {
    vm.Reset();
    w_.error = st == ExecStatus::StepLimit
                   ? fmt::format("pixel shader exceeded the step limit ({} instructions per pixel)", vm.stepLimit)
                   : "pixel shader execution failed";
    b_.n = 0;
    b_.slots = 0;
    slotTri_ = nullptr;
    return false;
  }
  if (fused_) {  // the runner has written the tile buffers
    w_.stats.pixels += fb.pixels;
    vm.Reset();
    b_.n = 0;
    b_.slots = 0;
    slotTri_ = nullptr;
    return true;
  }
  const Vec& color = vm.Reg(colorFile_, 0);
  const Vec* extra[3] = {};
  for (int rt = 1; rt <= 3; ++rt)
    if (ctx_.writesColor[size_t(rt)]) extra[rt - 1] = &vm.Reg(File::ColorOut, rt);
  const size_t W = size_t(target_.width);
  const bool anyExtra = extra[0] || extra[1] || extra[2];
  const LaneMask out = live & ~vm.killed;  // the covered lanes that texkill kept
  // Quad by quad in lane order (draw order: two quads of a batch may share a pixel; the four pixels of one quad
  // never do): the depth test of the quad's pixels against the tile buffer, then its colours (the batch's SoA
  // rows, the buffer's layout) blended into the buffer where the test passed.
  const hn::CappedTag<float, 4> d4;
  const size_t n4 = hn::Lanes(d4);
  const uint32_t laneBits = (1u << n4) - 1;
  for (int q = 0; q < b_.n; ++q) {
    const uint32_t m = uint32_t(out >> (4 * q)) & 0xF;
    if (!m) continue;
    const size_t lane0 = size_t(q) * 4;
    float* tz = tz_ + size_t(b_.qi[q]) * 4;
    float* tc = tc_ + size_t(b_.qi[q]) * 16;
    uint32_t pass = 0;
    for (size_t i = 0; i < 4; i += n4) {
      const uint8_t bits = uint8_t((m >> i) & laneBits);
      const auto z = hn::Load(d4, &b_.z[q][i]), old = hn::Load(d4, tz + i);
      const auto ok = hn::And(hn::LoadMaskBits(d4, &bits), hn::Lt(z, old));
      uint8_t okBits[8] = {};
      hn::StoreMaskBits(d4, ok, okBits);
      pass |= uint32_t(okBits[0]) << i;
      hn::Store(hn::IfThenElse(ok, z, old), d4, tz + i);
      for (size_t c = 0; c < 4; ++c)
        hn::Store(hn::IfThenElse(ok, hn::Load(d4, &color[c][lane0 + i]), hn::Load(d4, tc + c * 4 + i)), d4, tc + c * 4 + i);
    }
    if (!pass) continue;
    w_.stats.pixels += uint64_t(std::popcount(pass));
    if (!anyExtra) continue;
    const size_t base = size_t(b_.qy[q]) * W + size_t(b_.qx[q]);
    const size_t at[4] = {base, base + 1, base + W, base + W + 1};
    for (int rt = 0; rt < 3; ++rt) {
      if (!extra[rt]) continue;
      float* buf = target_.extra[size_t(rt)].data();
      for (int p = 0; p < 4; ++p) {
        if (!((pass >> p) & 1)) continue;
        const size_t lane = lane0 + size_t(p);
        for (int c = 0; c < 4; ++c) buf[at[p] * 4 + size_t(c)] = (*extra[rt])[size_t(c)][lane];
      }
    }
  }
  vm.Reset();  // after the outputs are read: ready for the next batch's inputs
  b_.n = 0;
  b_.slots = 0;
  slotTri_ = nullptr;
  return true;
}

}  // namespace

void RasterTilesTarget(TileWorker& worker, TileSchedule& schedule) {
  Tile tile(worker);
  const int tiles = int(schedule.order->size());
  for (int k = schedule.next++; k < tiles; k = schedule.next++) {
    const int t = (*schedule.order)[size_t(k)];
    if (t > schedule.failedTile.load()) continue;  // after the first failing tile (the caller clears it)
    const bool ok = tile.Run(t);
    (*schedule.done)[size_t(t)] = 1;
    if (!ok) {
      worker.failedTile = t;
      int cur = schedule.failedTile.load();
      while (t < cur && !schedule.failedTile.compare_exchange_weak(cur, t)) {
      }
      break;
    }
  }
  hwy::FlushStream();  // the streaming stores are visible before the thread is joined
}

}  // namespace HWY_NAMESPACE
}  // namespace hlslc::vm::raster
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace hlslc::vm::raster {
HWY_EXPORT(RasterTilesTarget);
void RasterTiles(TileWorker& worker, TileSchedule& schedule) { HWY_DYNAMIC_DISPATCH(RasterTilesTarget)(worker, schedule); }
}  // namespace hlslc::vm::raster
#endif
