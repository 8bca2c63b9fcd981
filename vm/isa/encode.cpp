// Program -> D3D9 token stream.
//
//  instruction token  | 31 | 30 coissue | 29 | 28 predicated | 27..24 length (SM2+) | 23..16 control | 15..0 opcode |
//  destination token  | 31=1 | 30..28 type lo | 27..24 shift | 23..20 mods | 19..16 mask | 13 rel | 12..11 type hi | 10..0 reg |
//  source token       | 31=1 | 30..28 type lo | 27..24 srcmod | 23..16 swizzle | 13 rel | 12..11 type hi | 10..0 reg |
#include "vm/isa/isa.h"

#include <cstring>

namespace hlslc::isa {

namespace {

uint32_t TypeBits(RegType t) {
  auto v = uint32_t(t);
  return ((v & 7u) << 28) | ((v & 0x18u) << 8);
}

uint32_t EncodeDst(const Dst& d) {
  uint32_t mods = (d.sat ? 1u : 0u) | (d.pp ? 2u : 0u) | (d.centroid ? 4u : 0u);
  return 0x80000000u | TypeBits(d.type) | (uint32_t(d.shift & 0xF) << 24) | (mods << 20) |
         (uint32_t(d.mask & 0xF) << 16) | (d.index & 0x7FFu);
}

void EncodeSrc(const Src& s, bool sm2, std::vector<uint32_t>& out) {
  out.push_back(0x80000000u | TypeBits(s.type) | (uint32_t(s.mod) << 24) | (uint32_t(s.swizzle) << 16) |
                (s.relative ? 0x2000u : 0u) | (s.index & 0x7FFu));
  if (s.relative && sm2)
    out.push_back(0x80000000u | TypeBits(s.relType) | (uint32_t(s.relSwizzle) << 16) | (s.relIndex & 0x7FFu));
}

}  // namespace

std::vector<uint32_t> Encode(const Program& program) {
  const Version v = program.version;
  const bool sm2 = v.major >= 2;
  std::vector<uint32_t> out;
  out.push_back(v.Token());
  for (const auto& comment : program.comments) {
    out.push_back((uint32_t(comment.size()) << 16) | 0xFFFEu);
    out.insert(out.end(), comment.begin(), comment.end());
  }
  for (const Instruction& inst : program.code) {
    if (inst.op == Opcode::Phase) {
      out.push_back(0x0000FFFDu);
      continue;
    }
    size_t head = out.size();
    out.push_back(uint32_t(inst.op) | (uint32_t(inst.control) << 16) | (inst.predicated ? 0x10000000u : 0u) |
                  (inst.coissue ? 0x40000000u : 0u));
    if (inst.op == Opcode::Dcl) {
      if (inst.dst.type == RegType::Sampler)
        out.push_back(0x80000000u | (uint32_t(inst.samplerType) << 27));
      else
        out.push_back(0x80000000u | uint32_t(inst.usage) | (uint32_t(inst.usageIndex) << 16));
      out.push_back(EncodeDst(inst.dst));
    } else if (inst.op == Opcode::Def || inst.op == Opcode::Defi) {
      out.push_back(EncodeDst(inst.dst));
      out.insert(out.end(), inst.values.begin(), inst.values.end());
    } else if (inst.op == Opcode::Defb) {
      out.push_back(EncodeDst(inst.dst));
      out.push_back(inst.values[0]);
    } else {
      if (inst.hasDst) out.push_back(EncodeDst(inst.dst));
      if (inst.predicated) EncodeSrc(inst.predicate, sm2, out);
      for (const Src& s : inst.srcs) EncodeSrc(s, sm2, out);
    }
    if (sm2) out[head] |= uint32_t(out.size() - head - 1) << 24;
  }
  out.push_back(0x0000FFFFu);
  return out;
}

}  // namespace hlslc::isa
