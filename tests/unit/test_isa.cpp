#include <catch2/catch.hpp>

#include "vm/isa/isa.h"

using namespace hlslc::isa;

TEST_CASE("version tokens") {
  Version v{ShaderType::Pixel, 2, 0};
  CHECK(v.Token() == 0xFFFF0200u);
  CHECK(Version{ShaderType::Vertex, 1, 1}.Token() == 0xFFFE0101u);
  CHECK(Version::FromToken(0xFFFF0104u)->Name() == "ps_1_4");
  CHECK_FALSE(Version::FromToken(0x12345678u));
}

TEST_CASE("encode/decode round trip with the documented token layout") {
  Program p;
  p.version = {ShaderType::Pixel, 2, 0};
  Instruction dcl;
  dcl.op = Opcode::Dcl;
  dcl.hasDst = true;
  dcl.dst.type = RegType::Sampler;
  dcl.samplerType = SamplerType::Tex2D;
  p.code.push_back(dcl);
  Instruction mad;
  mad.op = Opcode::Mad;
  mad.hasDst = true;
  mad.dst.mask = 0x7;
  mad.dst.sat = true;
  Src a;
  a.type = RegType::Const;
  a.index = 3;
  a.swizzle = MakeSwizzle(3, 3, 3, 3);
  Src b;
  b.mod = SrcMod::Neg;
  mad.srcs = {a, b, a};
  p.code.push_back(mad);
  auto tokens = Encode(p);
  CHECK(tokens[0] == 0xFFFF0200u);
  CHECK(tokens[1] == 0x0200001Fu);  // dcl, length 2
  CHECK(tokens[2] == 0x90000000u);  // 2D sampler
  CHECK(tokens[3] == 0xA00F0800u);  // s0
  CHECK(tokens.back() == 0x0000FFFFu);
  DecodeError err;
  auto q = Decode(tokens, err);
  REQUIRE(q);
  CHECK(Disassemble(*q) == Disassemble(p));
  CHECK(Disassemble(p) == "    ps_2_0\n    dcl_2d s0\n    mad_sat r0.xyz, c3.w, -r0, c3.w\n");
}

TEST_CASE("decoder rejects malformed streams without reading out of bounds") {
  DecodeError err;
  std::vector<uint32_t> none;
  CHECK_FALSE(Decode(none, err));
  std::vector<uint32_t> noEnd = {0xFFFF0200u, 0x02000001u, 0x800F0800u};
  CHECK_FALSE(Decode(noEnd, err));
  std::vector<uint32_t> badOp = {0xFFFF0200u, 0x000000EEu, 0x0000FFFFu};
  CHECK_FALSE(Decode(badOp, err));
  CHECK(err.message.find("unknown opcode") != std::string::npos);
  std::vector<uint32_t> unbalanced = {0xFFFE0200u, 0x0000002Bu, 0x0000FFFFu};  // endif without if
  CHECK_FALSE(Decode(unbalanced, err));
  // random tokens never crash
  uint32_t x = 12345;
  for (int n = 0; n < 2000; ++n) {
    std::vector<uint32_t> t = {0xFFFF0200u};
    for (int k = 0; k < 8; ++k) {
      x = x * 1664525u + 1013904223u;
      t.push_back(x);
    }
    (void)Decode(t, err);
  }
}

TEST_CASE("slot costs come from the opcode table") {
  const OpInfo* nrm = FindOp(uint16_t(Opcode::Nrm));
  REQUIRE(nrm);
  CHECK(BaseSlotCost(*nrm, {ShaderType::Pixel, 2, 0}) == 3);
  const OpInfo* exp = FindOp(uint16_t(Opcode::Exp));
  CHECK(BaseSlotCost(*exp, {ShaderType::Vertex, 1, 1}) == 10);
  CHECK_FALSE(Available(*nrm, {ShaderType::Pixel, 1, 4}));
}
