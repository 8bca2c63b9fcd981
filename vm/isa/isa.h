// Direct3D 9 shader instruction set: opcodes (from opcodes.def), operands, programs, and their binary and text
// forms. This is a leaf library: the compiler, the profile checker, the assembler/disassembler and the VM all use it.
#pragma once
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "vm/isa/inline_list.h"

namespace hlslc::isa {

enum class Opcode : uint16_t {
#define OP(Name, mn, code, d, s, vmin, vmax, pmin, pmax, c0, c1, c2, c3, c4, kind) Name = code,
#include "vm/isa/opcodes.def"
#undef OP
  Phase = 0xFFFD,
  Comment = 0xFFFE,
  End = 0xFFFF,
};

enum class OpKind : char { Arith = 'A', Texture = 'T', Flow = 'F', Decl = 'D' };

struct OpInfo {
  Opcode op;
  const char* mnemonic;
  uint16_t code;
  uint8_t dsts, srcs;
  uint8_t vsMin, vsMax, psMin, psMax;  // 0xMm, 0 = not available
  std::array<uint8_t, 5> cost;          // vs_1_1, vs_2_0+, ps_1_x, ps_2_x, ps_3_0
  OpKind kind;
};

// All opcodes in table order.
std::span<const OpInfo> AllOps();
const OpInfo* FindOp(uint16_t code);

enum class ShaderType : uint8_t { Vertex, Pixel };

struct Version {
  ShaderType type = ShaderType::Vertex;
  uint8_t major = 0, minor = 0;
  uint8_t Packed() const { return uint8_t((major << 4) | minor); }
  uint32_t Token() const;
  std::string Name() const;  // vs_1_1, ps_2_0, ...
  bool IsPixel() const { return type == ShaderType::Pixel; }
  static std::optional<Version> FromToken(uint32_t token);
};

// True when the opcode exists in this shader version.
bool Available(const OpInfo& info, Version v);
// Slot cost of the opcode in this version (before profile overrides).
int BaseSlotCost(const OpInfo& info, Version v);
// Operand counts, adjusted for the opcodes whose form depends on the version (tex/texld, texcoord/texcrd, sincos).
void OperandCounts(const OpInfo& info, Version v, int& dsts, int& srcs);

enum class RegType : uint8_t {
  Temp = 0, Input = 1, Const = 2, Addr = 3, Texture = 3, RastOut = 4, AttrOut = 5, TexCrdOut = 6, Output = 6,
  ConstInt = 7, ColorOut = 8, DepthOut = 9, Sampler = 10, Const2 = 11, Const3 = 12, Const4 = 13, ConstBool = 14,
  Loop = 15, TempFloat16 = 16, MiscType = 17, Label = 18, Predicate = 19,
};

enum class SrcMod : uint8_t {
  None = 0, Neg, Bias, BiasNeg, Sign, SignNeg, Comp, X2, X2Neg, Dz, Dw, Abs, AbsNeg, Not,
};

enum class DclUsage : uint8_t {
  Position = 0, BlendWeight, BlendIndices, Normal, PSize, TexCoord, Tangent, Binormal, TessFactor, PositionT,
  Color, Fog, Depth, Sample,
};
const char* UsageName(DclUsage u);
enum class SamplerType : uint8_t { Unknown = 0, Tex2D = 2, Cube = 3, Volume = 4 };

constexpr uint8_t kSwizzleIdentity = 0xE4;  // .xyzw: 2 bits per component
constexpr uint8_t MakeSwizzle(int x, int y, int z, int w) { return uint8_t(x | (y << 2) | (z << 4) | (w << 6)); }
constexpr int SwizzleComp(uint8_t swz, int i) { return (swz >> (2 * i)) & 3; }
// ps_2_0's swizzles (no arbitrary swizzle): .xyzw, the replicates, .yzxw, .zxyw, .wzyx. `lanes` holds the
// component each lane reads, -1 for lanes nobody reads.
bool IsPs20Swizzle(const std::array<int, 4>& lanes);
// The ps_2_0 swizzle that reads `lanes` (-1: any), written to `out`; false when there is none.
bool Ps20SwizzleFor(const std::array<int, 4>& lanes, std::array<int, 4>& out);

struct Dst {
  RegType type = RegType::Temp;
  uint16_t index = 0;
  uint8_t mask = 0xF;
  bool sat = false, pp = false, centroid = false;
  int8_t shift = 0;  // power of two: 1 = _x2, -1 = _d2
};

struct Src {
  RegType type = RegType::Temp;
  uint16_t index = 0;
  uint8_t swizzle = kSwizzleIdentity;
  SrcMod mod = SrcMod::None;
  bool relative = false;  // SM2+: relReg holds the address register; vs_1_1: a0.x implied
  RegType relType = RegType::Addr;
  uint16_t relIndex = 0;
  uint8_t relSwizzle = 0;
};

struct Instruction {
  Opcode op = Opcode::Nop;
  uint8_t control = 0;  // texld: 1 project, 2 bias; if_comp/break_comp/setp: comparison 1..6
  bool coissue = false;
  bool predicated = false;
  Src predicate;  // when predicated
  bool hasDst = false;
  Dst dst;
  InlineList<Src, 4> srcs;  // at most four in every instruction set (texldd); more stay possible, on the heap
  // dcl
  DclUsage usage = DclUsage::Position;
  uint8_t usageIndex = 0;
  SamplerType samplerType = SamplerType::Unknown;
  // def / defi / defb: raw bits
  std::array<uint32_t, 4> values{};
  uint32_t tokenOffset = 0;  // where the decoder found it (for error messages)
};

struct Program {
  Version version;
  std::vector<Instruction> code;
  std::vector<std::vector<uint32_t>> comments;  // comment blocks placed after the version token (e.g. CTAB)
};

// Binary form (d3d9types.h token format).
std::vector<uint32_t> Encode(const Program& program);

struct DecodeError {
  size_t tokenOffset = 0;
  std::string message;
};
// Decodes and validates the stream structure (operand counts, register types the version allows, end token,
// balanced flow control). Never reads past the span.
std::optional<Program> Decode(std::span<const uint32_t> tokens, DecodeError& error);

// Text form, Microsoft shader-assembly syntax as in fxc listings.
std::string FormatRegister(RegType type, uint16_t index, Version v);
std::string FormatInstruction(const Instruction& inst, Version v);
std::string FormatFloat(float f);
// Whole program, each instruction indented 4 spaces, version line first (comments are not printed).
std::string Disassemble(const Program& program);

// Slot accounting for a decoded program (base costs; profile overrides are applied by the checker).
struct SlotCount {
  int arithmetic = 0, texture = 0, flow = 0;
  int Total() const { return arithmetic + texture + flow; }
};
SlotCount CountSlots(const Program& program);

}  // namespace hlslc::isa
