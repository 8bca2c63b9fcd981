// Matrices (D3D row-vector convention) and built-in meshes. Front faces wind clockwise on screen (D3D9's
// default culling removes counter-clockwise triangles).
#include <cmath>

#include "compiler/scene/scene.h"

namespace hlslc::scene {

Mat4 Identity() {
  Mat4 m{};
  for (int i = 0; i < 4; ++i) m[size_t(i)][size_t(i)] = 1;
  return m;
}

Mat4 Multiply(const Mat4& a, const Mat4& b) {
  Mat4 r{};
  for (size_t i = 0; i < 4; ++i)
    for (size_t j = 0; j < 4; ++j)
      for (size_t k = 0; k < 4; ++k) r[i][j] += a[i][k] * b[k][j];
  return r;
}

Mat4 Transpose(const Mat4& m) {
  Mat4 r{};
  for (size_t i = 0; i < 4; ++i)
    for (size_t j = 0; j < 4; ++j) r[i][j] = m[j][i];
  return r;
}

std::optional<Mat4> Inverse(const Mat4& m) {
  // Gauss-Jordan with partial pivoting, in double.
  double a[4][8];
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 8; ++j) a[i][j] = j < 4 ? m[size_t(i)][size_t(j)] : (j - 4 == i ? 1 : 0);
  for (int c = 0; c < 4; ++c) {
    int p = c;
    for (int r = c + 1; r < 4; ++r)
      if (std::fabs(a[r][c]) > std::fabs(a[p][c])) p = r;
    if (std::fabs(a[p][c]) < 1e-12) return std::nullopt;
    for (int j = 0; j < 8; ++j) std::swap(a[c][j], a[p][j]);
    double d = a[c][c];
    for (int j = 0; j < 8; ++j) a[c][j] /= d;
    for (int r = 0; r < 4; ++r)
      if (r != c) {
        double f = a[r][c];
        for (int j = 0; j < 8; ++j) a[r][j] -= f * a[c][j];
      }
  }
  Mat4 r{};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) r[size_t(i)][size_t(j)] = float(a[i][j + 4]);
  return r;
}

namespace {
using V3 = std::array<float, 3>;
V3 Sub(V3 a, V3 b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
V3 Cross(V3 a, V3 b) { return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}; }
float Dot(V3 a, V3 b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
V3 Norm(V3 a) {
  float l = std::sqrt(Dot(a, a));
  return l > 0 ? V3{a[0] / l, a[1] / l, a[2] / l} : a;
}
}  // namespace

// D3DXMatrixLookAtRH
Mat4 LookAtRH(V3 eye, V3 at, V3 up) {
  V3 z = Norm(Sub(eye, at));
  V3 x = Norm(Cross(up, z));
  V3 y = Cross(z, x);
  return {{{x[0], y[0], z[0], 0}, {x[1], y[1], z[1], 0}, {x[2], y[2], z[2], 0}, {-Dot(x, eye), -Dot(y, eye), -Dot(z, eye), 1}}};
}

// D3DXMatrixPerspectiveFovRH: z in [0, 1]
Mat4 PerspectiveFovRH(float fovY, float aspect, float zn, float zf) {
  float ys = 1 / std::tan(fovY / 2), xs = ys / aspect;
  return {{{xs, 0, 0, 0}, {0, ys, 0, 0}, {0, 0, zf / (zn - zf), -1}, {0, 0, zn * zf / (zn - zf), 0}}};
}

namespace {
vm::Attribute Attr(isa::DclUsage u, int index) { return {u, index, {}}; }

struct Builder {
  vm::Attribute pos = Attr(isa::DclUsage::Position, 0), nrm = Attr(isa::DclUsage::Normal, 0),
                uv = Attr(isa::DclUsage::TexCoord, 0), tan = Attr(isa::DclUsage::Tangent, 0),
                col = Attr(isa::DclUsage::Color, 0);
  std::vector<uint32_t> idx;
  uint32_t Add(V3 p, V3 n, float u, float v, V3 t) {
    pos.data.push_back({p[0], p[1], p[2], 1});
    nrm.data.push_back({n[0], n[1], n[2], 0});
    uv.data.push_back({u, v, 0, 1});
    tan.data.push_back({t[0], t[1], t[2], 0});
    col.data.push_back({1, 1, 1, 1});
    return uint32_t(pos.data.size() - 1);
  }
  // Quad a-b-c-d given counter-clockwise seen from outside (right-handed); emitted clockwise for D3D.
  void Quad(uint32_t a, uint32_t b, uint32_t c, uint32_t d) {
    idx.insert(idx.end(), {a, c, b, a, d, c});
  }
  vm::Mesh Done() {
    vm::Mesh m;
    m.attributes = {pos, nrm, uv, tan, col};
    m.indices = idx;
    return m;
  }
};
constexpr float kPi = 3.14159265358979f;
}  // namespace

vm::Mesh MakeQuad() {
  Builder b;
  b.Add({-1, -1, 0}, {0, 0, 1}, 0, 1, {1, 0, 0});
  b.Add({1, -1, 0}, {0, 0, 1}, 1, 1, {1, 0, 0});
  b.Add({1, 1, 0}, {0, 0, 1}, 1, 0, {1, 0, 0});
  b.Add({-1, 1, 0}, {0, 0, 1}, 0, 0, {1, 0, 0});
  b.Quad(0, 1, 2, 3);
  return b.Done();
}

vm::Mesh MakeSphere(int slices, int stacks, float r) {
  Builder b;
  for (int j = 0; j <= stacks; ++j) {
    float v = float(j) / float(stacks), phi = v * kPi;
    for (int i = 0; i <= slices; ++i) {
      float u = float(i) / float(slices), th = u * 2 * kPi;
      V3 n{std::sin(phi) * std::sin(th), std::cos(phi), std::sin(phi) * std::cos(th)};
      b.Add({n[0] * r, n[1] * r, n[2] * r}, n, u, v, {std::cos(th), 0, -std::sin(th)});
    }
  }
  int row = slices + 1;
  for (int j = 0; j < stacks; ++j)
    for (int i = 0; i < slices; ++i) {
      uint32_t a = uint32_t(j * row + i), bb = a + 1, c = a + uint32_t(row) + 1, d = a + uint32_t(row);
      // seen from outside: d -> c -> bb -> a is counter-clockwise
      b.Quad(d, c, bb, a);
    }
  return b.Done();
}

vm::Mesh MakePlane(float size) {
  Builder b;
  float h = size / 2;
  b.Add({-h, 0, h}, {0, 1, 0}, 0, 1, {1, 0, 0});
  b.Add({h, 0, h}, {0, 1, 0}, 1, 1, {1, 0, 0});
  b.Add({h, 0, -h}, {0, 1, 0}, 1, 0, {1, 0, 0});
  b.Add({-h, 0, -h}, {0, 1, 0}, 0, 0, {1, 0, 0});
  b.Quad(0, 1, 2, 3);
  return b.Done();
}

vm::Mesh MakeCube(float size) {
  Builder b;
  float h = size / 2;
  const V3 normals[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (const V3& n : normals) {
    V3 t = std::fabs(n[1]) > 0.5f ? V3{1, 0, 0} : V3{0, 1, 0};
    V3 s = Cross(t, n);  // s, t, n right-handed
    uint32_t base = 0;
    for (int k = 0; k < 4; ++k) {
      float su = (k == 1 || k == 2) ? 1.f : -1.f, tv = k >= 2 ? 1.f : -1.f;
      V3 p{(n[0] + s[0] * su + t[0] * tv) * h, (n[1] + s[1] * su + t[1] * tv) * h, (n[2] + s[2] * su + t[2] * tv) * h};
      uint32_t id = b.Add(p, n, (su + 1) / 2, (1 - tv) / 2, s);
      if (k == 0) base = id;
    }
    b.Quad(base, base + 1, base + 2, base + 3);
  }
  return b.Done();
}

vm::Mesh MakeTorus(int slices, int rings, float R, float r) {
  Builder b;
  for (int j = 0; j <= rings; ++j) {
    float v = float(j) / float(rings), ph = v * 2 * kPi;
    for (int i = 0; i <= slices; ++i) {
      float u = float(i) / float(slices), th = u * 2 * kPi;
      V3 c{std::cos(th) * R, 0, -std::sin(th) * R};
      V3 n{std::cos(th) * std::cos(ph), std::sin(ph), -std::sin(th) * std::cos(ph)};
      b.Add({c[0] + n[0] * r, n[1] * r, c[2] + n[2] * r}, n, u, v, {-std::sin(th), 0, -std::cos(th)});
    }
  }
  int row = slices + 1;
  for (int j = 0; j < rings; ++j)
    for (int i = 0; i < slices; ++i) {
      uint32_t a = uint32_t(j * row + i);
      b.Quad(a, a + 1, a + uint32_t(row) + 1, a + uint32_t(row));
    }
  return b.Done();
}

}  // namespace hlslc::scene
