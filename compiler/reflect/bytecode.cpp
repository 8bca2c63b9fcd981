// Reflection of Direct3D 9 bytecode: the constant table (CTAB), the inputs and outputs (dcl tokens, and the
// registers written where SM1/2 declare no outputs), the version and the slot count.
#include <fmt/format.h>

#include <cctype>
#include <cstring>
#include <map>

#include "compiler/reflect/reflect.h"

namespace hlslc::reflect {

std::string ClassName(int c) {
  static constexpr const char* kNames[] = {"scalar", "vector", "matrix_rows", "matrix_columns", "object", "struct"};
  return c >= 0 && size_t(c) < std::size(kNames) ? kNames[c] : fmt::format("unknown({})", c);
}

std::string TypeName(int t) {
  static constexpr const char* kNames[] = {
      "void",      "bool",      "int",       "float",     "string",      "texture",     "texture1d",
      "texture2d", "texture3d", "texturecube", "sampler", "sampler1d",   "sampler2d",   "sampler3d",
      "samplercube", "pixelshader", "vertexshader", "pixelfragment", "vertexfragment", "unsupported"};
  return t >= 0 && size_t(t) < std::size(kNames) ? kNames[t] : fmt::format("unknown({})", t);
}

std::string RegisterSetName(int s) {
  static constexpr const char* kNames[] = {"bool", "int4", "float4", "sampler"};
  return s >= 0 && size_t(s) < std::size(kNames) ? kNames[s] : fmt::format("unknown({})", s);
}

std::string RegisterRange::Name() const {
  char letter = set == "bool" ? 'b' : set == "int4" ? 'i' : set == "sampler" ? 's' : 'c';
  return fmt::format("{}{}", letter, index);
}

namespace {

Type FromInfo(const isa::ConstantInfo& c) {
  Type t;
  t.cls = ClassName(c.cls);
  t.type = TypeName(c.type);
  t.rows = c.rows;
  t.columns = c.columns;
  t.elements = c.elements > 1 ? c.elements : 0;
  for (const isa::ConstantInfo& m : c.members) t.members.push_back({m.name, FromInfo(m), ""});
  return t;
}

std::string MaskText(uint8_t mask) {
  std::string s;
  for (int i = 0; i < 4; ++i)
    if (mask & (1 << i)) s += "xyzw"[i];
  return s;
}

std::string Upper(const char* s) {
  std::string u;
  for (; *s; ++s) u += char(std::toupper(static_cast<unsigned char>(*s)));
  return u;
}

// Components of a source operand the instruction reads: the swizzle's components in the lanes it uses.
uint8_t ReadMask(const isa::Instruction& in, const isa::Src& s) {
  int lanes = 0xF;
  if (in.op == isa::Opcode::Dp3) lanes = 0x7;
  else if (in.op != isa::Opcode::Dp4 && in.hasDst) lanes = in.dst.mask;
  uint8_t m = 0;
  for (int i = 0; i < 4; ++i)
    if (lanes & (1 << i)) m = uint8_t(m | (1 << isa::SwizzleComp(s.swizzle, i)));
  return m;
}

struct Collector {
  isa::Version v;
  // Keyed by (register type, index), in register order.
  std::map<std::pair<int, int>, SignatureElement> inputs, outputs;

  void Add(std::map<std::pair<int, int>, SignatureElement>& into, isa::RegType type, int index, std::string semantic,
           int semIndex, uint8_t mask) {
    auto [it, fresh] = into.try_emplace({int(type), index});
    SignatureElement& e = it->second;
    if (fresh) {
      e.semantic = std::move(semantic);
      e.index = semIndex;
      e.reg = isa::FormatRegister(type, uint16_t(index), v);
    }
    uint8_t old = 0;
    for (char c : e.mask) old = uint8_t(old | (1 << (std::string("xyzw").find(c))));
    e.mask = MaskText(uint8_t(old | mask));
  }
};

void Signatures(const isa::Program& p, Shader& out) {
  Collector c{p.version, {}, {}};
  const isa::Version v = p.version;
  bool sm3 = v.major >= 3;
  for (const isa::Instruction& in : p.code) {
    if (in.op == isa::Opcode::Dcl && in.hasDst) {
      const isa::Dst& d = in.dst;
      std::string usage = Upper(isa::UsageName(in.usage));
      if (d.type == isa::RegType::Input) {
        if (!v.IsPixel() || sm3) c.Add(c.inputs, d.type, d.index, usage, in.usageIndex, d.mask);
        else c.Add(c.inputs, d.type, d.index, "COLOR", d.index, d.mask);  // ps_2_x: v# is COLOR#
      } else if (d.type == isa::RegType::Texture && v.IsPixel()) {
        c.Add(c.inputs, d.type, d.index, "TEXCOORD", d.index, d.mask);  // ps_2_x: t# is TEXCOORD#
      } else if (d.type == isa::RegType::MiscType) {
        c.Add(c.inputs, d.type, d.index, d.index == 0 ? "VPOS" : "VFACE", 0, d.mask);
      } else if (d.type == isa::RegType::Output && sm3 && !v.IsPixel()) {
        c.Add(c.outputs, d.type, d.index, usage, in.usageIndex, d.mask);
      }
      continue;
    }
    if (in.op == isa::Opcode::Dcl || in.op == isa::Opcode::Def || in.op == isa::Opcode::Defi ||
        in.op == isa::Opcode::Defb)
      continue;
    // ps_1_x declares nothing: its inputs are the t# and v# registers it uses.
    if (v.IsPixel() && v.major == 1) {
      if (in.hasDst && in.dst.type == isa::RegType::Texture)
        c.Add(c.inputs, in.dst.type, in.dst.index, "TEXCOORD", in.dst.index, 0xF);
      for (const isa::Src& s : in.srcs) {
        if (s.type == isa::RegType::Input) c.Add(c.inputs, s.type, s.index, "COLOR", s.index, ReadMask(in, s));
        if (s.type == isa::RegType::Texture && in.op == isa::Opcode::Texcoord)
          c.Add(c.inputs, s.type, s.index, "TEXCOORD", s.index, 0xF);
      }
    }
    if (!in.hasDst) continue;
    const isa::Dst& d = in.dst;
    if (!v.IsPixel() && !sm3) {
      if (d.type == isa::RegType::RastOut) {
        static constexpr const char* kRast[] = {"POSITION", "FOG", "PSIZE"};
        c.Add(c.outputs, d.type, d.index, d.index < 3 ? kRast[d.index] : "UNKNOWN", 0, d.mask);
      } else if (d.type == isa::RegType::AttrOut) {
        c.Add(c.outputs, d.type, d.index, "COLOR", d.index, d.mask);
      } else if (d.type == isa::RegType::TexCrdOut) {
        c.Add(c.outputs, d.type, d.index, "TEXCOORD", d.index, d.mask);
      }
    } else if (v.IsPixel()) {
      if (d.type == isa::RegType::ColorOut) c.Add(c.outputs, d.type, d.index, "COLOR", d.index, d.mask);
      else if (d.type == isa::RegType::DepthOut) c.Add(c.outputs, d.type, d.index, "DEPTH", 0, d.mask);
    }
  }
  // ps_1_x: the colour is what r0 holds at the end.
  if (v.IsPixel() && v.major == 1) c.Add(c.outputs, isa::RegType::Temp, 0, "COLOR", 0, 0xF);
  for (auto& [key, e] : c.inputs) out.inputs.push_back(e);
  for (auto& [key, e] : c.outputs) out.outputs.push_back(e);
}

}  // namespace

Shader DescribeProgram(const isa::Program& p, const std::optional<isa::ConstantTable>& table) {
  Shader s;
  s.stage = p.version.IsPixel() ? "pixel" : "vertex";
  s.profile = p.version.Name();
  s.instructionSlots = isa::CountSlots(p).Total();
  if (table) {
    s.hasConstantTable = true;
    s.creator = table->creator;
    s.target = table->target;
    for (const isa::ConstantInfo& c : table->constants) {
      Constant k;
      k.name = c.name;
      k.reg = {RegisterSetName(c.registerSet), c.registerIndex, c.registerCount};
      k.type = FromInfo(c);
      if (!c.defaultValue.empty()) k.defaultValue = std::vector<double>(c.defaultValue.begin(), c.defaultValue.end());
      s.constants.push_back(std::move(k));
    }
  }
  Signatures(p, s);
  return s;
}

bool IsBytecode(const std::string& bytes) {
  if (bytes.size() < 4 || bytes.size() % 4) return false;
  uint32_t first;
  std::memcpy(&first, bytes.data(), 4);
  return isa::Version::FromToken(first).has_value();
}

std::optional<Reflection> FromBytecode(std::span<const uint32_t> tokens, std::string& error) {
  isa::DecodeError de;
  auto prog = isa::Decode(tokens, de);
  if (!prog) {
    error = fmt::format("token {}: {}", de.tokenOffset, de.message);
    return std::nullopt;
  }
  std::string tableError;
  auto table = isa::ReadConstantTable(*prog, tableError);
  if (!table && !tableError.empty()) {
    error = tableError;
    return std::nullopt;
  }
  Reflection r;
  r.kind = "bytecode";
  Shader s = DescribeProgram(*prog, table);
  s.tokens.assign(tokens.begin(), tokens.end());
  if (!table)
    r.notes.push_back(
        "the bytecode has no constant table (hand-written assembly, or compiled with /Qstrip_reflect): no constants "
        "are known");
  r.shaders.push_back(std::move(s));
  return r;
}

}  // namespace hlslc::reflect
