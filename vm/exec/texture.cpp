// Texture sampling: 2D, volume and cube maps, point/linear filtering, mip selection from 2x2-quad derivatives,
// wrap/clamp/mirror addressing. Texel centres sit at (i + 0.5) / size.
#include <algorithm>
#include <cmath>

#include "vm/exec/machine.h"

namespace hlslc::vm {

namespace {

template <class T> T AddressCoord(T t, Address a) {
  switch (a) {
    case Address::Wrap: return t - std::floor(t);
    case Address::Clamp: return std::clamp(t, T(0), T(1));
    case Address::Mirror: {
      T f = t - 2 * std::floor(t / 2);
      return f > 1 ? 2 - f : f;
    }
  }
  return t;
}

int Texel(int i, int n, Address a) {
  switch (a) {
    case Address::Wrap: return ((i % n) + n) % n;
    case Address::Clamp: return std::clamp(i, 0, n - 1);
    case Address::Mirror: {
      int p = ((i % (2 * n)) + 2 * n) % (2 * n);
      return p < n ? p : 2 * n - 1 - p;
    }
  }
  return 0;
}

template <class T> std::array<T, 4> Fetch(const Texture& t, int level, int face, int x, int y, int z = 0) {
  int w = std::max(1, t.width >> level), h = std::max(1, t.height >> level), d = std::max(1, t.depth >> level);
  const std::vector<float>& m = t.mips[size_t(level)];
  size_t at = (((size_t(face) * size_t(d) + size_t(z)) * size_t(h) + size_t(y)) * size_t(w) + size_t(x)) * 4;
  return {T(m[at]), T(m[at + 1]), T(m[at + 2]), T(m[at + 3])};
}

// Filtering runs in the engine's type T: float, or double under the double engine (fp24 and ref). `r` is the
// third coordinate of a volume texture (ignored otherwise).
template <class T>
std::array<T, 4> Filtered(const Texture& t, const SamplerState& s, int level, int face, T u, T v, T r, Filter f) {
  int w = std::max(1, t.width >> level), h = std::max(1, t.height >> level);
  int d = t.depth > 1 ? std::max(1, t.depth >> level) : 1;
  // A NaN or infinite coordinate reads texel (0, 0) of the level, unfiltered (docs/vm.md, "Texture sampling of
  // NaN/inf"). Finite coordinates, however large, are addressed into [0, 1] below, so the texel arithmetic
  // never leaves the int range.
  if (!std::isfinite(u) || !std::isfinite(v) || (t.depth > 1 && !std::isfinite(r))) return Fetch<T>(t, level, face, 0, 0);
  u = AddressCoord(u, face ? Address::Clamp : s.u);
  v = AddressCoord(v, face ? Address::Clamp : s.v);
  r = t.depth > 1 ? AddressCoord(r, s.w) : T(0.5);
  Address au = t.faces > 1 ? Address::Clamp : s.u, av = t.faces > 1 ? Address::Clamp : s.v, aw = s.w;
  T x = u * T(w) - T(0.5), y = v * T(h) - T(0.5), z = r * T(d) - T(0.5);
  if (f != Filter::Linear) {
    return Fetch<T>(t, level, face, Texel(int(std::floor(x + T(0.5))), w, au), Texel(int(std::floor(y + T(0.5))), h, av),
                    Texel(int(std::floor(z + T(0.5))), d, aw));
  }
  int x0 = int(std::floor(x)), y0 = int(std::floor(y)), z0 = int(std::floor(z));
  T fx = x - T(x0), fy = y - T(y0), fz = z - T(z0);
  auto plane = [&](int zi) {
    int zt = Texel(zi, d, aw);
    auto a = Fetch<T>(t, level, face, Texel(x0, w, au), Texel(y0, h, av), zt);
    auto b = Fetch<T>(t, level, face, Texel(x0 + 1, w, au), Texel(y0, h, av), zt);
    auto c = Fetch<T>(t, level, face, Texel(x0, w, au), Texel(y0 + 1, h, av), zt);
    auto e = Fetch<T>(t, level, face, Texel(x0 + 1, w, au), Texel(y0 + 1, h, av), zt);
    std::array<T, 4> p;
    for (int k = 0; k < 4; ++k) {
      size_t K = size_t(k);
      p[K] = (a[K] * (1 - fx) + b[K] * fx) * (1 - fy) + (c[K] * (1 - fx) + e[K] * fx) * fy;
    }
    return p;
  };
  std::array<T, 4> p0 = plane(z0);
  if (d == 1) return p0;
  std::array<T, 4> p1 = plane(z0 + 1);
  for (int k = 0; k < 4; ++k) p0[size_t(k)] = p0[size_t(k)] * (1 - fz) + p1[size_t(k)] * fz;
  return p0;
}

// Cube face selection (D3D order +X -X +Y -Y +Z -Z).
template <class T> int CubeFace(T x, T y, T z, T& s, T& t) {
  T ax = std::fabs(x), ay = std::fabs(y), az = std::fabs(z);
  T sc, tc, ma;
  int face;
  if (ax >= ay && ax >= az) {
    face = x >= 0 ? 0 : 1;
    sc = x >= 0 ? -z : z;
    tc = -y;
    ma = ax;
  } else if (ay >= az) {
    face = y >= 0 ? 2 : 3;
    sc = x;
    tc = y >= 0 ? z : -z;
    ma = ay;
  } else {
    face = z >= 0 ? 4 : 5;
    sc = z >= 0 ? x : -x;
    tc = -y;
    ma = az;
  }
  if (ma == 0) ma = 1;
  s = (sc / ma + 1) / 2;
  t = (tc / ma + 1) / 2;
  return face;
}

}  // namespace

template <class T>
void Machine::Sample(const XInst& in, const VecT<T>& coordIn, int sampler, VecT<T>& out, int mode, const VecT<T>* ddx,
                     const VecT<T>* ddy) {
  (void)in;
  const SamplerState* s = samplers_ && sampler >= 0 && sampler < 16 ? &(*samplers_)[size_t(sampler)] : nullptr;
  if (!s || !s->texture || s->texture->mips.empty()) {
    for (int l = 0; l < kLanes; ++l) {
      out[0][size_t(l)] = out[1][size_t(l)] = out[2][size_t(l)] = 0;
      out[3][size_t(l)] = 1;
    }
    return;
  }
  const Texture& t = *s->texture;
  VecT<T> coord = coordIn;
  if (mode == 1)
    for (int l = 0; l < kLanes; ++l) {
      T w = coord[3][size_t(l)];
      for (int c = 0; c < 3; ++c) coord[size_t(c)][size_t(l)] = w != 0 ? coord[size_t(c)][size_t(l)] / w : 0;
    }
  const int levels = int(t.mips.size());
  for (int l = 0; l < kLanes; ++l) {
    size_t L = size_t(l);
    int q = l & ~3;
    T lod = 0;
    if (mode == 3) {
      lod = coord[3][L];
    } else {
      auto dd = [&](int c, bool x) {
        if (ddx && x) return (*ddx)[size_t(c)][L];
        if (ddy && !x) return (*ddy)[size_t(c)][L];
        return coord[size_t(c)][size_t(q + (x ? 1 : 2))] - coord[size_t(c)][size_t(q)];
      };
      T dux = dd(0, true) * T(t.width), dvx = dd(1, true) * T(t.height);
      T duy = dd(0, false) * T(t.width), dvy = dd(1, false) * T(t.height);
      T dwx = 0, dwy = 0;
      if (t.depth > 1) dwx = dd(2, true) * T(t.depth), dwy = dd(2, false) * T(t.depth);
      T rho = std::max(std::sqrt(dux * dux + dvx * dvx + dwx * dwx), std::sqrt(duy * duy + dvy * dvy + dwy * dwy));
      lod = rho > 0 ? std::log2(rho) : T(-100);
      if (mode == 2) lod += coord[3][L];
    }
    // NaN LOD (from a NaN bias, texldl w or derivative) selects level 0; +-inf and huge values clamp to the
    // chain, so the level index is always in range.
    if (std::isnan(lod)) lod = 0;
    lod = std::clamp(lod, T(-100), T(levels));
    int face = 0;
    T u = coord[0][L], v = coord[1][L], wc = coord[2][L];
    if (t.faces == 6) face = CubeFace(coord[0][L], coord[1][L], coord[2][L], u, v);
    std::array<T, 4> r;
    if (lod <= 0 || s->mipFilter == Filter::None || levels == 1) {
      r = Filtered(t, *s, 0, face, u, v, wc, lod <= 0 ? s->magFilter : s->minFilter);
    } else if (s->mipFilter == Filter::Point) {
      int lv = std::min(levels - 1, int(std::floor(lod + T(0.5))));
      r = Filtered(t, *s, lv, face, u, v, wc, s->minFilter);
    } else {
      int l0 = std::min(levels - 1, int(std::floor(lod)));
      int l1 = std::min(levels - 1, l0 + 1);
      T f = std::min(T(1), lod - T(l0));
      auto a = Filtered(t, *s, l0, face, u, v, wc, s->minFilter);
      auto b = Filtered(t, *s, l1, face, u, v, wc, s->minFilter);
      for (int k = 0; k < 4; ++k) r[size_t(k)] = a[size_t(k)] * (1 - f) + b[size_t(k)] * f;
    }
    for (int c = 0; c < 4; ++c) out[size_t(c)][L] = r[size_t(c)];
  }
}

template void Machine::Sample<float>(const XInst&, const VecT<float>&, int, VecT<float>&, int, const VecT<float>*,
                                     const VecT<float>*);
template void Machine::Sample<double>(const XInst&, const VecT<double>&, int, VecT<double>&, int, const VecT<double>*,
                                      const VecT<double>*);

}  // namespace hlslc::vm
