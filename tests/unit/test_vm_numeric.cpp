// The VM's numeric rules at the edges (docs/vm.md, "Numeric policy"): the address register's rounding, nrm over
// the whole float range, frc below 1, and address-register values that are out of any register file.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "vm/exec/machine.h"
#include "vm/isa/assemble.h"

using namespace hlslc;

namespace {

// Assembles `text`, runs it once with c0.. = `c`, returns output register 0 (oC0 or oT0/o0) of lane 0.
std::array<float, 4> Run(const std::string& text, std::vector<std::array<float, 4>> c) {
  isa::AsmError ae;
  auto prog = isa::Assemble(text, ae);
  INFO(ae.message << " at line " << ae.line);
  REQUIRE(prog);
  auto tokens = isa::Encode(*prog);
  std::string err;
  auto p = vm::Load(tokens, err);
  INFO("load: " << err);
  REQUIRE(p);
  vm::Constants k;
  k.f = std::move(c);
  vm::Machine m(*p);
  m.SetConstants(&k);
  REQUIRE(m.Run() == vm::ExecStatus::Ok);
  vm::File out = p->version.IsPixel() ? vm::File::ColorOut : vm::File::Output;
  std::array<float, 4> r;
  for (int i = 0; i < 4; ++i) r[size_t(i)] = m.Reg(out, 0)[size_t(i)][0];
  return r;
}

// c1..c7 hold their own index in x, so the register a relative read lands on is visible.
std::vector<std::array<float, 4>> Markers(float a) {
  std::vector<std::array<float, 4>> c{{a, 0, 0, 0}};
  for (int i = 1; i < 8; ++i) c.push_back({float(i), 0, 0, 1});
  return c;
}

}  // namespace

TEST_CASE("vs_1_1 mov to a0 rounds to nearest, ties to even", "[vm][numeric]") {
  // MSDocs mov - vs: "When used to update address registers, the values are converted from floating point using
  // rounding to nearest." Ties are not documented; hlslc rounds them to even (IEEE's default), as mova does.
  const std::string vs11 = "vs_1_1\nmov a0.x, c0.x\nmov oT0, c4[a0.x]\n";
  const std::pair<float, float> cases[] = {{0.7f, 5}, {-0.7f, 3}, {1.99f, 6}, {0.49f, 4}, {0.5f, 4},
                                           {1.5f, 6}, {2.5f, 6},  {-0.5f, 4}, {-1.5f, 2}, {3.0f, 7}};
  for (auto [a, reg] : cases) {
    INFO("a0.x from " << a);
    CHECK(Run(vs11, Markers(a))[0] == reg);
  }
}

TEST_CASE("mova rounds to nearest, ties to even", "[vm][numeric]") {
  const std::string vs20 = "vs_2_0\nmova a0.x, c0.x\nmov oT0, c4[a0.x]\n";
  const std::pair<float, float> cases[] = {{0.7f, 5}, {-0.7f, 3}, {1.99f, 6}, {0.5f, 4}, {1.5f, 6}, {-2.5f, 2}};
  for (auto [a, reg] : cases) {
    INFO("a0.x from " << a);
    CHECK(Run(vs20, Markers(a))[0] == reg);
  }
}

TEST_CASE("an address register out of range reads 0 instead of converting out of int range", "[vm][numeric]") {
  const std::string vs20 = "vs_2_0\nmova a0.x, c0.x\nmov oT0, c4[a0.x]\n";
  for (float a : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(), -1e30f, 5e18f,
                  1e7f}) {
    INFO("a0.x from " << a);
    auto r = Run(vs20, Markers(a));
    CHECK(r[0] == 0);
    CHECK(r[3] == 0);
  }
}

TEST_CASE("nrm keeps the direction across the whole float range", "[vm][numeric]") {
  const std::string ps = "ps_2_0\nnrm r0, c0\nmov oC0, r0\n";
  // (3, 4, 0) * scale: the squared length underflows below 1e-19 and overflows above 1e19 in float.
  for (float scale : {1.0f, 1e-23f, 3e-39f /* denormal components */, 1e-44f, 1e19f, 1e30f, 3e37f}) {
    INFO("scale " << scale);
    auto r = Run(ps, {{3 * scale, 4 * scale, 0, 0}});
    CHECK(r[0] == Approx(0.6).epsilon(1e-6));
    CHECK(r[1] == Approx(0.8).epsilon(1e-6));
    CHECK(r[2] == 0);
  }
  // In the normal range the result is the plain formula's, bit for bit.
  float x = 0.3f, y = -1.7f, z = 2.9f;
  float s = 1 / std::sqrt(x * x + y * y + z * z);
  auto r = Run(ps, {{x, y, z, 1}});
  CHECK(r[0] == x * s);
  CHECK(r[1] == y * s);
  CHECK(r[2] == z * s);
  // The zero vector gives 0 (Wine's test_nrm_instruction); NaN stays NaN.
  auto zero = Run(ps, {{0, 0, 0, 0}});
  CHECK(zero[0] == 0);
  auto nan = Run(ps, {{std::numeric_limits<float>::quiet_NaN(), 1, 0, 0}});
  CHECK(std::isnan(nan[0]));
}

TEST_CASE("frc is below 1 for tiny negative inputs", "[vm][numeric]") {
  const std::string ps = "ps_2_0\nfrc r0, c0\nmov oC0, r0\n";
  auto r = Run(ps, {{-1e-9f, -0.25f, 2.75f, -1e-30f}});
  CHECK(r[0] < 1.0f);
  CHECK(r[0] == 0x1.fffffep-1f);  // the largest float below 1
  CHECK(r[1] == 0.75f);
  CHECK(r[2] == 0.75f);
  CHECK(r[3] < 1.0f);
  auto n = Run(ps, {{std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(), 0, -0.0f}});
  CHECK(std::isnan(n[0]));
  CHECK(std::isnan(n[1]));
  CHECK(n[2] == 0);
  CHECK(n[3] == 0);
}
