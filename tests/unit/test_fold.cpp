// Constant folding against the VM: an expression over a literal (folded by the compiler) and the same expression
// over a uniform (computed by the VM at run time) must give the same bits, for special values (signed zeros,
// infinities, NaN, denormals, the float range) and in profiles whose code differs (vs_1_1 has no pow, abs, lrp,
// cmp or nrm; pixel shaders have no slt/sge; pow-expand turns integer powers into multiplications).
#include <catch2/catch.hpp>

#include <cfloat>
#include <cmath>
#include <cstring>
#include <limits>

#include "helpers.h"
#include "vm/exec/machine.h"

using namespace hlslc;

namespace {

uint32_t Bits(float f) {
  uint32_t b;
  std::memcpy(&b, &f, sizeof b);
  return b;
}

// HLSL text whose value is exactly x (literals are parsed as double, then rounded to float: %.17g of the float
// is exact in double). inf and NaN come from operations on literals (which are exact: inf * 10, inf - inf).
std::string Literal(float x) {
  if (std::isnan(x)) return "(1e38 * 10.0 - 1e38 * 10.0)";
  if (std::isinf(x)) return x > 0 ? "(1e38 * 10.0)" : "(-1e38 * 10.0)";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", double(std::fabs(x)));
  std::string s = buf;
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return std::signbit(x) ? "(-" + s + ")" : s;
}

bool Vertex(const std::string& profile) { return profile[0] == 'v'; }

// Compiles `main` returning `expr` over the scalar x = `decl`.
vm::Program Compile(const std::string& profile, const std::string& decl, const std::string& expr) {
  std::string src = "float4 u : register(c0);\nfloat4 main() : " + std::string(Vertex(profile) ? "POSITION" : "COLOR") +
                    "\n{\n  float x = " + decl + ";\n  float r = " + expr + ";\n  return float4(r, 0, 0, 1);\n}\n";
  auto c = test::CompileText(src, profile, "main");
  INFO(src << c.diags);
  REQUIRE(c.result.ok);
  REQUIRE(c.result.shaders.size() == 1);
  std::string err;
  auto prog = vm::Load(c.result.shaders[0].tokens, err);
  INFO(err);
  REQUIRE(prog);
  return *prog;
}

// Runs it with c0.x = x: the value of component 0 of the output.
float Exec(const vm::Program& prog, const std::string& profile, float x) {
  vm::Constants k;
  k.f.assign(1, {x, 0, 0, 0});
  for (auto& [r, v] : prog.defs) {
    if (k.f.size() <= size_t(r)) k.f.resize(size_t(r) + 1);
    k.f[size_t(r)] = v;
  }
  vm::Machine m(prog);
  m.SetConstants(&k);
  REQUIRE(m.Run() == vm::ExecStatus::Ok);
  vm::File out = !Vertex(profile) ? vm::File::ColorOut : profile == "vs_3_0" ? vm::File::Output : vm::File::RastOut;
  return m.Reg(out, 0)[0][0];
}

float Run(const std::string& profile, const std::string& decl, const std::string& expr, float x) {
  return Exec(Compile(profile, decl, expr), profile, x);
}

const float kInf = std::numeric_limits<float>::infinity();

std::vector<float> SpecialValues() {
  volatile float inf = kInf;
  float nan = inf - inf;  // the NaN the folder's inf - inf gives
  return {0.0f, -0.0f, 1.0f, -1.0f, 2.0f, -2.5f, 0.75f, 3.5f, kInf, -kInf, nan, 1e-40f, -1e-40f, FLT_MIN, 1e-20f,
          -1e20f, FLT_MAX, -FLT_MAX, 1e30f, 0.1f};
}

const char* kExpressions[] = {
    // identities that are not exact for every input, and ones that are
    "x * 0", "0 * x", "x + 0", "0 + x", "x + (-0.0)", "x - 0", "x * 1", "x * 2", "x * -1", "-(-x)",
    "saturate(saturate(x))", "x - x", "x * x", "x * 0.5 + 0.25",
    // pow: integer exponents (pow-expand), odd exponents of negative bases, non-integer exponents
    "pow(x, 1)", "pow(x, 2)", "pow(x, 3)", "pow(x, 5)", "pow(x, 8)", "pow(x, 0.5)", "pow(2.0, x)",
    "pow(saturate(x), 3)", "pow(abs(x), 3)",
    // the scalar instructions and their special cases
    "1 / x", "rsqrt(x)", "exp2(x)", "log2(x)", "frac(x)", "abs(x)", "sqrt(x)",
    // comparisons and selects (slt/sge/cmp where they exist, rewritten where they do not)
    "min(x, 0)", "max(x, 0)", "min(0, x)", "max(-0.0, x)", "x < 1 ? 2 : 3", "x >= 0 ? x : -x", "step(0, x)",
    "lerp(x, 1, 0.5)", "lerp(1, 2, x)",
    // vector operations
    "normalize(float3(x, 1, 2)).x", "normalize(float3(x, x, x)).y", "normalize(float3(x, 0, 0)).x",
    "dot(float2(x, 1), float2(x, -0.0))", "dot(float3(x, -0.0, x), float3(-0.0, 1, 1))",
    "cross(float3(x, 1, 2), float3(3, x, 4)).z", "length(float3(x, 2, 0))",
};

}  // namespace

TEST_CASE("folded literal expressions compute the bits the VM computes at run time", "[fold]") {
  for (const char* profile : {"ps_2_0", "ps_3_0", "vs_1_1", "vs_2_0", "vs_3_0"}) {
    for (const char* expr : kExpressions) {
      vm::Program uniform = Compile(profile, "u.x", expr);
      for (float x : SpecialValues()) {
        float folded = Run(profile, Literal(x), expr, x);
        float runtime = Exec(uniform, profile, x);
        INFO(profile << ": " << expr << " with x = " << Literal(x) << ": folded " << folded << " (0x" << std::hex
                     << Bits(folded) << "), run time " << runtime << " (0x" << Bits(runtime) << ")");
        // NaN equals NaN (its sign and payload are not defined in D3D9 terms and differ with operand order and
        // the neg modifier); every other value, -0 and +0 included, bit for bit.
        // x + 0 folds to x as fxc folds it (const_fold.cpp): for x = -0 the run time keeps -0, the literal +0.
        bool zeroSignFree = x == 0.0f && (std::string(expr) == "x + 0" || std::string(expr) == "0 + x");
        if (std::isnan(folded) || std::isnan(runtime)) CHECK((std::isnan(folded) && std::isnan(runtime)));
        else if (zeroSignFree) CHECK(folded == runtime);
        else CHECK(Bits(folded) == Bits(runtime));
      }
    }
  }
}

TEST_CASE("pow is |x|^n for negative bases, expanded or not", "[fold]") {
  // pow(x, 3) expands to multiplications of |x| (the pow instruction computes |x|^y); the literal folds the same.
  for (const char* profile : {"ps_2_0", "vs_1_1", "vs_3_0"}) {
    CHECK(Run(profile, "u.x", "pow(x, 3)", -2.0f) == 8.0f);
    CHECK(Run(profile, "-2.0", "pow(x, 3)", -2.0f) == 8.0f);
    CHECK(Run(profile, "u.x", "pow(x, 3.5)", -4.0f) == Approx(128.0f));
  }
}

TEST_CASE("identities fold only where they are exact", "[fold]") {
  // x * 0 is NaN for x = inf and -0 for negative x at run time; the compiler must not replace it by 0.
  CHECK(std::isnan(Run("ps_2_0", "u.x", "x * 0", kInf)));
  CHECK(Bits(Run("ps_2_0", "u.x", "x * 0", -3.0f)) == Bits(-0.0f));
  CHECK(Bits(Run("ps_2_0", "u.x", "x + (-0.0)", -0.0f)) == Bits(-0.0f));
  // x + 0 folds as fxc folds it, exact up to the sign of zero: -0 stays -0 (unfolded it would be +0).
  CHECK(Bits(Run("ps_2_0", "u.x", "x + 0", -0.0f)) == Bits(-0.0f));
  CHECK(Bits(Run("ps_2_0", "u.x", "x + 0", 2.5f)) == Bits(2.5f));
  // x * 1, x + (-0) and x + 0 leave no instruction.
  for (const char* body : {"u * 1 + (-0.0)", "u + 0", "0 + u * 1"}) {
    auto c = test::CompileText(std::string("float4 u;\nfloat4 main() : COLOR { return ") + body + "; }\n", "ps_2_0", "main");
    REQUIRE(c.result.ok);
    CHECK(c.result.shaders[0].slots.Total() == 1);  // mov oC0, c0
  }
}
