// Large generated shaders compile (a crash and outcome check, not a timing: tests/bench/scaling_bench.cpp times
// them). Sizes are smaller under the sanitizers.
#include <catch2/catch.hpp>

#include <string>

#include "helpers.h"

namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr int kStatements = 5000;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr int kStatements = 5000;
#else
constexpr int kStatements = 20000;
#endif
#else
constexpr int kStatements = 20000;
#endif

std::string Dependent(int n, const char* semantic) {
  std::string s = "float4 c;\nfloat4 main() : " + std::string(semantic) + " {\n  float x0 = c.x;\n";
  for (int i = 1; i < n; ++i) s += "  float x" + std::to_string(i) + " = x" + std::to_string(i - 1) + " * 1.01 + c.y;\n";
  return s + "  return x" + std::to_string(n - 1) + ";\n}\n";
}

}  // namespace

TEST_CASE("a shader of many dependent statements compiles", "[scaling]") {
  // x0 = c.x (one mov to the output register's chain), then one mad per statement: n slots in ps_3_sw.
  auto c = test::CompileText(Dependent(kStatements, "COLOR"), "ps_3_sw", "main");
  INFO(c.diags.substr(0, 2000));
  REQUIRE(c.result.ok);
  REQUIRE(c.result.shaders.size() == 1);
  CHECK(c.result.shaders[0].slots.Total() == kStatements);
  CHECK(c.result.shaders[0].temps <= 2);
  // ps_3_0 has 512 slots: the same code, reported as too long (X5608), with its counts.
  auto d = test::CompileText(Dependent(kStatements, "COLOR"), "ps_3_0", "main");
  CHECK_FALSE(d.result.ok);
  CHECK(d.diags.find("X5608") != std::string::npos);
}

TEST_CASE("a shader of many independent values and many unused globals compiles", "[scaling]") {
  const int n = kStatements / 4;
  std::string s;
  for (int i = 0; i < kStatements; ++i) s += "float4 g" + std::to_string(i) + ";\n";
  s += "float4 main(float4 t : TEXCOORD0) : COLOR {\n";
  for (int i = 0; i < n; ++i) s += "  float y" + std::to_string(i) + " = t.x * " + std::to_string(i + 2) + ".5 + g0.x;\n";
  s += "  float r = 0;\n";
  for (int i = 0; i < n; ++i) s += "  r += y" + std::to_string(i) + ";\n";
  s += "  return r * g" + std::to_string(kStatements - 1) + ";\n}\n";
  auto c = test::CompileText(s, "ps_3_sw", "main");
  INFO(c.diags.substr(0, 2000));
  // Every y is live until the sums: n scalars packed four to a register, more than ps_3_sw's 32 (X4560), and the
  // shader is still produced with its counts.
  CHECK_FALSE(c.result.ok);
  CHECK(c.diags.find("X4560") != std::string::npos);
  REQUIRE(c.result.shaders.size() == 1);
  const auto& sh = c.result.shaders[0];
  CHECK(sh.temps == (n + 3) / 4);
  CHECK(sh.slots.Total() == 2 * n);         // n mad, n - 1 add (0 + y0 folds to y0, as fxc folds it), one mul
  // g0 and the last global (the other globals are unused), then the n literals packed four to a def
  CHECK(sh.usage.floatConsts == 2 + (n + 3) / 4);
}
