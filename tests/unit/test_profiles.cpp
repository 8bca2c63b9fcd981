// Profiles as data and the checker: every value has a source, and every limit of every profile holds exactly at
// the boundary: at the limit fits, one more does not, with the right code and numbers.
#include <catch2/catch.hpp>
#include <fmt/format.h>

#include "profiles/check.h"
#include "vm/isa/assemble.h"

using namespace hlslc;

namespace {

profiles::CheckResult CheckAsm(const std::string& text, const profiles::Profile& p) {
  isa::AsmError e;
  auto prog = isa::Assemble(text, e);
  INFO(e.message << " line " << e.line << "\n" << text.substr(0, 200));
  REQUIRE(prog);
  return profiles::Check(*prog, p);
}

bool Has(const profiles::CheckResult& r, int code, const std::string& text) {
  for (const auto& v : r.violations)
    if (v.code == code && v.message.find(text) != std::string::npos) return true;
  return false;
}

// The version line of a profile's bytecode: 2_x-family profiles (2_a, 2_b, 2_x, 2_sw) encode as version 2.1.
std::string Header(const profiles::Profile& p) {
  return fmt::format("{}_{}_{}\n", p.IsPixel() ? "ps" : "vs", p.major, p.major == 2 && p.tokenMinor ? "x" : std::to_string(p.minor));
}

std::string Repeat(const std::string& line, int n) {
  std::string s;
  for (int i = 0; i < n; ++i) s += line + "\n";
  return s;
}

}  // namespace

TEST_CASE("every profile has every field, each with a source") {
  REQUIRE(profiles::AllProfiles().size() == 18);
  for (const auto& p : profiles::AllProfiles()) {
    auto fields = profiles::Fields(p);
    CHECK(fields.size() == 32);
    for (auto& [name, value] : fields) {
      INFO(p.name << "." << name);
      CHECK_FALSE(profiles::Source(p.name, name).empty());
    }
  }
  CHECK(profiles::FindProfile("ps_2_0")->arithSlots == 64);
  CHECK(profiles::FindProfile("ps_2_0")->texSlots == 32);
  CHECK(profiles::FindProfile("ps_1_4")->phases == 2);
  CHECK(profiles::FindProfile("vs_3_sw")->slots == -1);
}

TEST_CASE("instruction slots: at the limit fits, one more does not") {
  for (const auto& p : profiles::AllProfiles()) {
    if (p.slots < 0) continue;
    INFO(p.name);
    std::string h = Header(p);
    const char* arith = p.IsPixel() && p.major == 1 ? "add r0, r0, r0" : "add r0, r0, r0";
    if (p.phases == 2) {
      auto fits = CheckAsm(h + Repeat(arith, p.arithSlots), p);
      CHECK(fits.Fits());
      auto over = CheckAsm(h + Repeat(arith, p.arithSlots + 1), p);
      CHECK(Has(over, 5608, fmt::format("phase 1 ({}). Max. allowed by the target ({}) is {}", p.arithSlots + 1, p.name, p.arithSlots)));
      auto phase2 = CheckAsm(h + Repeat(arith, p.arithSlots) + "phase\n" + Repeat(arith, p.arithSlots), p);
      CHECK(phase2.Fits());
      continue;
    }
    int limit = p.arithSlots > 0 ? p.arithSlots : p.slots;
    auto fits = CheckAsm(h + Repeat(arith, limit), p);
    CHECK(fits.Fits());
    CHECK(fits.usage.arithmetic == limit);
    auto over = CheckAsm(h + Repeat(arith, limit + 1), p);
    std::string what = p.arithSlots > 0 ? "arithmetic instruction slots" : "instruction slots";
    CHECK(Has(over, 5608, fmt::format("too many {} ({}). Max. allowed by the target ({}) is {}.", what, limit + 1, p.name, limit)));
  }
}

TEST_CASE("texture slots of the split profiles") {
  for (const char* name : {"ps_2_0", "ps_1_1", "ps_1_3"}) {
    const auto& p = *profiles::FindProfile(name);
    INFO(name);
    std::string h = Header(p);
    // texkill uses a texture slot without writing a register (rewriting a texld destination is a dependent read)
    std::string tex = p.major == 1 ? "tex t0" : "texkill t0";
    std::string dcl = p.major == 1 ? "" : "dcl t0\n";
    CHECK(CheckAsm(h + dcl + Repeat(tex, p.texSlots), p).Fits());
    auto over = CheckAsm(h + dcl + Repeat(tex, p.texSlots + 1), p);
    CHECK(Has(over, 5609, fmt::format("({}). Max. allowed by the target ({}) is {}.", p.texSlots + 1, p.name, p.texSlots)));
  }
}

TEST_CASE("temporary, constant, input and sampler registers at the boundary") {
  for (const auto& p : profiles::AllProfiles()) {
    INFO(p.name);
    std::string h = Header(p);
    auto reg = [&](const std::string& body) { return CheckAsm(h + body, p); };
    // temporaries
    CHECK(reg(fmt::format("mov r{}, r0\n", p.temps - 1)).Fits());
    if (p.temps < 2048)
      CHECK(Has(reg(fmt::format("mov r{}, r0\n", p.temps)), 4560, fmt::format("({}). Max. allowed by the target ({}) is {}.", p.temps + 1, p.name, p.temps)));
    // float constants
    if (p.floatConsts < 8192) {
      CHECK(reg(fmt::format("mov r0, c{}\n", p.floatConsts - 1)).Fits());
      CHECK(Has(reg(fmt::format("mov r0, c{}\n", p.floatConsts)), 4559,
                fmt::format("constant registers ({}). Max. allowed by the target ({}) is {}.", p.floatConsts + 1, p.name, p.floatConsts)));
    }
    // inputs
    if (!(p.IsPixel() && p.major == 3)) {
      CHECK(reg(fmt::format("mov r0, v{}\n", p.inputs - 1)).Fits());
      CHECK(Has(reg(fmt::format("mov r0, v{}\n", p.inputs)), 4561, fmt::format("input registers ({})", p.inputs + 1)));
    }
    // samplers
    if (p.IsPixel() && p.major >= 2) {
      CHECK(reg(fmt::format("dcl_2d s{}\n", p.samplers - 1)).Fits());
      CHECK(Has(reg(fmt::format("dcl_2d s{}\n", p.samplers)), 4561, fmt::format("samplers ({})", p.samplers + 1)));
    }
  }
}

TEST_CASE("read ports, swizzles, modifiers, dependent reads, availability") {
  const auto& vs11 = *profiles::FindProfile("vs_1_1");
  CHECK(CheckAsm("vs_1_1\nadd r0, c0, c0\n", vs11).Fits());
  CHECK(Has(CheckAsm("vs_1_1\nadd r0, c0, c1\n", vs11), 4562, "2 different constant registers"));
  CHECK(Has(CheckAsm("vs_1_1\nadd r0, v0, v1\n", vs11), 4562, "2 different input registers"));
  const auto& ps20 = *profiles::FindProfile("ps_2_0");
  CHECK(CheckAsm("ps_2_0\nmad r0, c0, r1, c1\n", ps20).Fits());
  CHECK(Has(CheckAsm("ps_2_0\nmad r0, c0, c1, c2\n", ps20), 4562, "3 different constant registers"));
  CHECK(CheckAsm("ps_2_0\nadd r0, r1.yzxw, r2.wzyx\n", ps20).Fits());
  CHECK(Has(CheckAsm("ps_2_0\nadd r0, r1.yxzw, r2\n", ps20), 4565, "swizzle"));
  CHECK(CheckAsm("ps_2_a\nadd r0, r1.yxzw, r2\n", *profiles::FindProfile("ps_2_a")).Fits());
  CHECK(Has(CheckAsm("ps_2_0\nmov_x2 r0, r1\n", ps20), 4566, "result shift"));
  CHECK(Has(CheckAsm("ps_2_0\nmov r0, r1_bx2\n", ps20), 4566, "ps_1_x"));
  CHECK(Has(CheckAsm("ps_2_0\nmov_sat oC0, r0\n", ps20), 4566, "oC#"));
  std::string chain = "ps_2_0\ndcl t0\ndcl_2d s0\ntexld r0, t0, s0\ntexld r1, r0, s0\ntexld r2, r1, s0\ntexld r3, r2, s0\n";
  auto third = CheckAsm(chain, ps20);
  CHECK(third.Fits());
  CHECK(third.usage.dependentReadOrder == 3);
  CHECK(Has(CheckAsm(chain + "texld r4, r3, s0\n", ps20), 4563, "order 4. Max. allowed by the target (ps_2_0) is 3."));
  // Per component, by what was last written (docs/isa-and-profiles.md "Dependent reads"): a coordinate computed
  // into a register that held a first-order result in components the read does not use stays first order; the
  // components a read uses count (a cube coordinate reads .z too); a full clean write clears a register.
  const std::string reuse = "ps_2_0\ndcl t0\ndcl_2d s0\ndcl_cube s1\ntexld r0, t0, s0\nadd r1.xy, t0, r0\n"
                            "texld r1, r1, s0\nadd r1.xy, t0, c0\n";
  auto flat = CheckAsm(reuse + "texld r2, r1, s0\n", ps20);
  CHECK(flat.Fits());
  CHECK(flat.usage.dependentReadOrder == 1);
  CHECK(CheckAsm(reuse + "texld r2, r1, s1\n", ps20).usage.dependentReadOrder == 2);
  CHECK(CheckAsm(reuse + "mov r1, c1\ntexld r2, r1, s1\n", ps20).usage.dependentReadOrder == 1);
  // a component-wise instruction carries the order of the component it reads; dp3 reads three
  const std::string one = "ps_2_0\ndcl t0\ndcl_2d s0\ntexld r0, t0, s0\nadd r1.xy, t0, r0\ntexld r1, r1, s0\n";
  CHECK(CheckAsm(one + "mov r2.xy, t0\nmov r2.zw, r1\ntexld r3, r2, s0\n", ps20).usage.dependentReadOrder == 1);
  CHECK(CheckAsm(one + "mov r2.xy, t0\nmov r2.zw, r1\ndp3 r2.x, r2, c0\ntexld r3, r2, s0\n", ps20).usage.dependentReadOrder == 2);
  CHECK(CheckAsm(one + "mov r2, t0\nmov r2.y, r1.z\ntexld r3, r2, s0\n", ps20).usage.dependentReadOrder == 2);
  // rewriting a texld's destination: first order at least ("dst was previously written")
  CHECK(CheckAsm("ps_2_0\ndcl t0\ndcl_2d s0\nmov r0, c0\ntexld r0, t0, s0\n", ps20).usage.dependentReadOrder == 1);
  std::string chain2x = "ps_2_x" + chain.substr(6);
  CHECK(CheckAsm(chain2x + "texld r4, r3, s0\n", *profiles::FindProfile("ps_2_b")).Fits());
  CHECK(Has(CheckAsm("ps_2_x\nsetp_gt p0, r0, r1\n", *profiles::FindProfile("ps_2_b")), 4532, "no predication"));
  CHECK(CheckAsm("ps_2_x\nsetp_gt p0, r0, r1\n", *profiles::FindProfile("ps_2_a")).Fits());
  CHECK(Has(CheckAsm("ps_2_x\ndsx r0, r1\n", *profiles::FindProfile("ps_2_b")), 4532, "no gradient"));
  CHECK(Has(CheckAsm("ps_1_1\nmov r0, r1.yzxw\n", *profiles::FindProfile("ps_1_1")), 4565, "identity or replicate"));
  // ps_1_2/1_3 count cmp and dp4 as two slots
  auto cmp = CheckAsm("ps_1_2\ncmp r0, r0, r1, r0\n", *profiles::FindProfile("ps_1_2"));
  CHECK(cmp.usage.arithmetic == 2);
  // ps_3_0: texldb costs 6, a cube texld 4
  auto ps30 = CheckAsm("ps_3_0\ndcl_texcoord v0\ndcl_cube s0\ndcl_2d s1\ntexldb r0, v0, s1\ntexld r1, v0, s0\n", *profiles::FindProfile("ps_3_0"));
  CHECK(ps30.usage.texture == 10);
  // loops nested deeper than the profile allows
  std::string nest = "vs_2_0\ndefi i0, 2, 0, 0, 0\n" + Repeat("rep i0", 5) + Repeat("endrep", 5);
  CHECK(Has(CheckAsm(nest, *profiles::FindProfile("vs_2_0")), 4564, "loops nested 2 deep. Max. allowed by the target (vs_2_0) is 1."));
  std::string nest3 = "vs_3_0\ndefi i0, 2, 0, 0, 0\n" + Repeat("rep i0", 5) + Repeat("endrep", 5);
  CHECK(Has(CheckAsm(nest3, *profiles::FindProfile("vs_3_0")), 4564, "loops nested 5 deep. Max. allowed by the target (vs_3_0) is 4."));
  // if b# nesting (ps_3_0: 24), the vs_2_0 static flow count (16), break_comp needing a free dynamic level
  std::string ifs = "ps_3_0\n" + Repeat("if b0", 25) + Repeat("endif", 25);
  CHECK(Has(CheckAsm(ifs, *profiles::FindProfile("ps_3_0")), 4564, "static if (if b#) nested 25 deep. Max. allowed by the target (ps_3_0) is 24."));
  std::string count = "vs_2_0\n" + Repeat("if b0\nendif", 17);
  auto counted = CheckAsm(count, *profiles::FindProfile("vs_2_0"));
  CHECK(counted.usage.staticFlowCount == 17);
  CHECK(Has(counted, 4564, "17 static flow-control instructions. Max. allowed by the target (vs_2_0) is 16."));
  std::string brk = "vs_3_0\ndefi i0, 2, 0, 0, 0\nrep i0\n" + Repeat("if_gt r0.x, r1.x", 24) + "break_gt r0.x, r1.x\n" +
                    Repeat("endif", 24) + "endrep\n";
  CHECK(Has(CheckAsm(brk, *profiles::FindProfile("vs_3_0")), 4564, "dynamic flow control nested 25 deep (break_comp needs a level)"));
}

TEST_CASE("caps files describe real cards and change the limits") {
  std::string err;
  auto r9700 = profiles::LoadCaps(std::string(HLSLC_SOURCE_DIR) + "/profiles/caps/ati_radeon_9700.toml", err);
  REQUIRE(r9700);
  CHECK_FALSE(profiles::ApplyCaps(*profiles::FindProfile("ps_2_a"), *r9700));
  CHECK_FALSE(profiles::ApplyCaps(*profiles::FindProfile("ps_3_0"), *r9700));
  CHECK(profiles::ApplyCaps(*profiles::FindProfile("ps_2_0"), *r9700));
  auto nv35 = profiles::LoadCaps(std::string(HLSLC_SOURCE_DIR) + "/profiles/caps/nvidia_geforce_fx_5900.toml", err);
  REQUIRE(nv35);
  auto ps2x = profiles::ApplyCaps(*profiles::FindProfile("ps_2_x"), *nv35);
  REQUIRE(ps2x);
  CHECK(ps2x->slots == 512);
  CHECK(ps2x->temps == 22);
  CHECK(ps2x->arbitrarySwizzle);
  CHECK(profiles::ApplyCaps(*profiles::FindProfile("ps_2_a"), *nv35));
  CHECK_FALSE(profiles::ApplyCaps(*profiles::FindProfile("ps_2_b"), *nv35));
  auto x800 = profiles::LoadCaps(std::string(HLSLC_SOURCE_DIR) + "/profiles/caps/ati_radeon_x800.toml", err);
  REQUIRE(x800);
  CHECK(profiles::ApplyCaps(*profiles::FindProfile("ps_2_b"), *x800));
  auto nv40 = profiles::LoadCaps(std::string(HLSLC_SOURCE_DIR) + "/profiles/caps/nvidia_geforce_6800.toml", err);
  REQUIRE(nv40);
  CHECK(profiles::ApplyCaps(*profiles::FindProfile("ps_3_0"), *nv40));
  CHECK(profiles::ApplyCaps(*profiles::FindProfile("vs_3_0"), *nv40)->slots == 512);
  CHECK_FALSE(profiles::LoadCaps("/nonexistent.toml", err));
}

TEST_CASE("ps_1_1-1_3 write masks and co-issued pairs") {
  const auto& p = *profiles::FindProfile("ps_1_1");
  CHECK(CheckAsm("ps_1_1\nmov r0.xyz, c0\n+mov r0.w, c1\n", p).Fits());
  CHECK(CheckAsm("ps_1_1\nmov r0.xyz, c0\n+mov r0.w, c1\n", p).usage.arithmetic == 1);
  CHECK(Has(CheckAsm("ps_1_1\nmov r0.xy, c0\n", p), 4565, "write mask"));
  CHECK(CheckAsm("ps_1_4\nmov r0.xy, c0\n", *profiles::FindProfile("ps_1_4")).Fits());
}
