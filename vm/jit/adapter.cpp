// The register layout, the call into a compiled shader, and the run-time helpers (adapter.h).
#include "vm/jit/adapter.h"

#include "vm/exec/normalize.h"
#include "vm/exec/run.h"

#include <cmath>
#include <algorithm>
#include <cstring>
#include <iterator>
#include <limits>

namespace hlslc::vm::jit {

namespace {

static_assert(std::size(kFileSizes) == kFiles);

// Texture reads go through the interpreter's sampling (vm/exec/texture.cpp), so filtering is the same code.
void Sample(Ctx* c, const float* coord, int32_t sampler, float* out, int32_t mode, const float* ddx, const float* ddy) {
  Vec in, dx, dy, r;
  std::memcpy(&in, coord, sizeof in);
  if (ddx) std::memcpy(&dx, ddx, sizeof dx);
  if (ddy) std::memcpy(&dy, ddy, sizeof dy);
  static_cast<Machine*>(c->machine)->Sample<float>(XInst{}, in, sampler, r, mode, ddx ? &dx : nullptr, ddy ? &dy : nullptr);
  std::memcpy(out, &r, sizeof r);
}

// libm as the interpreter calls it (std:: overloads for float: exp2f, log2f, powf, sinf, cosf), over n lanes.
void Exp2(const float* in, float* out, int32_t n) {
  for (int l = 0; l < n; ++l) out[l] = std::exp2(in[l]);
}
void Log2(const float* in, float* out, int32_t n) {
  for (int l = 0; l < n; ++l) out[l] = std::log2(in[l]);
}
void Sin(const float* in, float* out, int32_t n) {
  for (int l = 0; l < n; ++l) out[l] = std::sin(in[l]);
}
void Cos(const float* in, float* out, int32_t n) {
  for (int l = 0; l < n; ++l) out[l] = std::cos(in[l]);
}
void Pow(const float* a, const float* b, float* out, int32_t n) {
  for (int l = 0; l < n; ++l) out[l] = std::pow(a[l], b[l]);
}

// nrm where the plain formula fails (the sum of squares is zero, subnormal, infinite or NaN): the interpreter's
// function (vm/exec/normalize.h) over n lanes (x, y, z, w: 4 x n floats).
void Nrm(const float* in, float* out, int32_t n) {
  for (int l = 0; l < n; ++l)
    Normalize(in[l], in[n + l], in[2 * n + l], in[3 * n + l], out[l], out[n + l], out[2 * n + l], out[3 * n + l]);
}

const Helper kHelpers[] = {
    {"hlslc_jit_sample", reinterpret_cast<void*>(&Sample)}, {"hlslc_jit_exp2", reinterpret_cast<void*>(&Exp2)},
    {"hlslc_jit_log2", reinterpret_cast<void*>(&Log2)},     {"hlslc_jit_sin", reinterpret_cast<void*>(&Sin)},
    {"hlslc_jit_cos", reinterpret_cast<void*>(&Cos)},       {"hlslc_jit_pow", reinterpret_cast<void*>(&Pow)},
    {"hlslc_jit_nrm", reinterpret_cast<void*>(&Nrm)},
};

}  // namespace

std::span<const Helper> Helpers() { return kHelpers; }

bool LayoutOf(const Program& p, Layout& out) {
  out = Layout{};
  int64_t at = 0;
  for (int f = 0; f < kFiles; ++f) {
    out.base[size_t(f)] = at * out.regStride;
    out.size[size_t(f)] = kFileSizes[f];
    at += kFileSizes[f];
  }
  // The Machine's registers must be where the table says (one flat array of Vec, files in order).
  Machine probe(p);
  const float* origin = probe.Reg(File::Temp, 0)[0].data();
  for (int f = 0; f < kFiles; ++f) {
    if (!kFileSizes[f]) continue;
    for (int i : {0, kFileSizes[f] - 1}) {
      const Vec& r = probe.Reg(File(f), i);
      if (r[0].data() - origin != out.base[size_t(f)] + i * out.regStride || r[1].data() - r[0].data() != out.compStride)
        return false;
    }
  }
  return sizeof(Vec) == sizeof(float) * 4 * kLanes;
}

ExecStatus Invoke(ShaderFn fn, Machine& m, FragmentBatch* frag) {
  Ctx c{};
  c.frag = frag;
  c.regs = m.Reg(File::Temp, 0)[0].data();
  std::array<uint8_t, 2048> bools;  // b#: at most 2048 (vm::Load's limit)
  if (const Constants* k = m.constants_) {
    c.cf = k->f.empty() ? nullptr : k->f[0].data();
    c.nf = int64_t(k->f.size());
    c.ci = k->i.empty() ? nullptr : k->i[0].data();
    c.ni = int64_t(k->i.size());
    size_t nb = std::min(k->b.size(), bools.size());
    for (size_t i = 0; i < nb; ++i) bools[i] = k->b[i] ? 1 : 0;
    c.cb = bools.data();
    c.nb = int64_t(nb);
  }
  c.machine = &m;
  c.stepLimit = m.stepLimit;
  c.killed = m.killed;
  int32_t st = fn(&c);
  m.killed = c.killed;
  m.stats.instructions += c.steps;
  m.stats.laneInstructions += c.steps * kLanes;
  return ExecStatus(st);
}

}  // namespace hlslc::vm::jit
