#include "vm/isa/isa.h"

#include <fmt/format.h>

#include <cstdint>
#include <iterator>

namespace hlslc::isa {

namespace {
constexpr OpInfo kOps[] = {
#define OP(Name, mn, code, d, s, vmin, vmax, pmin, pmax, c0, c1, c2, c3, c4, kind) \
  {Opcode::Name, mn, code, d, s, vmin, vmax, pmin, pmax, {c0, c1, c2, c3, c4}, OpKind(#kind[0])},
#include "vm/isa/opcodes.def"
#undef OP
};

// FindOp's index for the opcode tokens below 128 (all but the 0xFFxx specials): the first table entry with each
// code, as the linear search finds it. Built at compile time; decode, disassembly, the checker and the passes
// look opcodes up per instruction.
struct OpIndex {
  int16_t at[128];
};
constexpr OpIndex MakeOpIndex() {
  OpIndex x{};
  for (int16_t& v : x.at) v = -1;
  for (size_t i = 0; i < std::size(kOps); ++i)
    if (kOps[i].code < 128 && x.at[kOps[i].code] < 0) x.at[kOps[i].code] = int16_t(i);
  return x;
}
constexpr OpIndex kOpIndex = MakeOpIndex();
}  // namespace

std::span<const OpInfo> AllOps() { return kOps; }

const OpInfo* FindOp(uint16_t code) {
  if (code < 128) return kOpIndex.at[code] < 0 ? nullptr : &kOps[kOpIndex.at[code]];
  for (const OpInfo& info : kOps)
    if (info.code == code) return &info;
  return nullptr;
}

uint32_t Version::Token() const {
  return (type == ShaderType::Pixel ? 0xFFFF0000u : 0xFFFE0000u) | (uint32_t(major) << 8) | minor;
}

std::string Version::Name() const {
  return fmt::format("{}_{}_{}", type == ShaderType::Pixel ? "ps" : "vs", major, minor);
}

std::optional<Version> Version::FromToken(uint32_t token) {
  Version v;
  uint32_t hi = token & 0xFFFF0000u;
  if (hi == 0xFFFF0000u) v.type = ShaderType::Pixel;
  else if (hi == 0xFFFE0000u) v.type = ShaderType::Vertex;
  else return std::nullopt;
  v.major = uint8_t((token >> 8) & 0xFF);
  v.minor = uint8_t(token & 0xFF);
  bool ok = v.IsPixel() ? ((v.major == 1 && v.minor >= 1 && v.minor <= 4) || (v.major == 2 && v.minor <= 1) ||
                           (v.major == 3 && v.minor == 0))
                        : ((v.major == 1 && v.minor == 1) || (v.major == 2 && v.minor <= 1) ||
                           (v.major == 3 && v.minor == 0));
  // 2_x profiles (vs_2_a, ps_2_a, ps_2_b, ...) encode as 2.1 in the token (0xFFFF0201).
  if (!ok) return std::nullopt;
  return v;
}

bool Available(const OpInfo& info, Version v) {
  uint8_t p = v.Packed();
  if (v.IsPixel()) return info.psMin != 0 && p >= info.psMin && p <= info.psMax;
  return info.vsMin != 0 && p >= info.vsMin && p <= info.vsMax;
}

int BaseSlotCost(const OpInfo& info, Version v) {
  if (!v.IsPixel()) return v.major == 1 ? info.cost[0] : info.cost[1];
  if (v.major == 1) return info.cost[2];
  return v.major == 2 ? info.cost[3] : info.cost[4];
}

void OperandCounts(const OpInfo& info, Version v, int& dsts, int& srcs) {
  dsts = info.dsts;
  srcs = info.srcs;
  if (info.op == Opcode::Tex && v.IsPixel() && v.major == 1) srcs = v.minor == 4 ? 1 : 0;  // tex t0 / texld r0, t0
  if (info.op == Opcode::Texcoord && v.IsPixel() && v.minor == 4) srcs = 1;                  // texcrd r0, t0
  if (info.op == Opcode::Sincos && v.major >= 3) srcs = 1;
}

const char* UsageName(DclUsage u) {
  static constexpr const char* kNames[] = {"position", "blendweight", "blendindices", "normal", "psize",
                                           "texcoord", "tangent", "binormal", "tessfactor", "positiont",
                                           "color", "fog", "depth", "sample"};
  auto i = size_t(u);
  return i < std::size(kNames) ? kNames[i] : "unknown";
}

bool Ps20SwizzleFor(const std::array<int, 4>& want, std::array<int, 4>& out) {
  static constexpr int kLegal[][4] = {{0, 1, 2, 3}, {0, 0, 0, 0}, {1, 1, 1, 1}, {2, 2, 2, 2}, {3, 3, 3, 3},
                                      {1, 2, 0, 3}, {2, 0, 1, 3}, {3, 2, 1, 0}};
  for (const auto& s : kLegal) {
    bool ok = true;
    for (int l = 0; l < 4; ++l) ok = ok && (want[size_t(l)] < 0 || want[size_t(l)] == s[l]);
    if (ok) {
      for (int l = 0; l < 4; ++l) out[size_t(l)] = s[l];
      return true;
    }
  }
  return false;
}

bool IsPs20Swizzle(const std::array<int, 4>& want) {
  std::array<int, 4> unused{};
  return Ps20SwizzleFor(want, unused);
}

SlotCount CountSlots(const Program& program) {
  SlotCount count;
  for (const Instruction& inst : program.code) {
    const OpInfo* info = FindOp(uint16_t(inst.op));
    if (!info) continue;
    int cost = BaseSlotCost(*info, program.version);
    switch (info->kind) {
      case OpKind::Arith: count.arithmetic += cost; break;
      case OpKind::Texture: count.texture += cost; break;
      case OpKind::Flow: count.flow += cost; break;
      case OpKind::Decl: break;
    }
  }
  return count;
}

}  // namespace hlslc::isa
