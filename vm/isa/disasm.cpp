// Microsoft shader-assembly text, as fxc prints it in /Fc listings. The compiler's listing and `hlslc disasm`
// both print through FormatInstruction, so they cannot disagree.
#include <fmt/format.h>

#include <bit>
#include <cstring>

#include "vm/isa/isa.h"

namespace hlslc::isa {

std::string FormatFloat(float f) {
  if (f == 0.0f) return std::signbit(f) ? "-0" : "0";
  std::string s = fmt::format("{:.9g}", f);
  return s;
}

std::string FormatRegister(RegType type, uint16_t index, Version v) {
  switch (type) {
    case RegType::Temp: return fmt::format("r{}", index);
    case RegType::Input: return fmt::format("v{}", index);
    case RegType::Const: return fmt::format("c{}", index);
    case RegType::Addr: return v.IsPixel() ? fmt::format("t{}", index) : fmt::format("a{}", index);
    case RegType::RastOut: return index == 0 ? "oPos" : index == 1 ? "oFog" : "oPts";
    case RegType::AttrOut: return fmt::format("oD{}", index);
    case RegType::TexCrdOut: return v.major >= 3 ? fmt::format("o{}", index) : fmt::format("oT{}", index);
    case RegType::ConstInt: return fmt::format("i{}", index);
    case RegType::ColorOut: return fmt::format("oC{}", index);
    case RegType::DepthOut: return "oDepth";
    case RegType::Sampler: return fmt::format("s{}", index);
    case RegType::Const2: return fmt::format("c{}", index + 2048);
    case RegType::Const3: return fmt::format("c{}", index + 4096);
    case RegType::Const4: return fmt::format("c{}", index + 6144);
    case RegType::ConstBool: return fmt::format("b{}", index);
    case RegType::Loop: return "aL";
    case RegType::TempFloat16: return fmt::format("half{}", index);
    case RegType::MiscType: return index == 0 ? "vPos" : "vFace";
    case RegType::Label: return fmt::format("l{}", index);
    case RegType::Predicate: return fmt::format("p{}", index);
  }
  return "?";
}

namespace {

std::string FormatMask(uint8_t mask) {
  if (mask == 0xF) return "";
  std::string s = ".";
  for (int i = 0; i < 4; ++i)
    if (mask & (1 << i)) s += "xyzw"[i];
  return s;
}

std::string FormatSwizzle(uint8_t swz) {
  if (swz == kSwizzleIdentity) return "";
  int n = 4;
  while (n > 1 && SwizzleComp(swz, n - 1) == SwizzleComp(swz, n - 2)) --n;
  std::string s = ".";
  for (int i = 0; i < n; ++i) s += "xyzw"[SwizzleComp(swz, i)];
  return s;
}

std::string FormatSrc(const Src& s, Version v) {
  std::string reg = FormatRegister(s.type, s.index, v);
  if (s.relative) {
    std::string rel = v.major >= 2 ? FormatRegister(s.relType, s.relIndex, v) + FormatSwizzle(s.relSwizzle)
                                   : std::string("a0.x");
    if (s.relType == RegType::Loop) rel = "aL";
    reg = fmt::format("{}[{}]", reg, rel);
  }
  std::string swz = FormatSwizzle(s.swizzle);
  switch (s.mod) {
    case SrcMod::None: return reg + swz;
    case SrcMod::Neg: return "-" + reg + swz;
    case SrcMod::Bias: return reg + "_bias" + swz;
    case SrcMod::BiasNeg: return "-" + reg + "_bias" + swz;
    case SrcMod::Sign: return reg + "_bx2" + swz;
    case SrcMod::SignNeg: return "-" + reg + "_bx2" + swz;
    case SrcMod::Comp: return "1 - " + reg + swz;
    case SrcMod::X2: return reg + "_x2" + swz;
    case SrcMod::X2Neg: return "-" + reg + "_x2" + swz;
    case SrcMod::Dz: return reg + "_dz" + swz;
    case SrcMod::Dw: return reg + "_dw" + swz;
    case SrcMod::Abs: return reg + "_abs" + swz;
    case SrcMod::AbsNeg: return "-" + reg + "_abs" + swz;
    case SrcMod::Not: return "!" + reg + swz;
  }
  return reg;
}

std::string FormatDst(const Dst& d, Version v) { return FormatRegister(d.type, d.index, v) + FormatMask(d.mask); }

std::string DstSuffix(const Dst& d) {
  std::string s;
  switch (d.shift) {
    case 1: s += "_x2"; break;
    case 2: s += "_x4"; break;
    case 3: s += "_x8"; break;
    case -1: s += "_d2"; break;
    case -2: s += "_d4"; break;
    case -3: s += "_d8"; break;
    default: break;
  }
  if (d.sat) s += "_sat";
  if (d.pp) s += "_pp";
  if (d.centroid) s += "_centroid";
  return s;
}

const char* CompareSuffix(uint8_t c) {
  static constexpr const char* kNames[] = {"", "_gt", "_eq", "_ge", "_lt", "_ne", "_le", ""};
  return kNames[c & 7];
}

}  // namespace

std::string FormatInstruction(const Instruction& inst, Version v) {
  if (inst.op == Opcode::Phase) return "phase";
  const OpInfo* info = FindOp(uint16_t(inst.op));
  if (!info) return fmt::format("; unknown opcode {}", uint16_t(inst.op));
  std::string name = info->mnemonic;
  if (inst.op == Opcode::Dcl) {
    if (inst.dst.type == RegType::Sampler) {
      const char* t = inst.samplerType == SamplerType::Cube     ? "_cube"
                      : inst.samplerType == SamplerType::Volume ? "_volume"
                      : inst.samplerType == SamplerType::Tex2D  ? "_2d"
                                                                : "";
      return fmt::format("dcl{} {}", t, FormatDst(inst.dst, v));
    }
    // ps_2_x inputs (t#, v#) carry no usage; vertex inputs and SM3 registers do.
    // vPos and vFace (MiscType) neither: `dcl vPos.xy`, `dcl vFace`.
    bool withUsage = !(v.IsPixel() && v.major < 3) && inst.dst.type != RegType::MiscType;
    std::string usage;
    if (withUsage) {
      usage = std::string("_") + UsageName(inst.usage);
      if (inst.usageIndex) usage += std::to_string(inst.usageIndex);
    }
    Dst d = inst.dst;
    d.sat = false;
    return fmt::format("dcl{}{} {}", usage, DstSuffix(d), FormatDst(inst.dst, v));
  }
  if (inst.op == Opcode::Def) {
    float f[4];
    std::memcpy(f, inst.values.data(), sizeof f);
    return fmt::format("def {}, {}, {}, {}, {}", FormatDst(inst.dst, v), FormatFloat(f[0]), FormatFloat(f[1]),
                       FormatFloat(f[2]), FormatFloat(f[3]));
  }
  if (inst.op == Opcode::Defi)
    return fmt::format("defi {}, {}, {}, {}, {}", FormatDst(inst.dst, v), int32_t(inst.values[0]),
                       int32_t(inst.values[1]), int32_t(inst.values[2]), int32_t(inst.values[3]));
  if (inst.op == Opcode::Defb) return fmt::format("defb {}, {}", FormatDst(inst.dst, v), inst.values[0] ? "true" : "false");
  if (inst.op == Opcode::Tex) {
    if (v.IsPixel() && v.major == 1 && v.minor < 4) name = "tex";
    if (inst.control == 1) name = "texldp";
    if (inst.control == 2) name = "texldb";
  }
  if (inst.op == Opcode::Texcoord && v.IsPixel() && v.minor == 4) name = "texcrd";
  if (inst.op == Opcode::Ifc || inst.op == Opcode::Breakc || inst.op == Opcode::Setp) name += CompareSuffix(inst.control);
  std::string text;
  if (inst.coissue) text += "+";
  // Appended piece by piece: GCC 12 reports a false -Wrestrict for `"(" + std::string + ") "` at -O3.
  if (inst.predicated) {
    text += '(';
    text += FormatSrc(inst.predicate, v);
    text += ") ";
  }
  text += name;
  if (inst.hasDst) text += DstSuffix(inst.dst);
  bool first = true;
  if (inst.hasDst) {
    text += ' ';
    text += FormatDst(inst.dst, v);
    first = false;
  }
  for (const Src& s : inst.srcs) {
    text += first ? " " : ", ";
    text += FormatSrc(s, v);
    first = false;
  }
  return text;
}

std::string Disassemble(const Program& program) {
  std::string out = "    " + program.version.Name() + "\n";
  for (const Instruction& inst : program.code) out += "    " + FormatInstruction(inst, program.version) + "\n";
  return out;
}

}  // namespace hlslc::isa
