// Microsoft shader-assembly text, as fxc prints it in /Fc listings. The compiler's listing and `hlslc disasm`
// both print through AppendInstruction, so they cannot disagree. The text is appended piece by piece into one
// buffer (no std::string per register, modifier or line): the listing is part of every compile.
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <string_view>

#include "vm/isa/isa.h"

namespace hlslc::isa {

namespace {

// Appends through a small buffer, flushed to the string when full and at the end: one std::string append per
// line instead of one per character and piece (each with its capacity test, and strlen for a piece).
class Writer {
 public:
  explicit Writer(std::string& out) : out_(out) {}
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;
  ~Writer() { Flush(); }
  Writer& operator+=(char c) {
    if (n_ == sizeof buf_) Flush();
    buf_[n_++] = c;
    return *this;
  }
  Writer& operator+=(std::string_view s) {
    append(s.data(), s.data() + s.size());
    return *this;
  }
  void append(const char* first, const char* last) {
    const size_t len = size_t(last - first);
    if (n_ + len > sizeof buf_) {
      Flush();
      if (len > sizeof buf_) {
        out_.append(first, len);
        return;
      }
    }
    std::memcpy(buf_ + n_, first, len);
    n_ += len;
  }
  void Flush() {
    out_.append(buf_, n_);
    n_ = 0;
  }

 private:
  std::string& out_;
  char buf_[256];
  size_t n_ = 0;
};

void AppendInt(Writer& out, long long n) {
  char buf[24];
  auto r = std::to_chars(buf, buf + sizeof buf, n);
  out.append(buf, r.ptr);
}

void AppendFloat(Writer& out, float f) {
  if (f == 0.0f) {
    out += std::signbit(f) ? "-0" : "0";
    return;
  }
  // %.9g, as fmt's "{:.9g}" printed it before (the same text: compared on 20 million float bit patterns, NaNs,
  // infinities and denormals included), without fmt's formatting machinery.
  char buf[48];
  auto r = std::to_chars(buf, buf + sizeof buf, f, std::chars_format::general, 9);
  out.append(buf, r.ptr);
}

void AppendRegister(Writer& out, RegType type, uint16_t index, Version v) {
  const char* prefix = "?";
  int offset = 0;
  switch (type) {
    case RegType::Temp: prefix = "r"; break;
    case RegType::Input: prefix = "v"; break;
    case RegType::Const: prefix = "c"; break;
    case RegType::Addr: prefix = v.IsPixel() ? "t" : "a"; break;
    case RegType::RastOut: out += index == 0 ? "oPos" : index == 1 ? "oFog" : "oPts"; return;
    case RegType::AttrOut: prefix = "oD"; break;
    case RegType::TexCrdOut: prefix = v.major >= 3 ? "o" : "oT"; break;
    case RegType::ConstInt: prefix = "i"; break;
    case RegType::ColorOut: prefix = "oC"; break;
    case RegType::DepthOut: out += "oDepth"; return;
    case RegType::Sampler: prefix = "s"; break;
    case RegType::Const2: prefix = "c", offset = 2048; break;
    case RegType::Const3: prefix = "c", offset = 4096; break;
    case RegType::Const4: prefix = "c", offset = 6144; break;
    case RegType::ConstBool: prefix = "b"; break;
    case RegType::Loop: out += "aL"; return;
    case RegType::TempFloat16: prefix = "half"; break;
    case RegType::MiscType: out += index == 0 ? "vPos" : "vFace"; return;
    case RegType::Label: prefix = "l"; break;
    case RegType::Predicate: prefix = "p"; break;
    default: out += "?"; return;
  }
  out += prefix;
  AppendInt(out, int(index) + offset);
}

void AppendMask(Writer& out, uint8_t mask) {
  if (mask == 0xF) return;
  out += '.';
  for (int i = 0; i < 4; ++i)
    if (mask & (1 << i)) out += "xyzw"[i];
}

void AppendSwizzle(Writer& out, uint8_t swz) {
  if (swz == kSwizzleIdentity) return;
  int n = 4;
  while (n > 1 && SwizzleComp(swz, n - 1) == SwizzleComp(swz, n - 2)) --n;
  out += '.';
  for (int i = 0; i < n; ++i) out += "xyzw"[SwizzleComp(swz, i)];
}

void AppendSrc(Writer& out, const Src& s, Version v) {
  const char* pre = "";
  const char* post = "";
  switch (s.mod) {
    case SrcMod::None: break;
    case SrcMod::Neg: pre = "-"; break;
    case SrcMod::Bias: post = "_bias"; break;
    case SrcMod::BiasNeg: pre = "-", post = "_bias"; break;
    case SrcMod::Sign: post = "_bx2"; break;
    case SrcMod::SignNeg: pre = "-", post = "_bx2"; break;
    case SrcMod::Comp: pre = "1 - "; break;
    case SrcMod::X2: post = "_x2"; break;
    case SrcMod::X2Neg: pre = "-", post = "_x2"; break;
    case SrcMod::Dz: post = "_dz"; break;
    case SrcMod::Dw: post = "_dw"; break;
    case SrcMod::Abs: post = "_abs"; break;
    case SrcMod::AbsNeg: pre = "-", post = "_abs"; break;
    case SrcMod::Not: pre = "!"; break;
    default: break;  // an unknown modifier prints the bare register, without its swizzle
  }
  bool known = s.mod <= SrcMod::Not;
  out += pre;
  AppendRegister(out, s.type, s.index, v);
  if (s.relative) {
    out += '[';
    if (s.relType == RegType::Loop) {
      out += "aL";
    } else if (v.major >= 2) {
      AppendRegister(out, s.relType, s.relIndex, v);
      AppendSwizzle(out, s.relSwizzle);
    } else {
      out += "a0.x";
    }
    out += ']';
  }
  if (!known) return;
  out += post;
  AppendSwizzle(out, s.swizzle);
}

void AppendDst(Writer& out, const Dst& d, Version v) {
  AppendRegister(out, d.type, d.index, v);
  AppendMask(out, d.mask);
}

void AppendDstSuffix(Writer& out, const Dst& d) {
  switch (d.shift) {
    case 1: out += "_x2"; break;
    case 2: out += "_x4"; break;
    case 3: out += "_x8"; break;
    case -1: out += "_d2"; break;
    case -2: out += "_d4"; break;
    case -3: out += "_d8"; break;
    default: break;
  }
  if (d.sat) out += "_sat";
  if (d.pp) out += "_pp";
  if (d.centroid) out += "_centroid";
}

const char* CompareSuffix(uint8_t c) {
  static constexpr const char* kNames[] = {"", "_gt", "_eq", "_ge", "_lt", "_ne", "_le", ""};
  return kNames[c & 7];
}

void AppendInstruction(Writer& out, const Instruction& inst, Version v) {
  if (inst.op == Opcode::Phase) {
    out += "phase";
    return;
  }
  const OpInfo* info = FindOp(uint16_t(inst.op));
  if (!info) {
    out += "; unknown opcode ";
    AppendInt(out, uint16_t(inst.op));
    return;
  }
  if (inst.op == Opcode::Dcl) {
    out += "dcl";
    if (inst.dst.type == RegType::Sampler) {
      out += inst.samplerType == SamplerType::Cube     ? "_cube"
             : inst.samplerType == SamplerType::Volume ? "_volume"
             : inst.samplerType == SamplerType::Tex2D  ? "_2d"
                                                       : "";
    } else {
      // ps_2_x inputs (t#, v#) carry no usage; vertex inputs and SM3 registers do.
      // vPos and vFace (MiscType) neither: `dcl vPos.xy`, `dcl vFace`.
      bool withUsage = !(v.IsPixel() && v.major < 3) && inst.dst.type != RegType::MiscType;
      if (withUsage) {
        out += '_';
        out += UsageName(inst.usage);
        if (inst.usageIndex) AppendInt(out, inst.usageIndex);
      }
      Dst d = inst.dst;
      d.sat = false;
      AppendDstSuffix(out, d);
    }
    out += ' ';
    AppendDst(out, inst.dst, v);
    return;
  }
  if (inst.op == Opcode::Def) {
    float f[4];
    std::memcpy(f, inst.values.data(), sizeof f);
    out += "def ";
    AppendDst(out, inst.dst, v);
    for (float x : f) {
      out += ", ";
      AppendFloat(out, x);
    }
    return;
  }
  if (inst.op == Opcode::Defi) {
    out += "defi ";
    AppendDst(out, inst.dst, v);
    for (int i = 0; i < 4; ++i) {
      out += ", ";
      AppendInt(out, int32_t(inst.values[size_t(i)]));
    }
    return;
  }
  if (inst.op == Opcode::Defb) {
    out += "defb ";
    AppendDst(out, inst.dst, v);
    out += inst.values[0] ? ", true" : ", false";
    return;
  }
  const char* name = info->mnemonic;
  if (inst.op == Opcode::Tex) {
    if (v.IsPixel() && v.major == 1 && v.minor < 4) name = "tex";
    if (inst.control == 1) name = "texldp";
    if (inst.control == 2) name = "texldb";
  }
  if (inst.op == Opcode::Texcoord && v.IsPixel() && v.minor == 4) name = "texcrd";
  if (inst.coissue) out += '+';
  if (inst.predicated) {
    out += '(';
    AppendSrc(out, inst.predicate, v);
    out += ") ";
  }
  out += name;
  if (inst.op == Opcode::Ifc || inst.op == Opcode::Breakc || inst.op == Opcode::Setp) out += CompareSuffix(inst.control);
  bool first = true;
  if (inst.hasDst) {
    AppendDstSuffix(out, inst.dst);
    out += ' ';
    AppendDst(out, inst.dst, v);
    first = false;
  }
  for (const Src& s : inst.srcs) {
    out += first ? " " : ", ";
    AppendSrc(out, s, v);
    first = false;
  }
}

}  // namespace

std::string FormatFloat(float f) {
  std::string s;
  {
    Writer w(s);
    AppendFloat(w, f);
  }
  return s;
}

std::string FormatRegister(RegType type, uint16_t index, Version v) {
  std::string s;
  {
    Writer w(s);
    AppendRegister(w, type, index, v);
  }
  return s;
}

std::string FormatInstruction(const Instruction& inst, Version v) {
  std::string s;
  {
    Writer w(s);
    AppendInstruction(w, inst, v);
  }
  return s;
}

std::string Disassemble(const Program& program) {
  std::string out;
  // About 30 characters a line: one allocation for most programs.
  out.reserve(16 + program.code.size() * 32);
  {
    Writer w(out);
    w += "    ";
    w += program.version.Name();
    w += '\n';
    for (const Instruction& inst : program.code) {
      w += "    ";
      AppendInstruction(w, inst, program.version);
      w += '\n';
    }
  }
  return out;
}

}  // namespace hlslc::isa
