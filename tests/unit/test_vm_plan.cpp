// The interpreter's planned steps (vm/exec/plan-inl.h) against its generic path (Machine::planSteps_ = false)
// over every lane of inputs full of special values: the same bits (NaNs: see SameBits) for each planned form (opcode, modifiers,
// _sat, swizzles, a destination that is also a source), and that the forms meant to be planned are planned.
// Hand-computed results for the cases where a destination row is a source row of another component.
#include <catch2/catch.hpp>

#include <cfloat>
#include <cmath>
#include <cstring>
#include <limits>

#include "vm/exec/machine.h"
#include "vm/isa/assemble.h"

using namespace hlslc;

namespace {

std::optional<vm::Program> LoadAsm(const std::string& text) {
  isa::AsmError ae;
  auto prog = isa::Assemble(text, ae);
  INFO(ae.message << " at line " << ae.line << " in:\n" << text);
  REQUIRE(prog);
  std::string err;
  auto p = vm::Load(isa::Encode(*prog), err);
  INFO("load: " << err);
  REQUIRE(p);
  return p;
}

// Values that exercise each operation's edges: signed zeros, infinities, NaN, subnormals, the ends of the float
// range, 1 (rcp/rsq), 0.5 and values around 0 and 1 (_sat).
const float kSpecial[] = {0.0f, -0.0f, 1.0f, -1.0f, 0.5f, 2.0f, -3.25f, 1e-40f, -1e-40f, FLT_MIN, FLT_MAX, -FLT_MAX,
                          std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity(),
                          std::numeric_limits<float>::quiet_NaN(), 1e20f, -1e-20f, 0.999f, 1.001f, 3e-23f, 4e30f};
constexpr int kNumSpecial = int(sizeof kSpecial / sizeof kSpecial[0]);

// A value per (register, component, lane), different for every register so a wrong row shows.
float Input(int reg, int comp, int lane) {
  int i = (lane * 7 + comp * 5 + reg * 3) % (kNumSpecial + 11);
  if (i < kNumSpecial) return kSpecial[i];
  return float(i - kNumSpecial - 5) * 0.37f + float(reg);
}

struct Outcome {
  std::vector<float> regs;  // r0..r3, oC0: 5 registers x 4 components x 64 lanes
  uint64_t instructions = 0;
  vm::ExecStatus status = vm::ExecStatus::Ok;
};

Outcome Execute(const vm::Program& p, bool planned, vm::Numerics n, std::unique_ptr<vm::Machine>* keep = nullptr) {
  auto machine = std::make_unique<vm::Machine>(p, n);
  vm::Machine& m = *machine;
  m.planSteps_ = planned;
  vm::Constants k;
  k.f = {{0.5f, -2.0f, FLT_MAX, -0.0f}, {std::numeric_limits<float>::infinity(), 1.0f, 0.0f, -1e-40f}};
  for (auto& [r, v] : p.defs) {
    if (k.f.size() <= size_t(r)) k.f.resize(size_t(r) + 1);
    k.f[size_t(r)] = v;
  }
  for (auto& [r, v] : p.defis) {
    if (k.i.size() <= size_t(r)) k.i.resize(size_t(r) + 1);
    k.i[size_t(r)] = v;
  }
  m.SetConstants(&k);
  for (int t = 0; t < 4; ++t)
    for (int c = 0; c < 4; ++c)
      for (int l = 0; l < vm::kLanes; ++l) m.Reg(vm::File::Input, t)[size_t(c)][size_t(l)] = Input(t, c, l);
  Outcome o;
  o.status = m.Run();
  o.instructions = m.stats.instructions;
  auto take = [&](const vm::Vec& v) {
    for (auto& row : v) o.regs.insert(o.regs.end(), row.begin(), row.end());
  };
  for (int r = 0; r < 4; ++r) take(m.Reg(vm::File::Temp, r));
  take(m.Reg(vm::File::ColorOut, 0));
  if (keep) *keep = std::move(machine);
  return o;
}

void SameBits(const Outcome& a, const Outcome& b, const std::string& what) {
  INFO(what);
  REQUIRE(a.status == b.status);
  REQUIRE(a.instructions == b.instructions);
  REQUIRE(a.regs.size() == b.regs.size());
  size_t differing = 0, first = 0;
  for (size_t i = 0; i < a.regs.size(); ++i) {
    uint32_t x, y;
    std::memcpy(&x, &a.regs[i], 4);
    std::memcpy(&y, &b.regs[i], 4);
    // NaN against NaN counts as the same: where both operands of an addition or multiplication are NaN, x86
    // returns the first one's, and gcc orders the operands of a commutative operation as it likes in either path,
    // so the sign and payload of such a NaN are not defined by the source (docs/vm.md "JIT", the same exception)
    if (x != y && !(std::isnan(a.regs[i]) && std::isnan(b.regs[i]))) {
      if (!differing) first = i;
      ++differing;
    }
  }
  INFO("first difference at register " << first / 256 << " component " << first / 64 % 4 << " lane " << first % 64
                                       << ": " << a.regs[first] << " vs " << b.regs[first]);
  CHECK(differing == 0);
}

const std::string kHead = "ps_3_0\ndcl_texcoord0 v0\ndcl_texcoord1 v1\ndcl_texcoord2 v2\ndcl_texcoord3 v3\n";

}  // namespace

TEST_CASE("planned steps give the generic path's bits", "[vm][plan]") {
  // Each form: its instruction reads t0..t3 (special values) or constants, writes r0 (seeded from t3 first, so
  // unwritten components are defined), and the result goes out through oC0.
  const char* forms[] = {
      "mov r0, v0", "mov r0.yw, -v1.wzyx", "mov_sat r0, v0", "mov r0, v0_abs", "mov r0.xz, -v1_abs",
      "add r0, v0, v1", "add_sat r0.xyz, v0.w, -v1", "sub r0, v0, c0", "mul r0, v0, v1.zxyw", "mul r0, v0, c1",
      "mad r0, v0, v1, v2", "mad_sat r0.xyz, v0, -v1, v2_abs", "mad r0, c0, v0.x, c1", "min r0, v0, v1",
      "max r0, v0, -v1", "cmp r0, v0, v1, v2", "cmp_sat r0, -v0, v1, c1", "abs r0, v0", "abs_sat r0, -v1",
      "lrp r0, v0, v1, v2", "dp3 r0, v0, v1", "dp3_sat r0.w, v0, -v1", "dp3 r0.xy, v0.yzxw, c0", "dp4 r0, v0, v1",
      "dp4_sat r0.z, v0_abs, v2", "rcp r0, v0.x", "rcp r0.xy, -v1.y", "rcp_sat r0, v2.w", "rsq r0, v0.z",
      "rsq r0.w, v1.x", "rsq_sat r0, -v2.y", "nrm r0.xyz, v0", "nrm r0, v1", "nrm_sat r0.xyz, -v2",
      "nrm r0.xyz, v3_abs",
      // a destination that is also a source: the same component's row, or rows the instruction reads first
      "mov r0, v3\nmad r0.xyz, v1, r0, -v2", "mov r0, v3\nadd r0, v1, r0.w", "mov r0, v3\nnrm r0.xyz, r0",
      "mov r0, v3\ndp3 r0.x, r0, r0", "mov r0, v3\nrsq r0.w, r0.x", "mov r0, v3\nmul r0, r0, r0",
      // a destination row a later component reads (the generic path must take these)
      "mov r0, v3\nmov r0.xy, r0.yx", "mov r0, v3\nadd r0, r0.yzwx, v0", "mov r0, v3\nnrm r0.xyz, r0.zxyw",
      // instructions the steps do not cover next to ones they do, and flow control (planned steps run where every
      // lane executes; inside a branch only some do)
      "mov r0, v3\nexp r0, v0.x\nmad r0, r0, v1, v2", "mov r0, v3\nfrc r0, v0\nmul r0, r0, v1",
      "mov r0, v3\ntexkill r0\nadd r0, v0, v1", "mov r0, v3\ndp2add r0, v0, v1, v2.x\npow r0.w, r0.x, v1.y",
      "mov r0, v3\nif_gt v0.x, c0.x\nadd r0, v0, v1\nelse\nmul r0, v0, v1\nendif\nmad r0, r0, v1, v2",
      "defi i0, 3, 0, 1, 0\nmov r0, v3\nloop aL, i0\nadd r0, r0, c0[aL]\nmul r0.xy, r0, v1\nendloop",
      "mov r0, v3\nsetp_gt p0.xy, v0, v1\n(p0) add r0, v0, v1\nmul r0, r0, v2",
  };
  const vm::Numerics models[] = {
      {}, {vm::Precision::Fp16, vm::MathMode::Exact, vm::ZeroTimesInf::Nan},
      {vm::Precision::Pp, vm::MathMode::Exact, vm::ZeroTimesInf::Nan},
      {vm::Precision::Fp32, vm::MathMode::D3D9, vm::ZeroTimesInf::Nan}};
  for (const char* f : forms) {
    std::string body = std::string(f);
    if (body.find("mov r0, v3") == std::string::npos) body = "mov r0, v3\n" + body;
    for (const auto& n : models) {
      for (bool pp : {false, true}) {
        std::string text = kHead + body + "\nmov oC0, r0\n";
        if (pp) {
          // the _pp form of the instruction under test (the pp model rounds its result)
          size_t at = text.rfind('\n', text.rfind("\nmov oC0") - 1) + 1;
          size_t sp = text.find(' ', at);
          text.insert(sp, "_pp");
        }
        auto p = LoadAsm(text);
        SameBits(Execute(*p, true, n), Execute(*p, false, n),
                 text + " under precision " + std::to_string(int(n.precision)) + " math " + std::to_string(int(n.math)));
      }
    }
  }
}

TEST_CASE("the common forms are planned, the rest take the generic path", "[vm][plan]") {
  auto planned = [](const std::string& body) {
    auto p = LoadAsm(kHead + "mov r0, v3\n" + body + "\nmov oC0, r0\n");
    std::unique_ptr<vm::Machine> m;
    Execute(*p, true, {}, &m);
    REQUIRE(m->plan_.size() == p->code.size());
    return m->plan_[p->code.size() - 2].fn != nullptr;
  };
  CHECK(planned("mad r0.xyz, v0, -v1, v2"));
  CHECK(planned("dp3_sat r0.w, v0, v1"));
  CHECK(planned("nrm r0.xyz, v0"));
  CHECK(planned("rsq r0.w, v0.x"));
  CHECK(planned("add r0, v0_abs, c0"));
  CHECK_FALSE(planned("mov r0.xy, r0.yx"));  // r0.x is written before the y component reads it
  CHECK_FALSE(planned("exp r0, v0.x"));
  CHECK_FALSE(planned("texkill r0"));
}

TEST_CASE("a destination row a later component reads: the values before the instruction", "[vm][plan]") {
  auto run = [](const std::string& body) {
    auto p = LoadAsm(kHead + "def c2, 1, 2, 3, 4\nmov r0, c2\n" + body + "\nmov oC0, r0\n");
    Outcome o = Execute(*p, true, {});
    std::array<float, 4> r{};
    for (int c = 0; c < 4; ++c) r[size_t(c)] = o.regs[size_t(4 * 256 + c * 64 + 17)];  // oC0, lane 17
    return r;
  };
  CHECK(run("mov r0.xy, r0.yx") == std::array<float, 4>{2, 1, 3, 4});
  CHECK(run("mov r0, r0.yzwx") == std::array<float, 4>{2, 3, 4, 1});
  CHECK(run("add r0, r0.wzyx, r0") == std::array<float, 4>{5, 5, 5, 5});
  CHECK(run("mad r0.xyz, r0.zxyw, r0.w, -r0") == std::array<float, 4>{11, 2, 5, 4});  // (3, 1, 2) * 4 - (1, 2, 3)
}
