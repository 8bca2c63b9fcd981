// Inputs that once crashed or ran away: deep nesting in the parser and in #if, long chains, floods of
// diagnostics. Each must end in a located diagnostic, never a crash.
#include <catch2/catch.hpp>

#include "compiler/driver/driver.h"

using namespace hlslc;

namespace {

struct Outcome {
  bool ok;
  std::vector<Diagnostic> diags;
  bool Has(int code) const {
    for (const Diagnostic& d : diags)
      if (d.code == code) return true;
    return false;
  }
};

Outcome CompilePs(const std::string& src, const std::string& target = "ps_2_0") {
  SourceManager sm;
  DiagEngine diags(sm);
  driver::CompileOptions o;
  o.file = "t.hlsl";
  o.target = target;
  driver::CompileResult r = driver::Compile(src, o, sm, diags);
  return {r.ok, diags.All()};
}

std::string Repeat(const std::string& s, size_t n) {
  std::string out;
  out.reserve(s.size() * n);
  for (size_t i = 0; i < n; ++i) out += s;
  return out;
}

const std::string kHead = "float4 main(float4 c : COLOR0) : COLOR {\n";

}  // namespace

TEST_CASE("10k nested parentheses end in X3095", "[limits]") {
  Outcome o = CompilePs(kHead + "return " + Repeat("(", 10000) + "c" + Repeat(")", 10000) + ";\n}\n");
  CHECK_FALSE(o.ok);
  REQUIRE(o.Has(3095));
  CHECK(o.diags.size() == 1);
  CHECK(o.diags[0].loc.line == 2);
}

TEST_CASE("nesting up to the limit still compiles", "[limits]") {
  Outcome o = CompilePs(kHead + "return " + Repeat("(", 200) + "c" + Repeat(")", 200) + ";\n}\n");
  CHECK(o.ok);
  Outcome chain = CompilePs(kHead + "float4 r = c;\nr = r" + Repeat(" + c", 500) + ";\nreturn r;\n}\n", "ps_3_0");
  CHECK(chain.ok);
}

TEST_CASE("100k nested blocks end in X3095", "[limits]") {
  Outcome o = CompilePs(kHead + Repeat("{", 100000) + Repeat("}", 100000) + "return c;\n}\n");
  CHECK_FALSE(o.ok);
  CHECK(o.Has(3095));
  CHECK(o.diags.size() == 1);
}

TEST_CASE("100k unary minus and a 30k-term sum end in X3095", "[limits]") {
  Outcome neg = CompilePs(kHead + "return " + Repeat("- ", 100000) + "c;\n}\n");
  CHECK_FALSE(neg.ok);
  CHECK(neg.Has(3095));
  Outcome sum = CompilePs(kHead + "return c" + Repeat(" + c", 30000) + ";\n}\n");
  CHECK_FALSE(sum.ok);
  CHECK(sum.Has(3095));
  Outcome casts = CompilePs(kHead + "return " + Repeat("(float4)", 5000) + "c;\n}\n");
  CHECK_FALSE(casts.ok);
  CHECK(casts.Has(3095));
  Outcome lists = CompilePs("static const float4 k = " + Repeat("{", 5000) + "1" + Repeat("}", 5000) + ";\n" + kHead +
                            "return c;\n}\n");
  CHECK_FALSE(lists.ok);
  CHECK(lists.Has(3095));
}

TEST_CASE("100k parentheses in #if end in X1511", "[limits]") {
  Outcome o = CompilePs("#if " + Repeat("(", 100000) + "1" + Repeat(")", 100000) + "\n#endif\n" + kHead + "return c;\n}\n");
  CHECK_FALSE(o.ok);
  REQUIRE(o.Has(1511));
  CHECK(o.diags.size() == 1);
  Outcome ok = CompilePs("#if " + Repeat("(", 100) + "1" + Repeat(")", 100) + "\n#endif\n" + kHead + "return c;\n}\n");
  CHECK(ok.ok);
}

TEST_CASE("a flood of errors stops after 50 with X9004", "[limits]") {
  std::string garbage;
  for (int i = 0; i < 20000; ++i) garbage += std::string(1, char(1 + i % 7)) + "$ @ ";
  Outcome o = CompilePs(garbage);
  CHECK_FALSE(o.ok);
  CHECK(o.diags.size() <= size_t(DiagEngine::kMaxErrors + 1));
  CHECK(o.Has(9004));
  for (const Diagnostic& d : o.diags)
    for (char c : d.message) CHECK((static_cast<unsigned char>(c) >= 0x20 || c == '\t'));
}

TEST_CASE("JSON escapes control bytes and invalid UTF-8", "[limits]") {
  CHECK(JsonEscape(std::string("a\0b", 3)) == "a\\u0000b");
  CHECK(JsonEscape("\xff\xfe") == "\\ufffd\\ufffd");
  CHECK(JsonEscape("caf\xc3\xa9") == "caf\xc3\xa9");           // valid UTF-8 stays
  CHECK(JsonEscape("\xc0\x80") == "\\ufffd\\ufffd");           // overlong NUL
  CHECK(JsonEscape("\xed\xa0\x80") == "\\ufffd\\ufffd\\ufffd");  // a UTF-16 surrogate
  CHECK(JsonEscape("\x1b[31m\"\\") == "\\u001b[31m\\\"\\\\");
}
