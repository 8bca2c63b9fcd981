// The loader and the assembler reject what the machine cannot run (found by tests/fuzz): registers used where
// their file has no storage, declarations of non-input registers, register numbers beyond the token's 11 bits,
// co-issue outside ps_1_x arithmetic.
#include <catch2/catch.hpp>

#include "vm/exec/machine.h"
#include "vm/isa/assemble.h"

using namespace hlslc;

namespace {

// Assembles and loads; returns the loader's error ("" when it loads).
std::string LoadError(const std::string& text) {
  isa::AsmError ae;
  auto prog = isa::Assemble(text, ae);
  INFO(ae.message << " at line " << ae.line);
  REQUIRE(prog);
  auto tokens = isa::Encode(*prog);
  std::string err;
  auto p = vm::Load(tokens, err);
  return p ? std::string() : err;
}

std::string AsmError(const std::string& text) {
  isa::AsmError ae;
  auto prog = isa::Assemble(text, ae);
  return prog ? std::string() : ae.message;
}

}  // namespace

TEST_CASE("the loader rejects registers that have no storage as sources", "[vm][load]") {
  CHECK(LoadError("ps_2_0\ndcl_2d s0\nadd r0, s0, c0\nmov oC0, r0\n").find("cannot read s0") != std::string::npos);
  CHECK(LoadError("vs_2_0\nmov r0, l3\nmov oPos, r0\n").find("cannot read l3") != std::string::npos);
  CHECK(LoadError("ps_2_0\ndcl t0\ndcl_2d s0\ntexld r0, t0, s0\nmov oC0, r0\n").empty());
  CHECK(LoadError("vs_2_0\ncall l1\nmov oPos, c0\nret\nlabel l1\nret\n").empty());
}

TEST_CASE("the loader accepts dcl only for inputs, outputs, samplers and vPos/vFace", "[vm][load]") {
  // the decoder rejects it first (a dcl of c#/b#/... has no listing form that assembles back to it: fuzz_asm)
  CHECK(LoadError("ps_3_0\ndcl_texcoord0 c247\nmov oC0, c0\n").find("register type 2 cannot be declared in ps_3_0") !=
        std::string::npos);
  CHECK(LoadError("ps_2_0\ndcl_texcoord b0.w\nmov oC0, c0\n").find("cannot be declared") != std::string::npos);
  CHECK(LoadError("ps_3_0\ndcl_texcoord0 v0\ndcl vPos.xy\nmov oC0, v0\n").empty());
  CHECK(LoadError("vs_3_0\ndcl_position v0\ndcl_position o0\nmov o0, v0\n").empty());
}

TEST_CASE("the assembler rejects register numbers beyond 2047 and misplaced co-issue", "[isa][asm]") {
  CHECK(!AsmError("vs_3_0\ndcl_position c2444444444444\n").empty());
  CHECK(!AsmError("vs_2_0\nmov r0, c2048\nmov oPos, r0\n").empty());
  CHECK(AsmError("vs_2_0\nmov r0, c255\nmov oPos, r0\n").empty());
  CHECK(AsmError("ps_2_0\n+def c0, 1, 1, 1, 1\nmov oC0, c0\n").find("co-issue") != std::string::npos);
  CHECK(AsmError("ps_2_0\nmov r0, c0\n+mov r0.w, c1\nmov oC0, r0\n").find("co-issue") != std::string::npos);
  CHECK(AsmError("ps_1_1\nmov r0.rgb, v0\n+mov r0.a, v1\n").empty());
}

TEST_CASE("the assembler rejects an instruction on the version's line", "[isa][asm]") {
  // `vs_2_0 bogus r0` assembled as an empty vs_2_0 (the rest of the line dropped silently)
  CHECK(AsmError("vs_2_0 bogus r0\nmov oPos, v0\n").find("after the version") != std::string::npos);
  CHECK(AsmError("ps_2_0 mov oC0, c0\n").find("one instruction a line") != std::string::npos);
  CHECK(AsmError("vs_2_0   \nmov oPos, v0\n").empty());
  CHECK(AsmError("vs_2_0 // a comment\nmov oPos, v0\n").empty());
}

TEST_CASE("the assembler takes a comparison suffix only on if, break and setp", "[isa][asm]") {
  // found by fuzz_asm: `mad_gt` assembled with the comparison in the token's control field, which the
  // disassembly does not show, so asm -> disasm -> asm changed the bytes
  CHECK(AsmError("ps_3_0\nmad_gt r0, c0, c0, c0\nmov oC0, r0\n").find("takes no comparison") != std::string::npos);
  CHECK(AsmError("ps_3_0\nmov_pp_eq r0, c0\nmov oC0, r0\n").find("takes no comparison") != std::string::npos);
  CHECK(AsmError("ps_3_0\ndef c0, 1, 1, 1, 1\nif_gt c0.x, c0.y\nmov r0, c0\nendif\nmov oC0, c0\n").empty());
  CHECK(AsmError("ps_3_0\ndef c0, 1, 1, 1, 1\nrep i0\nbreak_le c0.x, c0.y\nendrep\nmov oC0, c0\n").empty());
  CHECK(AsmError("ps_3_0\ndef c0, 1, 1, 1, 1\nsetp_ne p0, c0, c0\nmov oC0, c0\n").empty());
}
