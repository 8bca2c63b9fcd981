#include <catch2/catch.hpp>

#include "compiler/pp/preprocessor.h"

using namespace hlslc;

static std::string Pre(const std::string& src, std::map<std::string, std::string> files = {}, std::string* diagText = nullptr) {
  SourceManager sm;
  DiagEngine d(sm);
  PreprocessOptions o;
  o.readFile = [files](const std::string& p) -> std::optional<std::string> {
    auto it = files.find(p);
    if (it == files.end()) return std::nullopt;
    return it->second;
  };
  Preprocessor pp(sm, d, o);
  auto toks = pp.Run("main.hlsl", src);
  std::string s;
  for (const Token& t : toks)
    if (t.kind != TokenKind::End) s += (s.empty() ? "" : " ") + t.text;
  if (diagText) *diagText = d.FormatAll(DiagFormat::Fxc, false);
  return s;
}

TEST_CASE("object and function-like macros expand") {
  CHECK(Pre("#define N 4\nfloat a = N;") == "float a = 4 ;");
  CHECK(Pre("#define SQ(x) ((x)*(x))\nSQ(a+1)") == "( ( a + 1 ) * ( a + 1 ) )");
  CHECK(Pre("#define CAT(a,b) a##b\nCAT(float,4)") == "float4");
  CHECK(Pre("#define S(x) #x\nS(hi)") == "\"hi\"");
  CHECK(Pre("#define A 1\n#undef A\nA") == "A");
}

TEST_CASE("conditionals and defined()") {
  CHECK(Pre("#define X\n#if defined(X) && !defined(Y)\nyes\n#else\nno\n#endif") == "yes");
  CHECK(Pre("#if 2 * 3 == 6\na\n#elif 1\nb\n#endif") == "a");
  CHECK(Pre("#ifdef Q\na\n#elif 0\nb\n#else\nc\n#endif") == "c");
  CHECK(Pre("#ifndef Q\na\n#endif") == "a");
}

TEST_CASE("includes resolve relative to the including file") {
  CHECK(Pre("#include \"inc/a.h\"\nx", {{"inc/a.h", "#include \"b.h\"\nA"}, {"inc/b.h", "B"}}) == "B A x");
}

TEST_CASE("include cycles and runaway expansion are diagnosed, not hung on") {
  std::string d;
  Pre("#include \"main.hlsl\"\n", {{"main.hlsl", "#include \"main.hlsl\"\n"}}, &d);
  CHECK(d.find("X1508") != std::string::npos);
  Pre("#define A B\n#define B A\nA", {}, &d);
  CHECK(d.empty());  // self-reference stops, as in C
}

TEST_CASE("#line renames and renumbers") {
  SourceManager sm;
  DiagEngine d(sm);
  Preprocessor pp(sm, d, {});
  auto toks = pp.Run("a.hlsl", "#line 40 \"b.hlsl\"\nx\n");
  REQUIRE(toks.size() == 2);
  CHECK(toks[0].loc.line == 40);
  CHECK(sm.Name(toks[0].loc.file) == "b.hlsl");
}
