// The JIT (vm/jit) against the interpreter, instruction by instruction: each program runs on both engines over
// the same batch, the inputs and temporaries filled with special values (signed zeros, subnormals, FLT_MIN,
// FLT_MAX, infinities, NaN, values at 0.5 and 1), and every register of the batch, the texkill lanes, the status
// and the instruction count must be the same, bit for bit. A few results are also checked against values
// worked out by hand.
#include <catch2/catch.hpp>

#include <cfloat>
#include <cmath>
#include <cstring>
#include <limits>

#include "vm/isa/assemble.h"
#include "vm/jit/jit.h"

using namespace hlslc;

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
const float kNaN = std::numeric_limits<float>::quiet_NaN();
const float kSpecial[] = {0.f, -0.f, 1.f, -1.f, 0.5f, 2.f, 1e-40f, -1e-40f, FLT_MIN, FLT_MAX, -FLT_MAX, kInf, -kInf,
                          kNaN, 3.7f, -2.25f, 1e30f, 1e-30f, 0.999999f, 127.5f, -0.5f, 0.25f, 7.f, -3.f, 1e19f, 2.5f,
                          -1.5f, 0.1f, 100.f, -100.f, 4.f, 0.75f};
constexpr int kNumSpecial = int(sizeof kSpecial / sizeof kSpecial[0]);

vm::jit::Engine& Jit() {
  static std::unique_ptr<vm::jit::Engine> e = [] {
    std::string error;
    auto x = vm::jit::Engine::Create(error);
    INFO(error);
    REQUIRE(x);
    return x;
  }();
  return *e;
}

vm::Program Load(const std::string& text) {
  isa::AsmError ae;
  auto prog = isa::Assemble(text, ae);
  INFO(text << "\nassembler: " << ae.message << " at line " << ae.line);
  REQUIRE(prog);
  std::string err;
  auto p = vm::Load(isa::Encode(*prog), err);
  INFO("load: " << err);
  REQUIRE(p);
  return *p;
}

// The constants: c# from the program's defs over a pattern of special values, i#/b# from the defs.
vm::Constants ConstantsFor(const vm::Program& p, int seed) {
  vm::Constants k;
  k.f.resize(40);
  for (size_t i = 0; i < k.f.size(); ++i)
    for (int c = 0; c < 4; ++c) k.f[i][size_t(c)] = kSpecial[(i * 5 + size_t(c) + size_t(seed) * 3) % kNumSpecial];
  for (auto& [r, v] : p.defs) k.f[size_t(r)] = v;
  k.i.assign(16, {0, 0, 0, 0});
  for (auto& [r, v] : p.defis) k.i[size_t(r)] = v;
  k.b.assign(16, false);
  for (auto& [r, v] : p.defbs) k.b[size_t(r)] = v;
  return k;
}

vm::Texture Checker() {
  vm::Texture t;
  t.width = t.height = 8;
  for (int s = 8; s >= 1; s /= 2) {
    std::vector<float> m;
    for (int y = 0; y < s; ++y)
      for (int x = 0; x < s; ++x) {
        float v = ((x + y) & 1) ? 1.f : 0.1f * float(s);
        m.insert(m.end(), {v, float(x) / float(s), float(y) / float(s), 1.f});
      }
    t.mips.push_back(m);
  }
  return t;
}

uint32_t Bits(float f) {
  uint32_t u;
  std::memcpy(&u, &f, 4);
  return u;
}

// The same bits; NaN against NaN is the same whatever its sign and payload: where both operands of an addition or
// a multiplication are NaN, x86 returns the first operand's, and both gcc (the interpreter) and LLVM commute
// these operations freely, so neither engine's NaN payload is defined by its source (docs/vm.md "JIT").
bool SameFloat(float a, float b) { return Bits(a) == Bits(b) || (std::isnan(a) && std::isnan(b)); }

struct Outcome {
  vm::ExecStatus status;
  std::vector<float> regs;  // Temp .. Misc, flat
  vm::LaneMask killed;
  uint64_t instructions;
};

Outcome RunOn(const vm::Program& p, bool jit, int seed, uint64_t stepLimit = 1u << 22) {
  static vm::Texture tex = Checker();
  std::array<vm::SamplerState, 16> samplers{};
  for (auto& s : samplers) {
    s.texture = &tex;
    s.mipFilter = vm::Filter::Linear;
  }
  samplers[1].minFilter = samplers[1].magFilter = vm::Filter::Point;
  samplers[1].u = vm::Address::Mirror;
  samplers[1].v = vm::Address::Clamp;
  vm::Constants k = ConstantsFor(p, seed);
  vm::Machine m(p);
  m.SetConstants(&k);
  m.SetSamplers(&samplers);
  m.stepLimit = stepLimit;
  float* first = m.Reg(vm::File::Temp, 0)[0].data();
  float* last = m.Reg(vm::File::Misc, 1)[3].data() + vm::kLanes;
  for (float* x = first; x < last; ++x) *x = kSpecial[size_t((x - first) * 7 + seed) % kNumSpecial];
  // smooth inputs in v3 (texture coordinates that vary over the quad)
  for (int c = 0; c < 4; ++c)
    for (int l = 0; l < vm::kLanes; ++l) m.Reg(vm::File::Input, 3)[size_t(c)][size_t(l)] = 0.13f * float(l) + 0.31f * float(c) - 0.4f + 0.01f * float(seed);
  // loop counters and a0 that address inside the files
  for (int c = 0; c < 4; ++c)
    for (int l = 0; l < vm::kLanes; ++l) m.Reg(vm::File::Addr, 0)[size_t(c)][size_t(l)] = float((l + c + seed) % 5 - 1);
  vm::ExecStatus st;
  if (jit) {
    std::string why;
    auto runner = Jit().Prepare(p, vm::Numerics{}, why);
    INFO("JIT: " << why);
    REQUIRE(runner);
    st = runner->Run(m);
  } else {
    st = m.Run();
  }
  return {st, std::vector<float>(first, last), m.killed, m.stats.instructions};
}

void Same(const std::string& text, int seeds = 6, uint64_t stepLimit = 1u << 22) {
  vm::Program p = Load(text);
  for (int seed = 0; seed < seeds; ++seed) {
    Outcome a = RunOn(p, false, seed, stepLimit), b = RunOn(p, true, seed, stepLimit);
    INFO(text << "seed " << seed);
    CHECK(int(a.status) == int(b.status));
    // a run stopped by the step limit fails the draw: where each engine stopped is not compared
    if (a.status == vm::ExecStatus::StepLimit) continue;
    CHECK(a.killed == b.killed);
    CHECK(a.instructions == b.instructions);
    size_t bad = 0, at = 0;
    for (size_t i = 0; i < a.regs.size(); ++i)
      if (!SameFloat(a.regs[i], b.regs[i]) && !bad++) at = i;
    size_t reg = at / (4 * vm::kLanes), comp = at / vm::kLanes % 4, lane = at % vm::kLanes;
    INFO(bad << " floats differ; first: register " << reg << " (flat), component " << comp << ", lane " << lane << ": "
              << a.regs[at] << " (interpreter) vs " << b.regs[at] << " (JIT); bits " << std::hex << Bits(a.regs[at]) << " vs "
              << Bits(b.regs[at]) << std::dec);
    CHECK(bad == 0);
  }
}

std::string Ps(const std::string& body) {
  return "ps_3_0\ndcl_texcoord0 v0\ndcl_texcoord1 v1\ndcl_texcoord2 v2\ndcl_texcoord3 v3\ndcl_2d s0\ndcl_2d s1\n" + body +
         "mov oC0, r0\n";
}
std::string Vs(const std::string& body) {
  return "vs_3_0\ndcl_position v0\ndcl_texcoord0 v1\ndcl_texcoord1 v2\ndcl_position o0\n" + body + "mov o0, r0\n";
}

}  // namespace

TEST_CASE("arithmetic is bit-identical to the interpreter", "[jit]") {
  for (const char* op : {"add r0, v0, v1", "sub r0, v0, v1", "mul r0, v0, v1", "mad r0, v0, v1, v2", "min r0, v0, v1",
                         "max r0, v0, v1", "cmp r0, v0, v1, v2", "lrp r0, v0, v1, v2", "frc r0, v0", "abs r0, v0",
                         "dp3 r0, v0, v1", "dp4 r0, v0, v1", "dp2add r0, v0, v1, v2.x", "mov r0, -v0_abs",
                         "add r0, v0_abs, -v1", "mov_sat r0, v0", "mad_sat r0.xz, v0.yxwz, v1.w, -v2",
                         "crs r0.xyz, v0, v1", "nrm r0, v0", "nrm r0.xyz, v1", "mov r0, c3", "add r0, c0, r5"})
    Same(Ps(std::string(op) + "\n"));
}

TEST_CASE("scalar and transcendental instructions are bit-identical", "[jit]") {
  for (const char* op : {"rcp r0, v0.x", "rcp r0, v0.y", "rsq r0, v0.z", "rsq r0, v1.w", "exp r0, v0.x", "log r0, v0.y",
                         "log r0, v1.x", "pow r0, v0.x, v1.y", "pow r0, v2.z, v0.w", "sincos r0.xy, v0.x",
                         "sincos r0.x, v1.y", "rcp r0, c2.x", "exp r0, v3.y", "log r0, v3.z"})
    Same(Ps(std::string(op) + "\n"));
}

TEST_CASE("derivatives and texture reads are bit-identical", "[jit]") {
  for (const char* op : {"dsx r0, v0", "dsy r0, v1", "dsx r0, v3", "texld r0, v3, s0", "texld r0, v3, s1",
                         "texldp r0, v3, s0", "texldb r0, v3, s0", "texldl r0, v3, s0", "texldd r0, v3, s0, v0, v1",
                         "texld r0, v0, s0", "texldb r0, v1, s1", "mul r1, v3, c5.x\ntexld r0, r1, s0"})
    Same(Ps(std::string(op) + "\n"));
}

TEST_CASE("vertex shader instructions and relative addressing are bit-identical", "[jit]") {
  for (const char* op : {"slt r0, v0, v1", "sge r0, v1, v2", "sgn r0, v0, r1, r2", "lit r0, v0", "lit r0, v1",
                         "dst r0, v0, v1", "expp r0, v0.x", "logp r0, v1.y", "mova a0, v0\nmov r0, c10[a0.x]",
                         "mova a0.yw, v1\nadd r0, c20[a0.w], c1[a0.y]", "mov r0, c7[a0.z]", "m4x4 r0, v0, c0",
                         "m4x3 r0.xyz, v1, c4", "m3x4 r0, v2, c8", "m3x3 r0.xyz, v0, c12", "m3x2 r0.xy, v1, c16",
                         "m4x4 r0, v3, c2[a0.x]"})
    Same(Vs(std::string(op) + "\n"));
  // vs_1_1: mov to a0 rounds, expp's partial results, scalars of a non-replicated swizzle read w
  for (const char* body : {"mov a0.x, v0.x\nmov r0, c9[a0.x]\n", "expp r0, v1.x\n", "rcp r0, v0\n", "logp r0, v2.w\n"})
    Same(std::string("vs_1_1\ndcl_position v0\ndcl_texcoord0 v1\ndcl_texcoord1 v2\n") + body + "mov oPos, r0\n");
}

TEST_CASE("flow control, predication and texkill are bit-identical", "[jit]") {
  const char* programs[] = {
      "mov r0, v2\nif_lt v0.x, v1.x\nadd r0, v0, v1\nelse\nmul r0, v0, v1\nendif\n",
      "mov r0, c0\nif_gt v3.x, c1.x\nif_ne v3.y, v0.y\nadd r0, r0, v3\nendif\nelse\nsub r0, r0, v3\nendif\n",
      "defi i0, 5, 0, 1, 0\nmov r0, v3\nrep i0\nadd r0, r0, c1\nbreak_gt r0.x, c2.x\nmul r0, r0, v3\nendrep\n",
      "defi i0, 4, 1, 2, 0\nmov r0, c0\nloop aL, i0\nadd r0, r0, v0[aL]\nendloop\n",
      "defi i0, 3, 0, 1, 0\ndefi i1, 2, 0, 1, 0\nmov r0, v3\nrep i0\nrep i1\nadd r0, r0, v3\nif_gt r0.x, c4.x\nbreak\nendif\n"
      "endrep\nmul r0, r0, c5\nendrep\n",
      "setp_gt p0, v0, v1\nmov r0, v2\n(p0) mov r0, v0\n(!p0.y) add r0.xy, r0, v1\n",
      "setp_le p0.x, v3.x, c0.x\nmov r0, v1\nif p0.x\nmov r0, v3\nendif\n",
      "defb b0, true\nmov r0, v1\nif b0\nadd r0, r0, v3\nendif\n",
      "defb b1, false\nmov r0, v2\nif b1\nadd r0, r0, v3\nelse\nmul r0, r0, v3\nendif\n",
      "defi i0, 6, 0, 1, 0\nmov r0, v3\nrep i0\nsetp_gt p0.x, r0.x, c3.x\nbreakp p0.x\nadd r0, r0, v3\nendrep\n",
      "texkill r1\nmov r0, v1\n", "add r2, v3, c0\ntexkill r2.xy\nmov r0, r2\n",
      "mov r0, v3\nif_lt v3.x, c0.x\ntexkill r3\nendif\n",
      "defb b0, true\nmov r0, v3\ncall l0\ncallnz l1, b0\nmov r0, r1\nret\nlabel l0\nadd r1, r0, c1\nret\nlabel l1\n"
      "mul r1, r1, v3\nret\n",
      "defi i0, 3, 0, 1, 0\nmov r0, c2\nrep i0\ncall l2\nendrep\nret\nlabel l2\nadd r0, r0, v3\nret\n",
      "mov r0, v3\nif_gt v3.x, c0.x\ndsx r1, v3\nadd r0, r0, r1\nendif\n",
  };
  for (const char* body : programs) Same(Ps(body));
}

TEST_CASE("the step limit stops both engines alike", "[jit]") {
  Same(Ps("defi i0, 255, 0, 1, 0\nmov r0, v3\nrep i0\nrep i0\nadd r0, r0, c1\nendrep\nendrep\n"), 2, 5000);
  Same(Ps("defi i0, 40, 0, 1, 0\nmov r0, v3\nrep i0\nadd r0, r0, c1\nendrep\n"), 2, 81);
  Same(Ps("defi i0, 40, 0, 1, 0\nmov r0, v3\nrep i0\nadd r0, r0, c1\nendrep\n"), 2, 83);
}

TEST_CASE("JIT results match values worked out by hand", "[jit]") {
  // c0 = (0, 4, 2, 3), c1 = (1, 2, 3, 0.5): rcp 0 = FLT_MAX, rsq 4 = 0.5, 2 * 3 + 1 = 7, (0,4,2).(1,2,3) = 14
  vm::Program p = Load("ps_2_0\ndef c0, 0, 4, 2, 3\ndef c1, 1, 2, 3, 0.5\nrcp r0.x, c0.x\nrsq r0.y, c0.y\n"
                       "mad r0.z, c0.z, c0.w, c1.x\ndp3 r0.w, c0, c1\nmov oC0, r0\n");
  vm::Constants k;
  k.f = {{0, 4, 2, 3}, {1, 2, 3, 0.5f}};
  vm::Machine m(p);
  m.SetConstants(&k);
  std::string why;
  auto runner = Jit().Prepare(p, vm::Numerics{}, why);
  REQUIRE(runner);
  REQUIRE(runner->Run(m) == vm::ExecStatus::Ok);
  for (int l = 0; l < vm::kLanes; ++l) {
    CHECK(m.Reg(vm::File::ColorOut, 0)[0][size_t(l)] == FLT_MAX);
    CHECK(m.Reg(vm::File::ColorOut, 0)[1][size_t(l)] == 0.5f);
    CHECK(m.Reg(vm::File::ColorOut, 0)[2][size_t(l)] == 7.f);
    CHECK(m.Reg(vm::File::ColorOut, 0)[3][size_t(l)] == 14.f);
  }
  CHECK(m.stats.instructions == 5);
}

TEST_CASE("models other than fp32 and ps_1_x are left to the interpreter", "[jit]") {
  vm::Program ps = Load("ps_2_0\nmov oC0, c0\n");
  std::string why;
  CHECK(Jit().Prepare(ps, vm::Numerics{vm::Precision::Fp16}, why) == nullptr);
  CHECK(why.find("fp16") != std::string::npos);
  why.clear();
  CHECK(Jit().Prepare(ps, vm::Numerics{vm::Precision::Fp32, vm::MathMode::D3D9}, why) == nullptr);
  why.clear();
  CHECK(Jit().Prepare(Load("ps_1_1\nmov r0, v0\n"), vm::Numerics{}, why) == nullptr);
  CHECK(why.find("ps_1_x") != std::string::npos);
  // a vertex shader runs fp32 under fp16 (the model is the pixel shader's): the JIT takes it
  why.clear();
  CHECK(Jit().Prepare(Load("vs_2_0\ndcl_position v0\nmov oPos, v0\n"), vm::Numerics{vm::Precision::Fp16}, why) != nullptr);
}

// The fused fragment stage (vm/exec/engine.h FragmentLayout/FragmentBatch, vm/raster/tile.cpp's seam): a batch
// put together by hand (quads of three triangles, one chunk of one triangle, chunks of several, a partial batch,
// two quads on the same pixels, a 1/w plane that is zero, NaN and tied depths, helper and killed lanes) against
// the operations written out here: the planes' values `((c + a dx) + b dy) * (1 / q)`, the shader's
// effect, then quad by quad the depth test `z < old` and the writes.
namespace {

struct FragmentCase {
  static constexpr int kQuads = vm::kLanes / 4, kStride = 3 * (1 + 7);  // 1/w, t0.xyz, t1.xyzw
  int n = 0;
  alignas(64) int32_t slot[kQuads] = {};
  alignas(64) float planes[kQuads * kStride] = {};
  alignas(64) float dx[vm::kLanes] = {}, dy[vm::kLanes] = {};
  alignas(64) float z[kQuads * 4] = {};
  alignas(64) int32_t qi[kQuads] = {};
  uint64_t live = 0;
  alignas(64) float depth[64 * 64] = {};
  alignas(64) float color[64 * 64 * 4] = {};
};

std::unique_ptr<FragmentCase> MakeFragmentCase() {
  auto f = std::make_unique<FragmentCase>();
  f->n = 11;
  const int slots[11] = {0, 0, 0, 0, 1, 1, 2, 2, 2, 2, 2};  // quads 0-3 one triangle; 4-7 two; 8-10 partial
  const int qis[11] = {0, 1, 2, 3, 40, 41, 41, 42, 7, 8, 9};  // quads 5 and 6 on the same pixels
  for (int q = 0; q < f->n; ++q) {
    f->slot[q] = slots[q];
    f->qi[q] = qis[q];
  }
  for (int s = 0; s < 3; ++s)
    for (int k = 0; k < FragmentCase::kStride; ++k)
      f->planes[s * FragmentCase::kStride + k] = kSpecial[size_t(s * 11 + k * 3) % 6 + 2] * (0.25f + 0.125f * float(k % 5));
  // slot 1: 1/w is 0 everywhere (the 1e-30 guard); slot 2's t1.y plane has a NaN, its t1.x plane is negative
  // (texkill) on part of the quads
  for (int k = 0; k < 3; ++k) f->planes[FragmentCase::kStride + k] = 0.f;
  f->planes[2 * FragmentCase::kStride + 3 * 6 + 1] = kNaN;
  f->planes[2 * FragmentCase::kStride + 3 * 5] = -0.5f;
  f->planes[2 * FragmentCase::kStride + 3 * 5 + 1] = 0.75f;
  for (int l = 0; l < vm::kLanes; ++l) {
    f->dx[l] = float((l / 4) % 3 * 2 + (l & 1));
    f->dy[l] = float((l / 4) / 3 * 2 + ((l >> 1) & 1));
  }
  for (int i = 0; i < 64 * 64; ++i) f->depth[i] = 0.5f;
  for (int i = 0; i < 64 * 64 * 4; ++i) f->color[i] = -7.f;
  const float zs[] = {0.25f, 0.5f, 0.75f, kNaN, 0.1f, 0.4999f, -0.f, 0.3f};
  for (int i = 0; i < FragmentCase::kQuads * 4; ++i) f->z[i] = zs[size_t(i * 3) % 8];
  f->live = ((uint64_t(1) << 44) - 1) & ~uint64_t(0xF000A5);  // 11 quads; quad 5 and a few pixels are helpers
  return f;
}

vm::FragmentBatch BatchOf(FragmentCase& f) {
  vm::FragmentBatch b{};
  b.n = f.n;
  b.slot = f.slot;
  b.planes = f.planes;
  b.dx = f.dx;
  b.dy = f.dy;
  b.z = f.z;
  b.qi = f.qi;
  b.live = f.live;
  b.depth = f.depth;
  b.color = f.color;
  return b;
}

// The interpolated components of each lane (0 past the batch's quads).
std::array<std::array<float, 7>, vm::kLanes> Interpolated(const FragmentCase& f) {
  std::array<std::array<float, 7>, vm::kLanes> v{};
  for (int l = 0; l < 4 * f.n; ++l) {
    const float* P = f.planes + f.slot[l / 4] * FragmentCase::kStride;
    auto at = [&](int k) { return (P[3 * k] + P[3 * k + 1] * f.dx[l]) + P[3 * k + 2] * f.dy[l]; };
    float iw = at(0);
    if (iw == 0) iw = 1e-30f;
    const float r = 1 / iw;
    for (int k = 0; k < 7; ++k) v[size_t(l)][size_t(k)] = at(k + 1) * r;
  }
  return v;
}

// The same batch worked out here; `effect` maps a lane's interpolated (t0, t1) to its colour, or false (killed).
template <class Effect> uint64_t Reference(FragmentCase& f, const Effect& effect) {
  uint64_t pixels = 0;
  const auto v = Interpolated(f);
  for (int q = 0; q < f.n; ++q) {
    for (int p = 0; p < 4; ++p) {
      const int l = 4 * q + p;
      const float* in = v[size_t(l)].data();
      std::array<float, 4> c{};
      const bool kept = effect(in, c);
      if (!((f.live >> l) & 1) || !kept) continue;
      float& d = f.depth[f.qi[q] * 4 + p];
      if (!(f.z[l] < d)) continue;
      d = f.z[l];
      for (int k = 0; k < 4; ++k) f.color[f.qi[q] * 16 + k * 4 + p] = c[size_t(k)];
      ++pixels;
    }
  }
  return pixels;
}

template <class Effect> void FusedAgainstReference(const std::string& text, const std::vector<vm::FragmentLayout::Comp>& comps,
                                                   const Effect& effect) {
  vm::Program p = Load(text);
  vm::Constants k = ConstantsFor(p, 0);
  vm::Machine m(p);
  m.SetConstants(&k);
  std::string why;
  auto runner = Jit().Prepare(p, vm::Numerics{}, why);
  INFO("JIT: " << why);
  REQUIRE(runner);
  vm::FragmentLayout layout;
  layout.comps = comps;
  layout.planeStride = FragmentCase::kStride;
  REQUIRE(runner->PrepareFragments(layout));
  auto got = MakeFragmentCase(), want = MakeFragmentCase();
  vm::FragmentBatch b = BatchOf(*got);
  REQUIRE(runner->RunFragments(m, b) == vm::ExecStatus::Ok);
  const uint64_t pixels = Reference(*want, effect);
  CHECK(pixels > 10);
  CHECK(b.pixels == pixels);
  size_t bad = 0;
  for (int i = 0; i < 64 * 64; ++i) bad += Bits(got->depth[i]) != Bits(want->depth[i]);
  for (int i = 0; i < 64 * 64 * 4; ++i) bad += !SameFloat(got->color[i], want->color[i]);
  CHECK(bad == 0);
  // the interpreter over the same inputs: the same step count, and the colours of the written pixels
  vm::Machine mi(p);
  mi.SetConstants(&k);
  const auto v = Interpolated(*want);
  for (size_t c = 0; c < comps.size(); ++c)
    for (int l = 0; l < vm::kLanes; ++l) mi.Reg(comps[c].file, comps[c].index)[size_t(comps[c].comp)][size_t(l)] = v[size_t(l)][c];
  REQUIRE(mi.Run() == vm::ExecStatus::Ok);
  CHECK(m.stats.instructions == mi.stats.instructions);
  for (int q = 0; q < want->n; ++q)
    for (int px = 0; px < 4; ++px) {
      const int l = 4 * q + px;
      if (!((want->live >> l) & 1) || ((mi.killed >> l) & 1)) continue;
      std::array<float, 4> c{};
      effect(v[size_t(l)].data(), c);
      for (int ch = 0; ch < 4; ++ch) CHECK(SameFloat(mi.Reg(vm::File::ColorOut, 0)[size_t(ch)][size_t(l)], c[size_t(ch)]));
    }
  // a layout whose stride does not fit its components gets no fused function
  layout.planeStride += 3;
  CHECK_FALSE(runner->PrepareFragments(layout));
}

}  // namespace

TEST_CASE("the fused fragment stage interpolates, shades, tests depth and writes as worked out", "[jit]") {
  using C = vm::FragmentLayout::Comp;
  const std::vector<C> ps2 = {{vm::File::Texture, 0, 0}, {vm::File::Texture, 0, 1}, {vm::File::Texture, 0, 2},
                              {vm::File::Texture, 1, 0}, {vm::File::Texture, 1, 1}, {vm::File::Texture, 1, 2},
                              {vm::File::Texture, 1, 3}};
  // straight-line (chunks of the host's vector width): oC0 = (t0.xyz, t1.x + t1.w), texkill t1
  FusedAgainstReference("ps_2_0\ndcl t0.xyz\ndcl t1\ntexkill t1\nmov r0, t0\nadd r0.w, t1.x, t1.w\nmov oC0, r0\n", ps2,
                        [](const float* in, std::array<float, 4>& c) {
                          c = {in[0], in[1], in[2], in[3] + in[6]};
                          return !(in[3] < 0 || in[4] < 0 || in[5] < 0 || in[6] < 0);
                        });
  // flow control (the whole batch at once): oC0 = t0.x < 0.5 ? (t0.xyz, t1.w) : t1
  std::vector<C> ps3 = ps2;
  for (C& c : ps3) c.file = vm::File::Input;
  FusedAgainstReference("ps_3_0\ndef c0, 0.5, 0, 0, 0\ndcl_texcoord0 v0.xyz\ndcl_texcoord1 v1\nmov r0, v1\n"
                        "if_lt v0.x, c0.x\nmov r0.xyz, v0\nendif\nmov oC0, r0\n",
                        ps3, [](const float* in, std::array<float, 4>& c) {
                          c = {in[3], in[4], in[5], in[6]};
                          if (in[0] < 0.5f) c = {in[0], in[1], in[2], in[6]};
                          return true;
                        });
}
