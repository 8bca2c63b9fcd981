// D3D9 token stream -> Program, with structural validation. Every read is bounds-checked against the span.
#include <fmt/format.h>

#include "vm/isa/isa.h"

namespace hlslc::isa {

namespace {

struct Reader {
  std::span<const uint32_t> tokens;
  size_t pos = 0;
  DecodeError& error;
  bool Fail(size_t at, std::string msg) {
    error.tokenOffset = at;
    error.message = std::move(msg);
    return false;
  }
  bool Next(uint32_t& t, size_t limit) {
    if (pos >= limit || pos >= tokens.size()) return Fail(pos, "truncated instruction: token stream ends inside it");
    t = tokens[pos++];
    return true;
  }
};

RegType DecodeType(uint32_t t) { return RegType(((t >> 28) & 7u) | ((t >> 8) & 0x18u)); }

bool RegTypeAllowed(RegType t, Version v, bool isDst) {
  auto n = uint32_t(t);
  if (n > 19) return false;
  bool vs = !v.IsPixel();
  switch (t) {
    case RegType::Temp: return true;
    case RegType::Input: return !isDst || (v.IsPixel() && v.major == 1);
    case RegType::Const: return !isDst;
    case RegType::Addr: return vs ? v.major >= 1 : (!isDst || v.major == 1);  // a0 in vs, t# in ps
    case RegType::RastOut:
    case RegType::AttrOut: return vs && isDst && v.major < 3;
    case RegType::TexCrdOut: return vs && isDst;
    case RegType::ConstInt:
    case RegType::ConstBool: return v.major >= 2 && !isDst;
    case RegType::ColorOut:
    case RegType::DepthOut: return !vs && v.major >= 2 && isDst;
    case RegType::Sampler: return !isDst && (v.IsPixel() ? v.major >= 2 : v.major >= 3);
    case RegType::Const2:
    case RegType::Const3:
    case RegType::Const4: return !isDst;
    case RegType::Loop: return !isDst && v.major >= 2;
    case RegType::TempFloat16: return false;
    case RegType::MiscType: return !isDst && v.IsPixel() && v.major >= 3;
    case RegType::Label: return !isDst && v.major >= 2;
    case RegType::Predicate: return v.major >= 3 || (v.major == 2 && v.minor >= 1);
  }
  return false;
}

bool ReadDst(Reader& r, size_t limit, Version v, Dst& d, bool allowAnyType) {
  size_t at = r.pos;
  uint32_t t;
  if (!r.Next(t, limit)) return false;
  if (!(t & 0x80000000u)) return r.Fail(at, "destination parameter token lacks bit 31");
  d.type = DecodeType(t);
  d.index = uint16_t(t & 0x7FFu);
  d.mask = uint8_t((t >> 16) & 0xF);
  uint32_t mods = (t >> 20) & 0xF;
  d.sat = mods & 1;
  d.pp = mods & 2;
  d.centroid = mods & 4;
  int shift = int((t >> 24) & 0xF);
  d.shift = int8_t(shift >= 8 ? shift - 16 : shift);
  if (!allowAnyType && !RegTypeAllowed(d.type, v, true))
    return r.Fail(at, fmt::format("register type {} cannot be written in {}", uint32_t(d.type), v.Name()));
  if (d.mask == 0 && !allowAnyType) return r.Fail(at, "destination write mask is empty");
  return true;
}

bool ReadSrc(Reader& r, size_t limit, Version v, Src& s) {
  size_t at = r.pos;
  uint32_t t;
  if (!r.Next(t, limit)) return false;
  if (!(t & 0x80000000u)) return r.Fail(at, "source parameter token lacks bit 31");
  s.type = DecodeType(t);
  s.index = uint16_t(t & 0x7FFu);
  s.swizzle = uint8_t((t >> 16) & 0xFF);
  uint32_t mod = (t >> 24) & 0xF;
  if (mod > 13) return r.Fail(at, fmt::format("unknown source modifier {}", mod));
  s.mod = SrcMod(mod);
  s.relative = t & 0x2000u;
  if (!RegTypeAllowed(s.type, v, false))
    return r.Fail(at, fmt::format("register type {} cannot be read in {}", uint32_t(s.type), v.Name()));
  if (s.relative && v.major >= 2) {
    size_t relAt = r.pos;
    uint32_t rel;
    if (!r.Next(rel, limit)) return false;
    s.relType = DecodeType(rel);
    s.relIndex = uint16_t(rel & 0x7FFu);
    s.relSwizzle = uint8_t((rel >> 16) & 0xFF);
    if (s.relType != RegType::Addr && s.relType != RegType::Loop)
      return r.Fail(relAt, "relative addressing register must be a0 or aL");
  }
  return true;
}

}  // namespace

std::optional<Program> Decode(std::span<const uint32_t> tokens, DecodeError& error) {
  Reader r{tokens, 0, error};
  Program p;
  if (tokens.empty()) {
    r.Fail(0, "empty token stream: no version token");
    return std::nullopt;
  }
  auto version = Version::FromToken(tokens[0]);
  if (!version) {
    r.Fail(0, fmt::format("invalid version token 0x{:08x}", tokens[0]));
    return std::nullopt;
  }
  p.version = *version;
  const Version v = *version;
  r.pos = 1;
  int depth = 0;
  bool ended = false;
  while (r.pos < tokens.size()) {
    size_t at = r.pos;
    uint32_t tok = tokens[r.pos++];
    uint16_t code = uint16_t(tok & 0xFFFF);
    if (code == 0xFFFF) {
      ended = true;
      break;
    }
    if (code == 0xFFFE) {
      uint32_t len = (tok >> 16) & 0x7FFF;
      if (len > tokens.size() - r.pos) {
        r.Fail(at, "comment block runs past the end of the stream");
        return std::nullopt;
      }
      p.comments.emplace_back(tokens.begin() + long(r.pos), tokens.begin() + long(r.pos + len));
      r.pos += len;
      continue;
    }
    if (code == 0xFFFD) {
      if (!(v.IsPixel() && v.major == 1 && v.minor == 4)) {
        r.Fail(at, "phase is only valid in ps_1_4");
        return std::nullopt;
      }
      Instruction inst;
      inst.op = Opcode::Phase;
      p.code.push_back(inst);
      continue;
    }
    const OpInfo* info = FindOp(code);
    if (!info) {
      r.Fail(at, fmt::format("unknown opcode {}", code));
      return std::nullopt;
    }
    if (!Available(*info, v)) {
      r.Fail(at, fmt::format("'{}' is not available in {}", info->mnemonic, v.Name()));
      return std::nullopt;
    }
    size_t limit = tokens.size();
    if (v.major >= 2) {
      uint32_t len = (tok >> 24) & 0xF;
      if (len > tokens.size() - r.pos) {
        r.Fail(at, "instruction length runs past the end of the stream");
        return std::nullopt;
      }
      limit = r.pos + len;
    }
    Instruction inst;
    inst.tokenOffset = uint32_t(at);
    inst.op = info->op;
    inst.control = uint8_t((tok >> 16) & 0xFF);
    inst.predicated = tok & 0x10000000u;
    inst.coissue = tok & 0x40000000u;
    bool ok = true;
    if (inst.op == Opcode::Dcl) {
      uint32_t dt;
      ok = r.Next(dt, limit);
      if (ok) {
        inst.hasDst = true;
        ok = ReadDst(r, limit, v, inst.dst, true);
        // Only inputs (v#, ps t#), samplers, vs_3_0 outputs and the ps_3_0 misc registers are declared: a dcl of
        // another type (`dcl_texcoord b0` from fuzz_asm) has no listing form that assembles back to it.
        bool ps = v.type == ShaderType::Pixel;
        RegType dt2 = inst.dst.type;
        bool declarable = dt2 == RegType::Input || dt2 == RegType::Sampler || (ps && dt2 == RegType::Texture) ||
                          (!ps && dt2 == RegType::Output && v.major >= 3) || (ps && dt2 == RegType::MiscType);
        if (ok && !declarable)
          ok = r.Fail(at, fmt::format("register type {} cannot be declared in {}", uint32_t(dt2), v.Name()));
        if (ok && inst.dst.type == RegType::Sampler) {
          inst.samplerType = SamplerType((dt >> 27) & 0xF);
        } else if (ok) {
          inst.usage = DclUsage(dt & 0xF);
          inst.usageIndex = uint8_t((dt >> 16) & 0xF);
          if (uint32_t(inst.usage) > 13) ok = r.Fail(at, "unknown dcl usage");
        }
      }
    } else if (inst.op == Opcode::Def || inst.op == Opcode::Defi || inst.op == Opcode::Defb) {
      inst.hasDst = true;
      ok = ReadDst(r, limit, v, inst.dst, true);
      int n = inst.op == Opcode::Defb ? 1 : 4;
      for (int i = 0; ok && i < n; ++i) ok = r.Next(inst.values[size_t(i)], limit);
    } else {
      int dsts, srcs;
      OperandCounts(*info, v, dsts, srcs);
      if (dsts) {
        inst.hasDst = true;
        // texkill's "destination" is the register it tests: r# or t# in ps_2_x, r# or v# in ps_3_0 (MSDocs
        // texkill - ps: "texkill t0" is allowed)
        bool kill = inst.op == Opcode::Texkill && v.major >= 2;
        ok = ReadDst(r, limit, v, inst.dst, kill);
        bool killable = inst.dst.type == RegType::Temp ||
                        (RegTypeAllowed(inst.dst.type, v, false) &&
                         (inst.dst.type == RegType::Texture || inst.dst.type == RegType::Input));
        if (ok && kill && !killable)
          ok = r.Fail(at, fmt::format("register type {} cannot be tested by texkill in {}", uint32_t(inst.dst.type), v.Name()));
        if (ok && kill && inst.dst.mask == 0) ok = r.Fail(at, "destination write mask is empty");
      }
      if (ok && inst.predicated) ok = ReadSrc(r, limit, v, inst.predicate);
      for (int i = 0; ok && i < srcs; ++i) {
        Src s;
        ok = ReadSrc(r, limit, v, s);
        inst.srcs.push_back(s);
      }
    }
    if (!ok) return std::nullopt;
    if (v.major >= 2 && r.pos != limit) {
      r.Fail(at, fmt::format("'{}' has {} operand tokens more than its form", info->mnemonic, limit - r.pos));
      return std::nullopt;
    }
    switch (inst.op) {
      case Opcode::Loop:
      case Opcode::Rep:
      case Opcode::If:
      case Opcode::Ifc: ++depth; break;
      case Opcode::Endloop:
      case Opcode::Endrep:
      case Opcode::Endif:
        if (--depth < 0) {
          r.Fail(at, fmt::format("'{}' without a matching opening instruction", info->mnemonic));
          return std::nullopt;
        }
        break;
      default: break;
    }
    p.code.push_back(std::move(inst));
  }
  if (!ended) {
    r.Fail(tokens.size(), "missing end token 0x0000ffff");
    return std::nullopt;
  }
  if (depth != 0) {
    r.Fail(tokens.size(), "unbalanced flow control: a loop, rep or if is not closed");
    return std::nullopt;
  }
  return p;
}

}  // namespace hlslc::isa
