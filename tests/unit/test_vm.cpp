// VM execution tests: one instruction (with its modifiers) at a time, against values computed independently
// in double precision; the numeric special cases of docs/vm.md; malformed programs.
#include <catch2/catch.hpp>

#include <cfloat>
#include <cmath>

#include "vm/exec/machine.h"
#include "vm/isa/assemble.h"

using namespace hlslc;

namespace {

struct Result {
  vm::ExecStatus status;
  std::array<float, 4> out;
};

// Runs `body` (after "ps_3_0") with c0..c3 set, returns oC0 of lane 0.
Result Exec(const std::string& body, std::vector<std::array<float, 4>> c, const std::string& version = "ps_3_0") {
  isa::AsmError ae;
  auto prog = isa::Assemble(version + "\n" + body, ae);
  INFO(ae.message << " at line " << ae.line);
  REQUIRE(prog);
  auto tokens = isa::Encode(*prog);
  std::string err;
  auto p = vm::Load(tokens, err);
  INFO("load: " << err << " in: " << body);
  REQUIRE(p);
  vm::Constants k;
  k.f = c;
  for (auto& [r, v] : p->defs) {
    if (k.f.size() <= size_t(r)) k.f.resize(size_t(r) + 1);
    k.f[size_t(r)] = v;
  }
  for (auto& [r, v] : p->defis) {
    if (k.i.size() <= size_t(r)) k.i.resize(size_t(r) + 1);
    k.i[size_t(r)] = v;
  }
  vm::Machine m(*p);
  m.SetConstants(&k);
  Result r;
  r.status = m.Run();
  vm::File out = version[0] == 'p' ? vm::File::ColorOut : vm::File::Output;
  for (int c2 = 0; c2 < 4; ++c2) r.out[size_t(c2)] = m.Reg(out, 0)[size_t(c2)][0];
  return r;
}

void Near(const std::array<float, 4>& a, const std::array<double, 4>& b, double tol = 1e-6) {
  for (int i = 0; i < 4; ++i) {
    INFO("component " << i << ": " << a[size_t(i)] << " vs " << b[size_t(i)]);
    if (std::isnan(b[size_t(i)])) CHECK(std::isnan(a[size_t(i)]));
    else CHECK(std::fabs(double(a[size_t(i)]) - b[size_t(i)]) <= tol * std::max(1.0, std::fabs(b[size_t(i)])));
  }
}

const std::array<float, 4> A{0.5f, -1.25f, 2.0f, 4.0f}, B{-0.75f, 3.0f, 0.25f, -2.0f}, C{1.5f, 0.5f, -3.0f, 0.125f};

}  // namespace

TEST_CASE("arithmetic instructions") {
  auto run = [&](const std::string& op) { return Exec(op + "\nmov oC0, r0", {A, B, C}).out; };
  Near(run("add r0, c0, c1"), {-0.25, 1.75, 2.25, 2});
  Near(run("sub r0, c0, c1"), {1.25, -4.25, 1.75, 6});
  Near(run("mul r0, c0, c1"), {-0.375, -3.75, 0.5, -8});
  Near(run("mad r0, c0, c1, c2"), {1.125, -3.25, -2.5, -7.875});
  Near(run("dp3 r0, c0, c1"), {-3.625, -3.625, -3.625, -3.625});
  Near(run("dp4 r0, c0, c1"), {-11.625, -11.625, -11.625, -11.625});
  Near(run("dp2add r0, c0, c1, c2.x"), {-2.625, -2.625, -2.625, -2.625});
  Near(run("min r0, c0, c1"), {-0.75, -1.25, 0.25, -2});
  Near(run("max r0, c0, c1"), {0.5, 3, 2, 4});
  Near(run("cmp r0, c1, c0, c2"), {1.5, -1.25, 2, 0.125});
  Near(run("lrp r0, c0, c1, c2"), {0.5 * (-0.75 - 1.5) + 1.5, -1.25 * (3 - 0.5) + 0.5, 2 * (0.25 + 3) - 3, 4 * (-2 - 0.125) + 0.125});
  Near(run("frc r0, c1"), {0.25, 0, 0.25, 0});
  Near(run("abs r0, c1"), {0.75, 3, 0.25, 2});
  Near(run("rcp r0, c0.w"), {0.25, 0.25, 0.25, 0.25});
  Near(run("rsq r0, c0.w"), {0.5, 0.5, 0.5, 0.5});
  Near(run("rsq r0, c1.x"), {1 / std::sqrt(0.75), 1 / std::sqrt(0.75), 1 / std::sqrt(0.75), 1 / std::sqrt(0.75)}, 1e-6);
  Near(run("exp r0, c0.z"), {4, 4, 4, 4});
  Near(run("log r0, c0.w"), {2, 2, 2, 2});
  Near(run("pow r0, c0.w, c2.y"), {2, 2, 2, 2});
  Near(run("crs r0.xyz, c0, c1\nmov r0.w, c2.w"), {-1.25 * 0.25 - 2 * 3, 2 * -0.75 - 0.5 * 0.25, 0.5 * 3 - (-1.25 * -0.75), 0.125});
  Near(run("nrm r0, c0"), {0.5 / std::sqrt(0.25 + 1.5625 + 4), -1.25 / std::sqrt(5.8125), 2 / std::sqrt(5.8125), 4 / std::sqrt(5.8125)});
  Near(run("sincos r0.xy, c2.y\nmov r0.zw, c2.w"), {std::cos(0.5), std::sin(0.5), 0.125, 0.125});
  Near(run("m4x4 r0, c0, c0"), {0.25 + 1.5625 + 4 + 16, -0.375 - 3.75 + 0.5 - 8, 0.75 - 0.625 - 6 + 0.5, 0});
}

TEST_CASE("source modifiers, swizzles, write masks, _sat and shifts") {
  auto run = [&](const std::string& op) { return Exec("mov r0, c3\n" + op + "\nmov oC0, r0", {A, B, C, {9, 9, 9, 9}}).out; };
  Near(run("mov r0, -c0"), {-0.5, 1.25, -2, -4});
  Near(run("mov r0, c0_abs"), {0.5, 1.25, 2, 4});
  Near(run("mov r0, -c0_abs"), {-0.5, -1.25, -2, -4});
  Near(run("mov r0, c0.wzyx"), {4, 2, -1.25, 0.5});
  Near(run("mov r0, c0.y"), {-1.25, -1.25, -1.25, -1.25});
  Near(run("mov r0.xz, c0"), {0.5, 9, 2, 9});
  Near(run("mov_sat r0, c0"), {0.5, 0, 1, 1});
  Near(run("add_sat r0, c0, c1"), {0, 1, 1, 1});
}

TEST_CASE("ps_1_x source modifiers and result shifts", "[ps1x]") {
  auto run = [&](const std::string& op) {
    return Exec(op + "\nmov r0, r0", {{0.25f, 0.5f, 0.75f, 1.0f}, {0.5f, 0.5f, 0.5f, 0.5f}}, "ps_1_4");
  };
  (void)run;
  auto ps14 = [&](const std::string& op) {
    isa::AsmError ae;
    auto prog = isa::Assemble("ps_1_4\n" + op, ae);
    REQUIRE(prog);
    auto tokens = isa::Encode(*prog);
    std::string err;
    auto p = vm::Load(tokens, err);
    REQUIRE(p);
    vm::Constants k;
    k.f = {{0.25f, 0.5f, 0.75f, 1.0f}, {0.5f, 0.5f, 0.5f, 0.5f}};
    vm::Machine m(*p);
    m.SetConstants(&k);
    REQUIRE(m.Run() == vm::ExecStatus::Ok);
    std::array<float, 4> r;
    for (int c = 0; c < 4; ++c) r[size_t(c)] = m.Reg(vm::File::Temp, 0)[size_t(c)][0];
    return r;
  };
  Near(ps14("mov r0, c0_bx2"), {-0.5, 0, 0.5, 1});
  Near(ps14("mov r0, c0_bias"), {-0.25, 0, 0.25, 0.5});
  Near(ps14("mov r0, 1 - c0"), {0.75, 0.5, 0.25, 0});
  Near(ps14("mov r0, c0_x2"), {0.5, 1, 1.5, 2});
  Near(ps14("add_x2 r0, c0, c1"), {1.5, 2, 2.5, 3});
  Near(ps14("add_d2 r0, c0, c1"), {0.375, 0.5, 0.625, 0.75});
  Near(ps14("add_x4_sat r0, c0, c1"), {1, 1, 1, 1});
  Near(ps14("cnd r0, c0.x, c0, c1"), {0.5, 0.5, 0.5, 0.5});
  Near(ps14("cnd r0, c0.w, c0, c1"), {0.25, 0.5, 0.75, 1});
}

TEST_CASE("numeric policy: the documented special cases") {
  auto one = [&](const std::string& op, std::array<float, 4> c0) { return Exec(op + "\nmov oC0, r0", {c0}).out[0]; };
  CHECK(one("rcp r0, c0.x", {0, 0, 0, 0}) == FLT_MAX);
  CHECK(one("rcp r0, c0.x", {1, 0, 0, 0}) == 1.0f);
  CHECK(one("rsq r0, c0.x", {0, 0, 0, 0}) == FLT_MAX);
  CHECK(one("rsq r0, c0.x", {-4, 0, 0, 0}) == 0.5f);  // of |x|
  CHECK(one("log r0, c0.x", {0, 0, 0, 0}) == -FLT_MAX);
  CHECK(one("log r0, c0.x", {-8, 0, 0, 0}) == 3.0f);
  CHECK(one("pow r0, c0.x, c0.y", {-2, 3, 0, 0}) == 8.0f);  // |x|^y
  CHECK(std::isinf(one("exp r0, c0.x", {200, 0, 0, 0})));
  Near(Exec("nrm r0, c0\nmov oC0, r0", {{0, 0, 0, 0}}).out, {0, 0, 0, 0});
  float nan = std::nanf("");
  CHECK(one("min r0, c0.x, c0.y", {nan, 2, 0, 0}) == 2.0f);   // NaN -> src1
  CHECK(one("max r0, c0.x, c0.y", {nan, 2, 0, 0}) == 2.0f);
  CHECK(std::isnan(one("min r0, c0.x, c0.y", {2, nan, 0, 0})));
  CHECK(one("mov_sat r0, c0.x", {nan, 0, 0, 0}) == 0.0f);
}

TEST_CASE("flow control: if/else, rep, loop with aL, break_comp, call/ret, predication") {
  Near(Exec("defi i0, 3, 0, 0, 0\nmov r0, c1.x\nrep i0\nadd r0, r0, c0\nendrep\nmov oC0, r0", {{1, 2, 3, 4}, {0, 0, 0, 0}}).out, {3, 6, 9, 12});
  Near(Exec("defi i0, 4, 1, 2, 0\nmov r0, c1.x\nloop aL, i0\nadd r0, r0, c1[aL]\nendloop\nmov oC0, r0",
            {{0, 0, 0, 0}, {0, 0, 0, 0}, {1, 1, 1, 1}, {0, 0, 0, 0}, {2, 2, 2, 2}, {0, 0, 0, 0}, {4, 4, 4, 4}, {0, 0, 0, 0}, {8, 8, 8, 8}}).out,
       {15, 15, 15, 15});  // aL = 1, 3, 5, 7 reads c2, c4, c6, c8
  Near(Exec("if_gt c0.x, c0.y\nmov r0, c1\nelse\nmov r0, c2\nendif\nmov oC0, r0", {{2, 1, 0, 0}, {1, 1, 1, 1}, {2, 2, 2, 2}}).out, {1, 1, 1, 1});
  Near(Exec("if_gt c0.x, c0.y\nmov r0, c1\nelse\nmov r0, c2\nendif\nmov oC0, r0", {{0, 1, 0, 0}, {1, 1, 1, 1}, {2, 2, 2, 2}}).out, {2, 2, 2, 2});
  Near(Exec("defi i0, 100, 0, 0, 0\nmov r0, c1.x\nrep i0\nadd r0, r0, c0\nbreak_ge r0.x, c2.x\nendrep\nmov oC0, r0",
            {{1, 1, 1, 1}, {0, 0, 0, 0}, {5, 5, 5, 5}}).out, {5, 5, 5, 5});
  Near(Exec("mov r0, c0\ncall l1\nmov oC0, r0\nret\nlabel l1\nadd r0, r0, r0\nret", {{1, 2, 3, 4}}).out, {2, 4, 6, 8});
  Near(Exec("mov r0, c2\nsetp_gt p0, c0, c1\n(p0) mov r0, c0\nmov oC0, r0", {{1, 2, 3, 4}, {2, 2, 2, 2}, {9, 9, 9, 9}}).out, {9, 9, 3, 4});
}

TEST_CASE("execution is bounded by the step limit") {
  auto r = Exec("defi i0, 255, 0, 0, 0\nrep i0\nrep i0\nrep i0\nadd r0, r0, c0\nendrep\nendrep\nendrep\nmov oC0, r0", {{1, 1, 1, 1}});
  CHECK(r.status == vm::ExecStatus::StepLimit);
}

TEST_CASE("the loader rejects what must not run") {
  std::string err;
  auto load = [&](const std::string& text) {
    isa::AsmError ae;
    auto prog = isa::Assemble(text, ae);
    REQUIRE(prog);
    auto tokens = isa::Encode(*prog);
    return vm::Load(tokens, err).has_value();
  };
  CHECK_FALSE(load("ps_2_0\nmov r40, c0"));
  CHECK(err.find("out of range") != std::string::npos);
  CHECK_FALSE(load("ps_3_0\nmov c0, r0"));
  CHECK_FALSE(load("vs_3_0\ncall l3\nret"));
  std::vector<uint32_t> truncated = {0xFFFF0200u, 0x03000002u, 0x800F0000u};
  CHECK_FALSE(vm::Load(truncated, err));
  // random streams: rejected or run, never out of bounds (the sanitizers check)
  uint32_t x = 99;
  for (int n = 0; n < 3000; ++n) {
    std::vector<uint32_t> t = {n % 2 ? 0xFFFF0300u : 0xFFFE0200u};
    for (int k = 0; k < 12; ++k) {
      x = x * 1103515245u + 12345u;
      t.push_back(k % 3 == 0 ? (x & 0x0F00FFFFu) | 0x80000000u * (k % 2) : x);
    }
    t.push_back(0x0000FFFFu);
    if (auto p = vm::Load(t, err)) {
      vm::Machine m(*p);
      vm::Constants k;
      m.SetConstants(&k);
      m.stepLimit = 10000;
      (void)m.Run();
    }
  }
}
