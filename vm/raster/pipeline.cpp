#include "vm/raster/pipeline.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace hlslc::vm {

void Target::Resize(int w, int h, std::array<float, 4> clear) {
  width = w;
  height = h;
  rgba.assign(size_t(w) * size_t(h) * 4, 0);
  for (size_t i = 0; i < size_t(w) * size_t(h); ++i)
    for (int c = 0; c < 4; ++c) rgba[i * 4 + size_t(c)] = clear[size_t(c)];
  depth.assign(size_t(w) * size_t(h), 1.0f);
}

namespace {

// A varying: where the vertex shader writes it and where the pixel shader reads it.
struct Varying {
  File vsFile;
  int vsIndex;
  File psFile;
  int psIndex;
};

struct ClipVertex {
  std::array<float, 4> pos;
  std::vector<std::array<float, 4>> v;
};

bool LinkVaryings(const Program& vs, const Program& ps, std::vector<Varying>& out, std::string& error) {
  auto vsOutput = [&](isa::DclUsage usage, int index, File& f, int& reg) {
    if (vs.version.major >= 3) {
      for (const auto& d : vs.decls)
        if (d.file == File::Output && d.usage == usage && d.usageIndex == index) {
          f = File::Output;
          reg = d.index;
          return true;
        }
      return false;
    }
    if (usage == isa::DclUsage::TexCoord && index < 8) {
      f = File::Output;
      reg = index;
      return true;
    }
    if (usage == isa::DclUsage::Color && index < 2) {
      f = File::AttrOut;
      reg = index;
      return true;
    }
    return false;
  };
  for (const auto& d : ps.decls) {
    // Varyings are v# and t#; samplers are bound, vPos and vFace come from the rasteriser, and a dcl of any
    // other file is not an input.
    if (d.file != File::Input && d.file != File::Texture) continue;
    isa::DclUsage usage = d.usage;
    int index = d.usageIndex;
    if (ps.version.major < 3) {
      usage = d.file == File::Texture ? isa::DclUsage::TexCoord : isa::DclUsage::Color;
      index = d.index;
    }
    Varying v{};
    v.psFile = d.file;
    v.psIndex = d.index;
    if (!vsOutput(usage, index, v.vsFile, v.vsIndex)) {
      error = fmt::format("the pixel shader reads {}{} but the vertex shader does not write it", isa::UsageName(usage), index);
      return false;
    }
    out.push_back(v);
  }
  return true;
}

int PositionRegister(const Program& vs, File& f) {
  if (vs.version.major >= 3) {
    for (const auto& d : vs.decls)
      if (d.file == File::Output && d.usage == isa::DclUsage::Position && d.usageIndex == 0) {
        f = File::Output;
        return d.index;
      }
    return -1;
  }
  f = File::RastOut;
  return 0;
}

// Sutherland-Hodgman against the D3D near plane z >= 0 (z in clip space).
std::vector<ClipVertex> ClipNear(const std::vector<ClipVertex>& poly) {
  std::vector<ClipVertex> out;
  for (size_t i = 0; i < poly.size(); ++i) {
    const ClipVertex& a = poly[i];
    const ClipVertex& b = poly[(i + 1) % poly.size()];
    float da = a.pos[2], db = b.pos[2];
    if (da >= 0) out.push_back(a);
    if ((da >= 0) != (db >= 0)) {
      float t = da / (da - db);
      ClipVertex c;
      for (int k = 0; k < 4; ++k) c.pos[size_t(k)] = a.pos[size_t(k)] + t * (b.pos[size_t(k)] - a.pos[size_t(k)]);
      c.v.resize(a.v.size());
      for (size_t j = 0; j < a.v.size(); ++j)
        for (int k = 0; k < 4; ++k) c.v[j][size_t(k)] = a.v[j][size_t(k)] + t * (b.v[j][size_t(k)] - a.v[j][size_t(k)]);
      out.push_back(c);
    }
  }
  return out;
}

struct ScreenVertex {
  float x, y, z, invW;
  std::vector<std::array<float, 4>> v;  // divided by w
};

}  // namespace

bool Draw(const Mesh& mesh, ShaderBinding& vsb, ShaderBinding& psb, Cull cull, Target& target, DrawStats& stats,
          std::string& error, const DrawOptions& options) {
  const Numerics& numerics = options.numerics;
  const Program& vs = *vsb.program;
  const Program& ps = *psb.program;
  std::vector<Varying> varyings;
  if (!LinkVaryings(vs, ps, varyings, error)) return false;
  File posFile;
  int posReg = PositionRegister(vs, posFile);
  if (posReg < 0) {
    error = "the vertex shader does not write a position";
    return false;
  }
  // Vertex inputs by usage.
  std::vector<std::pair<int, const Attribute*>> inputs;
  for (const auto& d : vs.decls) {
    if (d.file != File::Input) continue;
    const Attribute* a = nullptr;
    for (const Attribute& at : mesh.attributes)
      if (at.usage == d.usage && at.index == d.usageIndex) a = &at;
    if (!a) {
      error = fmt::format("the vertex shader reads {}{} but the mesh has no such attribute", isa::UsageName(d.usage), d.usageIndex);
      return false;
    }
    inputs.push_back({d.index, a});
  }
  // Constants: the program's defs override the application's (as D3D9 does).
  auto withDefs = [](const Program& p, Constants c) {
    for (auto& [r, v] : p.defs) {
      if (c.f.size() <= size_t(r)) c.f.resize(size_t(r) + 1);
      c.f[size_t(r)] = v;
    }
    for (auto& [r, v] : p.defis) {
      if (c.i.size() <= size_t(r)) c.i.resize(size_t(r) + 1);
      c.i[size_t(r)] = v;
    }
    for (auto& [r, v] : p.defbs) {
      if (c.b.size() <= size_t(r)) c.b.resize(size_t(r) + 1);
      c.b[size_t(r)] = v;
    }
    return c;
  };
  Constants vsc = withDefs(vs, vsb.constants), psc = withDefs(ps, psb.constants);

  // ---- vertex shading, kLanes vertices at a time ----
  size_t n = mesh.VertexCount();
  std::vector<ClipVertex> verts(n);
  Machine vm(vs, numerics);
  stats.vsPrecision = vm.EffectivePrecision();
  vm.SetConstants(&vsc);
  vm.SetSamplers(&vsb.samplers);
  std::unique_ptr<BatchRunner> vsRunner = vsb.engine ? vsb.engine->Prepare(vs, numerics) : nullptr;
  vm.runner = vsRunner.get();
  for (size_t base = 0; base < n; base += kLanes) {
    vm.Reset();
    for (auto& [reg, attr] : inputs) {
      Vec& r = vm.Reg(File::Input, reg);
      for (int l = 0; l < kLanes; ++l) {
        size_t i = std::min(base + size_t(l), n - 1);
        for (int c = 0; c < 4; ++c) r[size_t(c)][size_t(l)] = attr->data[i][size_t(c)];
      }
    }
    ExecStatus st = vm.Run();
    if (st != ExecStatus::Ok) {
      error = st == ExecStatus::StepLimit
                  ? fmt::format("vertex shader exceeded the step limit ({} instructions per vertex)", vm.stepLimit)
                  : "vertex shader execution failed";
      return false;
    }
    for (int l = 0; l < kLanes && base + size_t(l) < n; ++l) {
      ClipVertex& cv = verts[base + size_t(l)];
      for (int c = 0; c < 4; ++c) cv.pos[size_t(c)] = vm.Reg(posFile, posReg)[size_t(c)][size_t(l)];
      cv.v.resize(varyings.size());
      for (size_t k = 0; k < varyings.size(); ++k)
        for (int c = 0; c < 4; ++c) {
          float x = vm.Reg(varyings[k].vsFile, varyings[k].vsIndex)[size_t(c)][size_t(l)];
          if (varyings[k].vsFile == File::AttrOut) x = std::clamp(x, 0.f, 1.f);  // colours are saturated
          cv.v[k][size_t(c)] = x;
        }
    }
  }
  stats.vertices += n;
  stats.instructions += vm.stats.instructions;

  // ---- primitives ----
  // Multiple render targets, where cheap: oC1..oC3 go to extra buffers the size of the target.
  std::array<bool, 4> writesColor{true, false, false, false};
  for (const XInst& x : ps.code)
    if (x.dst.file == File::ColorOut && x.dst.index < 4) writesColor[x.dst.index] = true;
  for (int rt = 1; rt <= 3; ++rt)
    if (writesColor[size_t(rt)] && target.extra[size_t(rt - 1)].empty())
      target.extra[size_t(rt - 1)].assign(target.rgba.size(), 0.f);
  Machine pvm(ps, numerics);
  stats.psPrecision = pvm.EffectivePrecision();
  for (const XInst& x : ps.code) {
    bool tex = x.op == isa::Opcode::Tex || x.op == isa::Opcode::Texldl || x.op == isa::Opcode::Texldd;
    // implicit LOD: tex/texldp/texldb (SM2+); ps_1_x texture reads take no LOD from the quad
    if (x.op == isa::Opcode::Dsx || x.op == isa::Opcode::Dsy || (tex && x.op == isa::Opcode::Tex && ps.version.major >= 2))
      stats.derivatives = true;
    if (tex) {
      int s = ps.version.major == 1 ? x.dst.index : x.src[1].index;
      if (s >= 0 && s < 16 && psb.samplers[size_t(s)].texture) stats.filtered = true;
    }
  }
  pvm.SetConstants(&psc);
  pvm.SetSamplers(&psb.samplers);
  std::unique_ptr<BatchRunner> psRunner = psb.engine ? psb.engine->Prepare(ps, numerics) : nullptr;
  pvm.runner = psRunner.get();
  const int W = target.width, H = target.height;
  struct PendingQuad {
    int x, y;
    uint32_t cover;  // 4 bits
    std::array<float, 4> z;
    std::array<std::array<float, 3>, 4> bary;  // perspective-correct weights per pixel
  };
  std::vector<PendingQuad> batch;
  const ScreenVertex* tri[3];
  float face = 1;  // vFace: positive for front faces (clockwise on screen), negative for back faces
  auto flush = [&]() -> bool {
    if (batch.empty()) return true;
    pvm.Reset();
    LaneMask live = 0;
    for (size_t q = 0; q < batch.size(); ++q) {
      const PendingQuad& pq = batch[q];
      for (int p = 0; p < 4; ++p) {
        int lane = int(q) * 4 + p;
        if (pq.cover & (1u << p)) live |= LaneMask(1) << lane;
        for (size_t k = 0; k < varyings.size(); ++k) {
          Vec& r = pvm.Reg(varyings[k].psFile, varyings[k].psIndex);
          for (int c = 0; c < 4; ++c) {
            float v = 0;
            for (int t = 0; t < 3; ++t) v += pq.bary[size_t(p)][size_t(t)] * tri[t]->v[k][size_t(c)];
            r[size_t(c)][size_t(lane)] = v;
          }
        }
      }
    }
    // vPos (misc 0): the pixel's integer coordinates (D3D9 samples pixel centres at integers); vFace (misc 1)
    for (size_t q = 0; q < batch.size(); ++q)
      for (int p = 0; p < 4; ++p) {
        size_t lane = q * 4 + size_t(p);
        Vec& vpos = pvm.Reg(File::Misc, 0);
        vpos[0][lane] = float(batch[q].x + (p & 1));
        vpos[1][lane] = float(batch[q].y + (p >> 1));
        vpos[2][lane] = vpos[3][lane] = 0;
        for (int c = 0; c < 4; ++c) pvm.Reg(File::Misc, 1)[size_t(c)][lane] = face;
      }
    pvm.liveMask = live;
    ExecStatus st = pvm.Run();
    if (st != ExecStatus::Ok) {
      error = st == ExecStatus::StepLimit
                  ? fmt::format("pixel shader exceeded the step limit ({} instructions per pixel)", pvm.stepLimit)
                  : "pixel shader execution failed";
      return false;
    }
    for (size_t q = 0; q < batch.size(); ++q) {
      const PendingQuad& pq = batch[q];
      for (int p = 0; p < 4; ++p) {
        int lane = int(q) * 4 + p;
        if (!(live & (LaneMask(1) << lane)) || (pvm.killed & (LaneMask(1) << lane))) continue;
        int x = pq.x + (p & 1), y = pq.y + (p >> 1);
        size_t at = size_t(y) * size_t(W) + size_t(x);
        float z = pq.z[size_t(p)];
        if (!(z < target.depth[at])) continue;
        target.depth[at] = z;
        // ps_1_x: the colour is r0
        File colorFile = ps.version.major == 1 ? File::Temp : File::ColorOut;
        for (int c = 0; c < 4; ++c) target.rgba[at * 4 + size_t(c)] = pvm.Reg(colorFile, 0)[size_t(c)][size_t(lane)];
        for (int rt = 1; rt <= 3; ++rt) {
          std::vector<float>& buf = target.extra[size_t(rt - 1)];
          if (!writesColor[size_t(rt)]) continue;
          for (int c = 0; c < 4; ++c) buf[at * 4 + size_t(c)] = pvm.Reg(File::ColorOut, rt)[size_t(c)][size_t(lane)];
        }
        ++stats.pixels;
      }
    }
    stats.depthTested = stats.depthTested || live != 0;  // every live pixel goes through the z test
    stats.quads += batch.size();
    batch.clear();
    return true;
  };

  const bool strip = mesh.topology == Topology::TriangleStrip;
  for (size_t t = 0; t + 2 < mesh.indices.size(); t += strip ? 1 : 3) {
    ++stats.triangles;
    std::vector<ClipVertex> poly;
    for (int k = 0; k < 3; ++k) {
      // strips: triangle t is (t, t+1, t+2), odd ones as (t+1, t, t+2) to keep one winding
      size_t at = t + size_t(k);
      if (strip && (t & 1) && k < 2) at = t + size_t(1 - k);
      uint32_t i = mesh.indices[at];
      if (i >= n) {
        error = fmt::format("index {} out of range ({} vertices)", i, n);
        return false;
      }
      poly.push_back(verts[i]);
    }
    bool needsClip = false;
    for (const ClipVertex& v : poly) needsClip = needsClip || v.pos[2] < 0 || v.pos[3] <= 0;
    if (needsClip) {
      poly = ClipNear(poly);
      ++stats.clipped;
    }
    if (poly.size() < 3) continue;
    std::vector<ScreenVertex> sv;
    for (const ClipVertex& v : poly) {
      float w = v.pos[3];
      if (!(w > 1e-20f)) w = 1e-20f;  // near-plane clipping keeps w > 0; guard against w -> 0
      ScreenVertex s;
      s.invW = 1 / w;
      s.x = (v.pos[0] * s.invW + 1) * 0.5f * float(W);
      s.y = (1 - v.pos[1] * s.invW) * 0.5f * float(H);
      s.z = v.pos[2] * s.invW;
      s.v = v.v;
      for (auto& a : s.v)
        for (float& c : a) c *= s.invW;
      sv.push_back(std::move(s));
    }
    for (size_t k = 1; k + 1 < sv.size(); ++k) {
      const ScreenVertex* a = &sv[0];
      const ScreenVertex* b = &sv[k];
      const ScreenVertex* c = &sv[k + 1];
      double area = double(b->x - a->x) * (c->y - a->y) - double(c->x - a->x) * (b->y - a->y);
      if (area == 0 || !std::isfinite(area)) continue;
      // Screen y points down: clockwise on screen has positive area. D3DCULL_CCW culls counter-clockwise.
      if ((cull == Cull::CCW && area < 0) || (cull == Cull::CW && area > 0)) {
        ++stats.culled;
        continue;
      }
      face = area > 0 ? 1.f : -1.f;
      if (area < 0) std::swap(b, c), area = -area;
      tri[0] = a;
      tri[1] = b;
      tri[2] = c;
      auto edge = [](const ScreenVertex* p, const ScreenVertex* q, double x, double y) {
        return double(q->x - p->x) * (y - p->y) - double(q->y - p->y) * (x - p->x);
      };
      // Top-left rule: a pixel centre exactly on an edge belongs to the triangle when the edge is a top edge
      // (horizontal, walked rightwards in this clockwise order) or a left edge (walked upwards; y points down).
      auto topLeft = [](const ScreenVertex* p, const ScreenVertex* q) {
        double dx = q->x - p->x, dy = q->y - p->y;
        return (dy == 0 && dx > 0) || dy < 0;
      };
      const ScreenVertex* e0[2] = {b, c};
      const ScreenVertex* e1[2] = {c, a};
      const ScreenVertex* e2[2] = {a, b};
      bool tl0 = topLeft(e0[0], e0[1]), tl1 = topLeft(e1[0], e1[1]), tl2 = topLeft(e2[0], e2[1]);
      // Bounds clamped to the viewport before the conversion to int: huge screen coordinates are finite floats
      // far outside the int range.
      auto clampTo = [](float v, int size) { return std::clamp(v, -2.f, float(size) + 2.f); };
      float minx = clampTo(std::min({a->x, b->x, c->x}), W), maxx = clampTo(std::max({a->x, b->x, c->x}), W);
      float miny = clampTo(std::min({a->y, b->y, c->y}), H), maxy = clampTo(std::max({a->y, b->y, c->y}), H);
      int x0 = std::max(0, int(std::floor(minx))) & ~1, x1 = std::min(W - 1, int(std::ceil(maxx)));
      int y0 = std::max(0, int(std::floor(miny))) & ~1, y1 = std::min(H - 1, int(std::ceil(maxy)));
      for (int qy = y0; qy <= y1; qy += 2)
        for (int qx = x0; qx <= x1; qx += 2) {
          PendingQuad pq{qx, qy, 0, {}, {}};
          for (int p = 0; p < 4; ++p) {
            int x = qx + (p & 1), y = qy + (p >> 1);
            double px = x, py = y;  // D3D9: pixel centres at integer coordinates
            double w0 = edge(e0[0], e0[1], px, py), w1 = edge(e1[0], e1[1], px, py), w2 = edge(e2[0], e2[1], px, py);
            bool in = (w0 > 0 || (w0 == 0 && tl0)) && (w1 > 0 || (w1 == 0 && tl1)) && (w2 > 0 || (w2 == 0 && tl2));
            if (in && x < W && y < H) pq.cover |= 1u << p;
            double l0 = w0 / area, l1 = w1 / area, l2 = w2 / area;
            double iw = l0 * a->invW + l1 * b->invW + l2 * c->invW;
            if (iw == 0) iw = 1e-30;
            pq.bary[size_t(p)] = {float(l0 / iw), float(l1 / iw), float(l2 / iw)};
            pq.z[size_t(p)] = float(l0 * a->z + l1 * b->z + l2 * c->z);
          }
          if (!pq.cover) continue;
          batch.push_back(pq);
          if (batch.size() == kLanes / 4 && !flush()) return false;
        }
      if (!flush()) return false;
    }
  }
  stats.instructions += pvm.stats.instructions;
  return true;
}

}  // namespace hlslc::vm
