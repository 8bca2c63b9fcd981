// Triangle setup: assembly (lists, strips), near-plane clipping (Sutherland-Hodgman against z >= 0 in clip
// space), perspective divide, the viewport (D3D9: pixel centres at integer coordinates), back-face culling, the
// edge functions with the top-left rule (watertight: a shared edge is evaluated the same way from both of its
// triangles), the bounds, and binning into tiles.
#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <thread>

#include "vm/raster/raster.h"

namespace hlslc::vm::raster {

namespace {

// A vertex on the screen: x, y, z, 1/w, then the varyings divided by w.
void Project(const float* clip, size_t nv, int W, int H, float* out) {
  float w = clip[3];
  if (!(w > 1e-20f)) w = 1e-20f;  // near-plane clipping keeps w > 0; guard against w -> 0
  float invW = 1 / w;
  out[0] = (clip[0] * invW + 1) * 0.5f * float(W);
  out[1] = (1 - clip[1] * invW) * 0.5f * float(H);
  out[2] = clip[2] * invW;
  out[3] = invW;
  for (size_t j = 0; j < nv * 4; ++j) out[4 + j] = clip[4 + j] * invW;
}

// Sutherland-Hodgman against the D3D near plane z >= 0; vertices of `stride` floats (position, varyings).
void ClipNear(const std::vector<float>& poly, size_t stride, std::vector<float>& out) {
  out.clear();
  size_t n = poly.size() / stride;
  for (size_t i = 0; i < n; ++i) {
    const float* a = &poly[i * stride];
    const float* b = &poly[((i + 1) % n) * stride];
    float da = a[2], db = b[2];
    if (da >= 0) out.insert(out.end(), a, a + stride);
    if ((da >= 0) != (db >= 0)) {
      float t = da / (da - db);
      for (size_t k = 0; k < stride; ++k) out.push_back(a[k] + t * (b[k] - a[k]));
    }
  }
}

}  // namespace

namespace {

constexpr size_t kSetupRun = 2048;  // primitives per run

void SetupPrimitives(const Mesh& mesh, const ClipVertices& verts, const std::vector<float>& screen, size_t nv, Cull cull,
                     int W, int H, size_t first, size_t last, SetupRun& out) {
  const size_t n = verts.count, stride = verts.stride, sstride = 4 + nv * 4, vstride = nv * 4;
  std::vector<float>& clipped = out.clipScreen;  // screen vertices of a clipped polygon
  std::vector<float>& poly = out.poly;
  const bool strip = mesh.topology == Topology::TriangleStrip;
  for (size_t prim = first; prim < last; ++prim) {
    const size_t t = strip ? prim : prim * 3;
    ++out.triangles;
    uint32_t idx[3];
    for (int k = 0; k < 3; ++k) {
      // strips: triangle t is (t, t+1, t+2), odd ones as (t+1, t, t+2) to keep one winding
      size_t at = t + size_t(k);
      if (strip && (t & 1) && k < 2) at = t + size_t(1 - k);
      idx[k] = mesh.indices[at];
      if (idx[k] >= n) {
        out.error = fmt::format("index {} out of range ({} vertices)", idx[k], n);
        return;
      }
    }
    bool needsClip = false;
    for (uint32_t i : idx) needsClip = needsClip || verts.data[i * stride + 2] < 0 || verts.data[i * stride + 3] <= 0;
    // the polygon's screen vertices and the offsets of their varyings
    const float* sv[4];
    uint32_t vo[4];
    size_t count = 3;
    if (!needsClip) {
      for (int k = 0; k < 3; ++k) {
        sv[k] = &screen[idx[k] * sstride];
        vo[k] = uint32_t(idx[k] * vstride);
      }
    } else {
      ++out.clipped;
      poly.clear();
      for (uint32_t i : idx) poly.insert(poly.end(), &verts.data[i * stride], &verts.data[i * stride] + stride);
      ClipNear(poly, stride, out.clipScreen);
      poly.swap(out.clipScreen);
      count = poly.size() / stride;
      if (count < 3) continue;
      clipped.assign(count * sstride, 0);
      for (size_t k = 0; k < count; ++k) {
        Project(&poly[k * stride], nv, W, H, &clipped[k * sstride]);
        vo[k] = uint32_t(out.vary.size());
        out.vary.insert(out.vary.end(), &clipped[k * sstride + 4], &clipped[k * sstride + 4] + vstride);
        sv[k] = &clipped[k * sstride];
      }
    }
    for (size_t k = 1; k + 1 < count; ++k) {
      size_t ia = 0, ib = k, ic = k + 1;
      const float *a = sv[ia], *b = sv[ib], *c = sv[ic];
      double area = double(b[0] - a[0]) * (c[1] - a[1]) - double(c[0] - a[0]) * (b[1] - a[1]);
      if (area == 0 || !std::isfinite(area)) continue;
      // Screen y points down: clockwise on screen has positive area. D3DCULL_CCW culls counter-clockwise.
      if ((cull == Cull::CCW && area < 0) || (cull == Cull::CW && area > 0)) {
        ++out.culled;
        continue;
      }
      SetupTri tri;
      tri.face = area > 0 ? 1.f : -1.f;
      if (area < 0) std::swap(b, c), std::swap(ib, ic), area = -area;
      tri.area = area;
      const float* v[3] = {a, b, c};
      const size_t vi[3] = {ia, ib, ic};
      for (int j = 0; j < 3; ++j) {
        tri.x[j] = v[j][0];
        tri.y[j] = v[j][1];
        tri.z[j] = v[j][2];
        tri.invW[j] = v[j][3];
        tri.vary[j] = vo[vi[j]];
      }
      // edges (b, c), (c, a), (a, b). Top-left rule: a pixel centre exactly on an edge belongs to the triangle
      // when the edge is a top edge (horizontal, walked rightwards in this clockwise order) or a left edge
      // (walked upwards; y points down).
      // Watertight: an edge is evaluated from its lesser vertex (by y, then x) whichever way the triangle walks
      // it, and negated for the other way (negation commutes with rounding), so the two triangles of a shared
      // edge get exactly opposite values at every pixel and the top-left rule gives each pixel on it to one of
      // them; evaluated from each triangle's own first vertex, the roundings differed and a pixel within a
      // rounding of the edge could be covered twice or not at all.
      const float* e[3][2] = {{b, c}, {c, a}, {a, b}};
      for (int j = 0; j < 3; ++j) {
        const float *p = e[j][0], *q = e[j][1];
        double dx = q[0] - p[0], dy = q[1] - p[1];
        tri.topLeft[j] = (dy == 0 && dx > 0) || dy < 0;
        const bool flip = q[1] < p[1] || (q[1] == p[1] && q[0] < p[0]);
        if (flip) std::swap(p, q);
        const double sign = flip ? -1.0 : 1.0;
        tri.ex[j] = sign * double(q[0] - p[0]);
        tri.ey[j] = sign * double(q[1] - p[1]);
        tri.px[j] = p[0];
        tri.py[j] = p[1];
      }
      // Bounds clamped to the viewport before the conversion to int: huge screen coordinates are finite floats
      // far outside the int range.
      auto clampTo = [](float x, int size) { return std::clamp(x, -2.f, float(size) + 2.f); };
      float minx = clampTo(std::min({a[0], b[0], c[0]}), W), maxx = clampTo(std::max({a[0], b[0], c[0]}), W);
      float miny = clampTo(std::min({a[1], b[1], c[1]}), H), maxy = clampTo(std::max({a[1], b[1], c[1]}), H);
      tri.x0 = std::max(0, int(std::floor(minx))) & ~1, tri.x1 = std::min(W - 1, int(std::ceil(maxx)));
      tri.y0 = std::max(0, int(std::floor(miny))) & ~1, tri.y1 = std::min(H - 1, int(std::ceil(maxy)));
      out.tris.push_back(tri);
      out.clippedTri.push_back(needsClip ? 1 : 0);
    }
  }
}

// The run's triangles into the tiles their bounds touch, in draw order (a counting sort: the counts, their
// running sums, then the triangles placed from the last one back).
void BinRun(int tilesX, int tilesY, SetupRun& r) {
  const size_t tiles = size_t(tilesX) * size_t(tilesY);
  std::vector<uint32_t>& start = r.binStart;
  start.assign(tiles + 1, 0);
  auto each = [&](const SetupTri& tri, auto&& f) {
    if (tri.x1 < tri.x0 || tri.y1 < tri.y0) return;
    for (int ty = tri.y0 / kTile; ty <= tri.y1 / kTile; ++ty)
      for (int tx = tri.x0 / kTile; tx <= tri.x1 / kTile; ++tx) f(size_t(ty) * size_t(tilesX) + size_t(tx));
  };
  for (const SetupTri& tri : r.tris) each(tri, [&](size_t t) { ++start[t]; });
  uint32_t sum = 0;
  for (size_t t = 0; t < tiles; ++t) start[t] = sum += start[t];  // the end of each tile's list
  start[tiles] = sum;
  r.binTris.resize(sum);
  for (size_t i = r.tris.size(); i-- > 0;) each(r.tris[i], [&](size_t t) { r.binTris[--start[t]] = uint32_t(i); });
}

}  // namespace

void SizeProjection(const ClipVertices& verts, size_t nv, Scratch& scratch) {
  scratch.screen.resize(verts.count * (4 + nv * 4));
  scratch.setup.vary.resize(verts.count * nv * 4);
}

void ProjectVertices(const ClipVertices& verts, size_t nv, int W, int H, size_t first, size_t last, Scratch& scratch) {
  const size_t stride = verts.stride, sstride = 4 + nv * 4, vstride = nv * 4;
  float* screen = scratch.screen.data();
  float* vary = scratch.setup.vary.data();
  for (size_t i = first; i < last; ++i) {
    Project(&verts.data[i * stride], nv, W, H, screen + i * sstride);
    // (with no varyings, vstride 0, vary may be null: copy_n of nothing)
    std::copy_n(screen + i * sstride + 4, vstride, vary + i * vstride);
  }
}

// Over `threads` threads, in runs of primitives each set up and binned by one thread; the tiles take the runs in
// draw order, so the triangles, their varyings, the statistics, the first error and the bins are the same for
// every thread count.
bool SetupTriangles(const Mesh& mesh, const ClipVertices& verts, size_t nv, Cull cull, int W, int H, int threads,
                    Scratch& scratch, DrawStats& stats, std::string& error) {
  Setup& out = scratch.setup;
  // Threads only for big meshes (kMinPrimitives each at least): for fewer, setup takes about a millisecond and a
  // thread's start and join cost as much, more on a loaded machine.
  constexpr size_t kMinPrimitives = 4096;
  threads = std::max(1, std::min(threads, int(mesh.indices.size() / 3 / kMinPrimitives)));
  out.tilesX = (W + kTile - 1) / kTile;
  out.tilesY = (H + kTile - 1) / kTile;
  const bool strip = mesh.topology == Topology::TriangleStrip;
  const size_t ni = mesh.indices.size();
  const size_t prims = ni < 3 ? 0 : strip ? ni - 2 : ni / 3;
  std::vector<SetupRun>& runs = out.runs;
  runs.resize((prims + kSetupRun - 1) / kSetupRun);
  const float* projectedVary = out.vary.data();
  ParallelFor(scratch.pool, threads, runs.size(), [&](size_t k) {
    SetupRun& r = runs[k];
    r.tris.clear();
    r.clippedTri.clear();
    r.vary.clear();
    r.triangles = r.culled = r.clipped = 0;
    r.error.clear();
    SetupPrimitives(mesh, verts, scratch.screen, nv, cull, W, H, k * kSetupRun, std::min(prims, (k + 1) * kSetupRun), r);
    // the varyings' storage is final now
    for (size_t i = 0; i < r.tris.size(); ++i) r.tris[i].varyBase = r.clippedTri[i] ? r.vary.data() : projectedVary;
    BinRun(out.tilesX, out.tilesY, r);
  });
  const size_t tiles = size_t(out.tilesX) * size_t(out.tilesY);
  out.binSize.assign(tiles, 0);
  for (const SetupRun& r : runs) {
    stats.triangles += r.triangles;
    stats.culled += r.culled;
    stats.clipped += r.clipped;
    if (!r.error.empty()) {  // the first error in draw order; the primitives after it were not set up
      error = r.error;
      runs.clear();
      return false;
    }
    for (size_t t = 0; t < tiles; ++t) out.binSize[t] += r.binStart[t + 1] - r.binStart[t];
  }
  return true;
}

}  // namespace hlslc::vm::raster
