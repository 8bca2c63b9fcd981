// The precision models and numeric rules (docs/vm.md "Precision models and numeric rules"): the rounding
// functions against exact bit patterns (worked out by hand and with exact rational arithmetic, not by the code
// under test), small programs under each model, the math-mode d3d9 bounds, and the rules' edge cases.
#include <catch2/catch.hpp>

#include <cfloat>
#include <cmath>
#include <cstring>
#include <limits>

#include "vm/exec/machine.h"
#include "vm/isa/assemble.h"

using namespace hlslc;

namespace {

uint32_t Bits(float f) {
  uint32_t b;
  std::memcpy(&b, &f, sizeof b);
  return b;
}
float FromBits(uint32_t b) {
  float f;
  std::memcpy(&f, &b, sizeof f);
  return f;
}
const float kInf = std::numeric_limits<float>::infinity();

vm::Program Assemble(const std::string& text) {
  isa::AsmError ae;
  auto prog = isa::Assemble(text, ae);
  INFO(ae.message << " at line " << ae.line << " in:\n" << text);
  REQUIRE(prog);
  std::string err;
  auto p = vm::Load(isa::Encode(*prog), err);
  INFO("load: " << err);
  REQUIRE(p);
  return std::move(*p);
}

// Runs `text` under `n` with c0.. = `c` and, optionally, input register v0/t0 = `in`; returns lane 0 of the first
// output (oC0, or o0/oT0 for vertex shaders). `d` receives the double register under the double engine.
std::array<float, 4> Run(const std::string& text, std::vector<std::array<float, 4>> c, vm::Numerics n,
                         std::array<float, 4> in = {0, 0, 0, 0}, vm::File inFile = vm::File::Input,
                         std::array<double, 4>* d = nullptr) {
  vm::Program p = Assemble(text);
  vm::Constants k;
  k.f = c;
  for (auto& [r, v] : p.defs) {
    if (k.f.size() <= size_t(r)) k.f.resize(size_t(r) + 1);
    k.f[size_t(r)] = v;
  }
  vm::Machine m(p, n);
  m.SetConstants(&k);
  for (int comp = 0; comp < 4; ++comp) m.Reg(inFile, 0)[size_t(comp)].fill(in[size_t(comp)]);
  REQUIRE(m.Run() == vm::ExecStatus::Ok);
  vm::File out = p.version.IsPixel() ? (p.version.major == 1 ? vm::File::Temp : vm::File::ColorOut) : vm::File::Output;
  std::array<float, 4> r;
  for (int comp = 0; comp < 4; ++comp) r[size_t(comp)] = m.Reg(out, 0)[size_t(comp)][0];
  if (d)
    for (int comp = 0; comp < 4; ++comp) (*d)[size_t(comp)] = m.RegD(out, 0)[size_t(comp)][0];
  return r;
}

vm::Numerics Model(vm::Precision p, vm::MathMode m = vm::MathMode::Exact) { return {p, m, vm::ZeroTimesInf::Nan}; }

}  // namespace

TEST_CASE("s16e7: round to nearest even, saturate, flush", "[precision]") {
  auto r24 = [](float x) { return float(vm::RoundFp24(double(x))); };
  // 1/3 = 0x3EAAAAAB: the 7 dropped bits 0101011 are below half: down to 0x3EAAAA80
  CHECK(Bits(r24(FromBits(0x3EAAAAAB))) == 0x3EAAAA80u);
  // 0.1 = 0x3DCCCCCD: dropped 1001101 is above half: up to 0x3DCCCD00
  CHECK(Bits(r24(0.1f)) == 0x3DCCCD00u);
  // ties: 1 + 2^-17 is halfway between 1 and 1 + 2^-16: to the even 1; 1 + 3*2^-17 goes up to 1 + 2^-15
  CHECK(Bits(r24(FromBits(0x3F800040))) == 0x3F800000u);
  CHECK(Bits(r24(FromBits(0x3F8000C0))) == 0x3F800100u);
  CHECK(Bits(r24(FromBits(0xBF8000C0))) == 0xBF800100u);
  // the largest value (2 - 2^-16) * 2^63 is kept; beyond it (2^64, FLT_MAX, the tie that rounds up) saturates
  const float max24 = std::ldexp(2.f - std::ldexp(1.f, -16), 63);
  CHECK(r24(max24) == max24);
  CHECK(r24(std::ldexp(1.f, 64)) == max24);
  CHECK(r24(FLT_MAX) == max24);
  CHECK(r24(-FLT_MAX) == -max24);
  CHECK(r24(std::ldexp(2.f - std::ldexp(1.f, -17), 63)) == max24);
  // the smallest normal 2^-62 is kept; below it the result flushes to a zero of the input's sign
  CHECK(r24(std::ldexp(1.f, -62)) == std::ldexp(1.f, -62));
  CHECK(Bits(r24(std::ldexp(1.f, -63))) == 0x00000000u);
  CHECK(Bits(r24(-std::ldexp(1.f, -63))) == 0x80000000u);
  CHECK(Bits(r24(FromBits(0x00000001))) == 0u);  // a float denormal
  // just below 2^-62 but rounding up to it at 17 bits is kept
  CHECK(r24(std::ldexp(2.f - std::ldexp(1.f, -20), -63)) == std::ldexp(1.f, -62));
  // specials pass unchanged
  CHECK(r24(kInf) == kInf);
  CHECK(r24(-kInf) == -kInf);
  CHECK(std::isnan(r24(std::nanf(""))));
  CHECK(Bits(r24(-0.f)) == 0x80000000u);
}

TEST_CASE("s10e5: IEEE binary16 rounding, overflow to inf, subnormals", "[precision]") {
  auto r16 = [](float x) { return vm::RoundFp16(x); };
  CHECK(Bits(r16(FromBits(0x3EAAAAAB))) == 0x3EAAA000u);  // 1/3 -> 0.333251953125
  CHECK(r16(0.1f) == 0.0999755859375f);                  // half 0x2E66
  CHECK(Bits(r16(FromBits(0x3F801000))) == 0x3F800000u);  // 1 + 2^-11: the tie goes to even 1
  CHECK(Bits(r16(FromBits(0x3F803000))) == 0x3F804000u);  // 1 + 3*2^-11: up to 1 + 2^-9
  CHECK(r16(65504.f) == 65504.f);
  CHECK(r16(65519.f) == 65504.f);
  CHECK(r16(65520.f) == kInf);  // halfway to 2^16: the even neighbour is 2^16, which overflows
  CHECK(r16(-1e6f) == -kInf);
  // subnormals: multiples of 2^-24 below 2^-14; ties to even
  CHECK(r16(std::ldexp(1.f, -24)) == std::ldexp(1.f, -24));
  CHECK(r16(std::ldexp(3.f, -26)) == std::ldexp(1.f, -24));  // 0.75 * 2^-24: up
  CHECK(Bits(r16(std::ldexp(1.f, -25))) == 0u);              // 0.5 * 2^-24: the tie goes to even 0
  CHECK(r16(std::ldexp(3.f, -25)) == std::ldexp(1.f, -23));  // 1.5 * 2^-24: up to 2 * 2^-24
  CHECK(Bits(r16(-std::ldexp(1.f, -26))) == 0x80000000u);
  CHECK(r16(std::ldexp(1.f, -14) + std::ldexp(1.f, -24)) == std::ldexp(1.f, -14) + std::ldexp(1.f, -24));
  CHECK(r16(kInf) == kInf);
  CHECK(std::isnan(r16(std::nanf(""))));
}

TEST_CASE("TruncateBits cuts toward zero", "[precision]") {
  CHECK(vm::TruncateBits(1.0 + std::ldexp(1.0, -20) + std::ldexp(1.0, -22), 21) == 1.0 + std::ldexp(1.0, -20));
  CHECK(vm::TruncateBits(-(1.0 + std::ldexp(1.0, -22)), 21) == -1.0);
  CHECK(vm::TruncateBits(0.875, 1) == 0.75);  // 1.11b * 2^-1 -> 1.1b * 2^-1
  CHECK(vm::TruncateBits(0.0, 10) == 0.0);
  CHECK(std::isinf(vm::TruncateBits(HUGE_VAL, 10)));
}

TEST_CASE("1/3 under each model", "[precision]") {
  const std::string ps = "ps_2_0\nrcp r0, c0.y\nmul r0, r0, c0.x\nmov oC0, r0\n";
  const std::vector<std::array<float, 4>> c{{1, 3, 0, 0}};
  CHECK(double(Run(ps, c, Model(vm::Precision::Fp32))[0]) == 0.3333333432674408);
  CHECK(double(Run(ps, c, Model(vm::Precision::Fp24))[0]) == 0.333332061767578125);
  CHECK(double(Run(ps, c, Model(vm::Precision::Fp16))[0]) == 0.333251953125);
  CHECK(double(Run(ps, c, Model(vm::Precision::Pp))[0]) == 0.3333333432674408);  // no _pp: fp32
  std::array<double, 4> d{};
  CHECK(double(Run(ps, c, Model(vm::Precision::Ref), {}, vm::File::Input, &d)[0]) == 0.3333333432674408);
  CHECK(d[0] == 1.0 / 3.0);  // the unrounded double result
}

TEST_CASE("inputs and constants enter in the model's format", "[precision]") {
  const std::string ps = "ps_2_0\ndcl t0\nadd r0, t0, c0\nmov oC0, r0\n";
  const float in = 1.f + std::ldexp(1.f, -20);
  // fp32: 1 + 2^-20 + 0.1 in float
  CHECK(Run(ps, {{0.1f, 0, 0, 0}}, Model(vm::Precision::Fp32), {in, in, in, in}, vm::File::Texture)[1] == in);
  // fp24: t0 rounds to 1, the constant to 0x3DCCCD00, the sum rounds at 17 bits
  // 1 + 0.10000038146972656 = 72089.625 * 2^-16: rounds to 72090 * 2^-16
  const float sum24 = 72090.f / 65536.f;
  CHECK(Run(ps, {{0.1f, 0, 0, 0}}, Model(vm::Precision::Fp24), {in, in, in, in}, vm::File::Texture)[0] == sum24);
  CHECK(Run(ps, {{0.1f, 0, 0, 0}}, Model(vm::Precision::Fp24), {in, in, in, in}, vm::File::Texture)[1] == 1.f);
  // 1 + 0.0999755859375 = 1.0999755859375 rounds to 1.099609375 at s10e5 (11 bits: steps of 2^-10)
  CHECK(Run(ps, {{0.1f, 0, 0, 0}}, Model(vm::Precision::Fp16), {in, in, in, in}, vm::File::Texture)[0] == 1.099609375f);
}

TEST_CASE("pp rounds _pp results and dcl_pp inputs only", "[precision]") {
  const std::vector<std::array<float, 4>> c{{1, 3, 0.1f, 0}};
  const std::string pp = "ps_2_0\nrcp_pp r0, c0.y\nrcp r1, c0.y\nmov r0.y, r1.x\nmov oC0, r0\n";
  auto r = Run(pp, c, Model(vm::Precision::Pp));
  CHECK(double(r[0]) == 0.333251953125);      // rcp_pp: s10e5
  CHECK(double(r[1]) == 0.3333333432674408);  // rcp: fp32
  r = Run(pp, c, Model(vm::Precision::Fp32));  // fp32 ignores _pp
  CHECK(double(r[0]) == 0.3333333432674408);
  const float in = 1.f + std::ldexp(1.f, -20);
  CHECK(Run("ps_2_0\ndcl_pp t0\nmov oC0, t0\n", c, Model(vm::Precision::Pp), {in, in, in, in}, vm::File::Texture)[0] == 1.f);
  CHECK(Run("ps_2_0\ndcl t0\nmov oC0, t0\n", c, Model(vm::Precision::Pp), {in, in, in, in}, vm::File::Texture)[0] == in);
}

TEST_CASE("vertex shaders and ps_1_x keep their formats", "[precision]") {
  const std::string vs = "vs_2_0\nrcp oT0, c0.y\n";
  for (auto p : {vm::Precision::Fp24, vm::Precision::Fp16, vm::Precision::Pp}) {
    vm::Program prog = Assemble(vs);
    CHECK(vm::Machine(prog, Model(p)).EffectivePrecision() == vm::Precision::Fp32);
    CHECK(double(Run(vs, {{1, 3, 0, 0}}, Model(p))[0]) == 0.3333333432674408);
  }
  std::array<double, 4> d{};
  Run(vs, {{1, 3, 0, 0}}, Model(vm::Precision::Ref), {}, vm::File::Input, &d);
  CHECK(d[0] == 1.0 / 3.0);  // ref: the vertex shader runs in double too
  // ps_1_1 fixed point: 0.1 * 256 = 25.6 -> 26/256, under every model
  for (auto p : {vm::Precision::Fp32, vm::Precision::Fp24, vm::Precision::Fp16, vm::Precision::Ref})
    CHECK(Run("ps_1_1\nmov r0, c0\n", {{0.1f, 0, 0, 0}}, Model(p))[0] == 26.f / 256.f);
}

TEST_CASE("ref computes in double", "[precision]") {
  // (1 + 2^-30) - 1: 0 in float, 2^-30 in double
  const std::string ps = "ps_2_0\nadd r0, c0.x, c0.y\nadd r0, r0, -c0.x\nmov oC0, r0\n";
  const std::vector<std::array<float, 4>> c{{1, std::ldexp(1.f, -30), 0, 0}};
  CHECK(Run(ps, c, Model(vm::Precision::Fp32))[0] == 0.f);
  CHECK(Run(ps, c, Model(vm::Precision::Ref))[0] == std::ldexp(1.f, -30));
  // mad in double: 3 * (1/3 in float) - 1 = 2^-25 exactly (fp32 rounds the product to 1 first: 0)
  const std::string mad = "ps_2_0\nmad r0, c0.x, c0.y, c0.z\nmov oC0, r0\n";
  const std::vector<std::array<float, 4>> m{{3, FromBits(0x3EAAAAAB), -1, 0}};
  CHECK(Run(mad, m, Model(vm::Precision::Fp32))[0] == 0.f);
  CHECK(Run(mad, m, Model(vm::Precision::Ref))[0] == std::ldexp(1.f, -25));
}

TEST_CASE("texture sampling under the double engine", "[precision]") {
  // a 2x1 texture 0 | 1, linear: u = 0.5 + 1/3 of a texel lands between the centres
  vm::Texture t;
  t.width = 2;
  t.height = 1;
  t.mips = {{0, 0, 0, 1, 1, 1, 1, 1}};
  std::array<vm::SamplerState, 16> s{};
  s[0].texture = &t;
  s[0].u = s[0].v = vm::Address::Clamp;
  s[0].mipFilter = vm::Filter::None;
  vm::Program p = Assemble("ps_2_0\ndcl t0\ndcl_2d s0\ntexld r0, t0, s0\nmov oC0, r0\n");
  auto sample = [&](vm::Precision prec, float u, double* d = nullptr) {
    vm::Machine m(p, Model(prec));
    m.SetSamplers(&s);
    m.Reg(vm::File::Texture, 0)[0].fill(u);
    m.Reg(vm::File::Texture, 0)[1].fill(0.5f);
    REQUIRE(m.Run() == vm::ExecStatus::Ok);
    if (d) *d = m.RegD(vm::File::ColorOut, 0)[0][0];
    return m.Reg(vm::File::ColorOut, 0)[0][0];
  };
  double d = 0;
  const float u = 0.6f;  // x = 0.6 * 2 - 0.5 = 0.7 (in float arithmetic: 0.70000005)
  sample(vm::Precision::Ref, u, &d);
  CHECK(d == double(u) * 2 - 0.5);  // the filter weight in double: exactly the coordinate's position
  // fp24: t0 enters as 0.6 at 17 bits (0x3F19999A -> 0x3F199980: the dropped 0011010 is below half), the result rounds at 17 bits again
  const double u24 = double(FromBits(0x3F199980));
  CHECK(sample(vm::Precision::Fp24, u) == float(vm::RoundFp24(u24 * 2 - 0.5)));
  // NaN coordinates read texel (0, 0) under every model
  for (auto prec : {vm::Precision::Fp32, vm::Precision::Fp24, vm::Precision::Ref}) CHECK(sample(prec, std::nanf("")) == 0.f);
}

TEST_CASE("math d3d9 stays within the documented bounds", "[precision][math]") {
  const vm::Numerics d3d9 = Model(vm::Precision::Fp32, vm::MathMode::D3D9);
  const vm::Numerics exact = Model(vm::Precision::Fp32);
  auto one = [&](const std::string& op, float x, float y, vm::Numerics n, const char* version = "ps_2_0") {
    std::string text = std::string(version) + "\n" + op + (std::string(version)[0] == 'v' ? " oT0" : " r0") +
                       ", c0.x" + (op == "pow" ? ", c0.y" : "") + (std::string(version)[0] == 'v' ? "\n" : "\nmov oC0, r0\n");
    return Run(text, {{x, y, 0, 0}}, n)[0];
  };
  bool rcpDiffers = false;
  for (int i = 1; i < 200; ++i) {
    float x = 1.f + float(i) / 200.f;  // (1, 2): rcp's documented range
    double rcpTrue = 1.0 / double(x), rsqTrue = 1.0 / std::sqrt(double(x) * 2);
    float r = one("rcp", x, 0, d3d9);
    CHECK(std::fabs(double(r) - rcpTrue) <= std::ldexp(1.0, -22));
    CHECK(std::fabs(double(r)) <= std::fabs(double(one("rcp", x, 0, exact))));  // toward zero
    rcpDiffers = rcpDiffers || r != one("rcp", x, 0, exact);
    CHECK(std::fabs(double(one("rsq", x * 2, 0, d3d9)) - rsqTrue) <= std::ldexp(1.0, -22));  // (1, 4)
    const float xe = x * 3 - 4, xl = x * 5, xp = x - 0.5f, xq = x * 3;
    double e = std::exp2(double(xe));
    CHECK(std::fabs(double(one("exp", xe, 0, d3d9)) - e) <= std::ldexp(e, -21));
    double l = std::log2(double(xl));
    CHECK(std::fabs(double(one("log", xl, 0, d3d9)) - l) <= std::ldexp(std::fabs(l), -21));
    double pw = std::pow(double(x), 2.5);
    CHECK(std::fabs(double(one("pow", x, 2.5f, d3d9)) - pw) <= std::ldexp(pw, -15));
    double ep = std::exp2(double(xp));
    CHECK(std::fabs(double(one("expp", xp, 0, d3d9, "vs_2_0")) - ep) <= std::ldexp(ep, -10));
    double lp = std::log2(double(xq));
    CHECK(std::fabs(double(one("logp", xq, 0, d3d9, "vs_2_0")) - lp) <= std::ldexp(lp, -10));
  }
  CHECK(rcpDiffers);
  // 10 bits is visibly coarser: expp(0.3) loses more than 2^-16 relative
  CHECK(std::fabs(double(one("expp", 0.3f, 0, d3d9, "vs_2_0")) - std::exp2(0.3)) > std::ldexp(std::exp2(0.3), -16));
  // the exactly specified results stay exact
  CHECK(one("rcp", 1, 0, d3d9) == 1.f);
  CHECK(one("rsq", 1, 0, d3d9) == 1.f);
  CHECK(one("rcp", 0, 0, d3d9) == FLT_MAX);
  CHECK(one("log", 0, 0, d3d9) == -FLT_MAX);
  CHECK(one("rcp", 4, 0, d3d9) == 0.25f);
}

TEST_CASE("0 * inf: NaN by default, 0 under ZeroTimesInf::Zero", "[precision][numeric]") {
  const std::vector<std::array<float, 4>> c{{0, kInf, 2, 1}, {kInf, kInf, kInf, kInf}, {0, 0, 0, 0}};
  vm::Numerics zero{vm::Precision::Fp32, vm::MathMode::Exact, vm::ZeroTimesInf::Zero};
  struct Case {
    const char* body;
  } cases[] = {{"mul r0, c0.x, c0.y"}, {"mad r0, c0.x, c0.y, c0.w"}, {"dp3 r0, c1, c2"}, {"dp4 r0, c1, c2"},
               {"lrp r0, c2, c1, c0.w"}};
  for (const Case& k : cases) {
    std::string ps = std::string("ps_2_0\n") + k.body + "\nmov oC0, r0\n";
    INFO(k.body);
    CHECK(std::isnan(Run(ps, c, Model(vm::Precision::Fp32))[0]));
    CHECK(std::isnan(Run(ps, c, Model(vm::Precision::Ref))[0]));
    float z = Run(ps, c, zero)[0];
    CHECK(!std::isnan(z));
    CHECK(z == (std::string(k.body).rfind("mad", 0) == 0 || std::string(k.body).rfind("lrp", 0) == 0 ? 1.f : 0.f));
  }
  // 0 * NaN is 0 too; other products stay IEEE (-0 * 2 = -0, inf * 2 = inf)
  CHECK(Run("ps_2_0\nmul r0, c0.x, c0.y\nmov oC0, r0\n", {{0, std::nanf(""), 0, 0}}, zero)[0] == 0.f);
  CHECK(std::signbit(Run("ps_2_0\nmul r0, c0.x, c0.y\nmov oC0, r0\n", {{-0.f, 2, 0, 0}}, zero)[0]));
  CHECK(Run("ps_2_0\nmul r0, c0.x, c0.y\nmov oC0, r0\n", {{kInf, 2, 0, 0}}, zero)[0] == kInf);
}

TEST_CASE("denormals: kept in fp32, fp16 and ref, flushed in fp24", "[precision][numeric]") {
  const std::string ps = "ps_2_0\nmul r0, c0.x, c0.y\nmov oC0, r0\n";
  const std::vector<std::array<float, 4>> c{{std::ldexp(1.f, -126), 0.5f, 0, 0}};
  CHECK(Run(ps, c, Model(vm::Precision::Fp32))[0] == std::ldexp(1.f, -127));
  CHECK(Run(ps, c, Model(vm::Precision::Ref))[0] == std::ldexp(1.f, -127));
  // fp24: 2^-126 is already below 2^-62: the constant reads as 0
  CHECK(Run(ps, {{std::ldexp(1.f, -60), 0.125f, 0, 0}}, Model(vm::Precision::Fp24))[0] == 0.f);
  CHECK(Run(ps, {{std::ldexp(1.f, -60), 0.25f, 0, 0}}, Model(vm::Precision::Fp24))[0] == std::ldexp(1.f, -62));
  CHECK(Run(ps, {{std::ldexp(1.f, -20), std::ldexp(1.f, -4), 0, 0}}, Model(vm::Precision::Fp16))[0] == std::ldexp(1.f, -24));
}

TEST_CASE("numeric rules hold under every model", "[precision][numeric]") {
  for (auto p : {vm::Precision::Fp32, vm::Precision::Fp24, vm::Precision::Fp16, vm::Precision::Ref}) {
    INFO("precision " << vm::PrecisionName(p));
    // pow(inf, 0) = pow(NaN, 0) = 1 (IEEE 754 pow, C99 F.9.4.4); fp16's overflow gives the same inf
    CHECK(Run("ps_2_0\npow r0, c0.x, c0.y\nmov oC0, r0\n", {{kInf, 0, 0, 0}}, Model(p))[0] == 1.f);
    CHECK(Run("ps_2_0\npow r0, c0.x, c0.y\nmov oC0, r0\n", {{std::nanf(""), 0, 0, 0}}, Model(p))[0] == 1.f);
    // nrm far from 1: (3, 4, 0) scaled by 2^-40 (fp16: by 2^-10, its range) is (0.6, 0.8, 0)
    float s = p == vm::Precision::Fp16 ? std::ldexp(1.f, -10) : std::ldexp(1.f, -40);
    auto n = Run("ps_2_0\nnrm r0, c0\nmov oC0, r0\n", {{3 * s, 4 * s, 0, 0}}, Model(p));
    double tol = p == vm::Precision::Fp16 ? 1e-3 : p == vm::Precision::Fp24 ? 2e-5 : 3e-7;
    CHECK(std::fabs(n[0] - 0.6) <= tol);
    CHECK(std::fabs(n[1] - 0.8) <= tol);
    // rcp(0) = FLT_MAX (fp24: its largest value; fp16: FLT_MAX overflows to inf)
    float rcp0 = Run("ps_2_0\nrcp r0, c0.x\nmov oC0, r0\n", {{0, 0, 0, 0}}, Model(p))[0];
    CHECK(rcp0 == (p == vm::Precision::Fp24 ? std::ldexp(2.f - std::ldexp(1.f, -16), 63)
                                            : p == vm::Precision::Fp16 ? kInf : FLT_MAX));
  }
  // mova: ties to even under ref too (vertex shader in double)
  const std::string vs = "vs_2_0\nmova a0.x, c0.x\nmov oT0, c4[a0.x]\n";
  std::vector<std::array<float, 4>> c(8, std::array<float, 4>{0, 0, 0, 0});
  for (int i = 0; i < 4; ++i) c[size_t(4 + i)] = {float(i), 0, 0, 0};
  for (auto [x, want] : {std::pair{0.5f, 0.f}, {1.5f, 2.f}, {2.5f, 2.f}}) {
    c[0] = {x, 0, 0, 0};
    CHECK(Run(vs, c, Model(vm::Precision::Ref))[0] == want);
    CHECK(Run(vs, c, Model(vm::Precision::Fp32))[0] == want);
  }
}

TEST_CASE("the bit-pattern rounding agrees with a scaled nearbyint over many floats", "[precision]") {
  // An independent formulation: scale the significand to an integer, round half to even with nearbyint, scale back.
  auto reference = [](double x, int frac, int minExp, bool flush) {
    int e = std::ilogb(x);
    if (flush) e = std::max(e, -2000);
    int q = (flush ? e : std::max(e, minExp)) - frac;
    double r = std::ldexp(std::nearbyint(std::ldexp(x, -q)), q);
    return r;
  };
  uint32_t state = 12345;
  for (int i = 0; i < 100000; ++i) {
    state = state * 1664525u + 1013904223u;  // LCG: a fixed sequence of float bit patterns
    float f = FromBits(state);
    if (!std::isfinite(f) || f == 0) continue;
    double x = double(f);
    double r24 = reference(x, 16, -62, true);
    if (std::fabs(r24) < 0x1p-62) r24 = std::copysign(0.0, x);
    if (std::fabs(r24) > 0x1.ffffp63) r24 = std::copysign(0x1.ffffp63, x);
    double r16 = reference(x, 10, -14, false);
    if (std::fabs(r16) > 65504.0) r16 = std::copysign(HUGE_VAL, x);
    INFO("bits 0x" << std::hex << state);
    REQUIRE(vm::RoundFp24(x) == r24);
    REQUIRE(std::signbit(vm::RoundFp24(x)) == std::signbit(r24));
    REQUIRE(vm::RoundFp16(x) == r16);
  }
}
