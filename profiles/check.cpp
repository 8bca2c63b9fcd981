// Slot accounting and limits. Costs come from the opcode table (vm/isa/opcodes.def); the exceptions the
// documentation lists are here: ps_1_2/1_3 count cmp and dp4 as two slots ("Counting Instructions"), ps_3_0
// texture instructions cost more on cube maps and with bias/projection (MSDocs ps_3_0 instruction table), and a
// co-issued ps_1_x instruction shares its partner's slot.
#include "profiles/check.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <map>
#include <set>

namespace hlslc::profiles {

namespace {

// Samplers declared as cube maps (the first dcl of each sampler decides), found once per program.
std::vector<bool> CubeSamplers(const isa::Program& prog) {
  std::vector<bool> cube, seen;
  for (const isa::Instruction& in : prog.code)
    if (in.op == isa::Opcode::Dcl && in.dst.type == isa::RegType::Sampler) {
      size_t s = in.dst.index;
      if (s >= seen.size()) cube.resize(s + 1, false), seen.resize(s + 1, false);
      if (!seen[s]) cube[s] = in.samplerType == isa::SamplerType::Cube;
      seen[s] = true;
    }
  return cube;
}

int Cost(const isa::Instruction& in, const isa::Program& prog, const Profile& p, const std::vector<bool>& cubes) {
  const isa::OpInfo* info = isa::FindOp(uint16_t(in.op));
  if (!info || in.op == isa::Opcode::Phase) return 0;
  if (in.coissue) return 0;
  int cost = isa::BaseSlotCost(*info, prog.version);
  if (p.IsPixel() && p.major == 1 && (p.minor == 2 || p.minor == 3) && (in.op == isa::Opcode::Cmp || in.op == isa::Opcode::Dp4))
    return 2;
  if (p.IsPixel() && p.major == 3 && !in.srcs.empty()) {
    bool cube = in.srcs.size() > 1 && in.srcs[1].type == isa::RegType::Sampler && in.srcs[1].index < cubes.size() &&
                cubes[in.srcs[1].index];
    if (in.op == isa::Opcode::Tex) {
      if (in.control == 1) return cube ? 4 : 3;  // texldp
      if (in.control == 2) return 6;             // texldb
      return cube ? 4 : 1;
    }
    if (in.op == isa::Opcode::Texldl) return cube ? 5 : 2;
  }
  return cost;
}

const char* StageWord(const Profile& p) { return p.IsPixel() ? "pixel" : "vertex"; }

}  // namespace

FlowUsage MeasureFlow(const isa::Program& prog, const FlowLimits& lim, std::vector<FlowViolation>* out) {
  using isa::Opcode;
  enum class Block : uint8_t { Loop, StaticIf, DynamicIf };
  std::vector<Block> stack;
  FlowUsage u;
  int loops = 0, ifs = 0, dyn = 0;
  bool reported[4] = {false, false, false, false};
  auto over = [&](int kind, int at, int used, int limit, std::string what) {
    if (!out || limit < 0 || used <= limit || reported[kind]) return;
    reported[kind] = true;
    out->push_back({at, std::move(what), used, limit});
  };
  for (size_t k = 0; k < prog.code.size(); ++k) {
    const isa::Instruction& in = prog.code[k];
    const int at = int(k);
    bool predicateIf = in.op == Opcode::If && !in.srcs.empty() && in.srcs[0].type == isa::RegType::Predicate;
    bool staticOp = (in.op == Opcode::If && !predicateIf) || in.op == Opcode::Rep || in.op == Opcode::Loop ||
                    in.op == Opcode::Call ||
                    (in.op == Opcode::Callnz && in.srcs.size() > 1 && in.srcs[1].type == isa::RegType::ConstBool) ||
                    (in.op == Opcode::Else && !stack.empty() && stack.back() == Block::StaticIf);
    if (staticOp) {
      ++u.staticFlowCount;
      over(3, at, u.staticFlowCount, lim.staticFlowCount,
           fmt::format("{} static flow-control instructions", u.staticFlowCount));
    }
    switch (in.op) {
      case Opcode::Rep:
      case Opcode::Loop:
        stack.push_back(Block::Loop);
        u.loopDepth = std::max(u.loopDepth, ++loops);
        over(0, at, loops, lim.loopDepth, fmt::format("loops nested {} deep", loops));
        break;
      case Opcode::If:
      case Opcode::Ifc:
        if (in.op == Opcode::If && !predicateIf) {
          stack.push_back(Block::StaticIf);
          u.staticIfDepth = std::max(u.staticIfDepth, ++ifs);
          over(1, at, ifs, lim.staticIfDepth, fmt::format("static if (if b#) nested {} deep", ifs));
        } else {
          stack.push_back(Block::DynamicIf);
          u.dynamicDepth = std::max(u.dynamicDepth, ++dyn);
          over(2, at, dyn, lim.dynamicDepth, fmt::format("dynamic flow control nested {} deep", dyn));
        }
        break;
      case Opcode::Breakc:
      case Opcode::Breakp:
        u.dynamicDepth = std::max(u.dynamicDepth, dyn + 1);
        over(2, at, dyn + 1, lim.dynamicDepth, fmt::format("dynamic flow control nested {} deep (break_comp needs a level)", dyn + 1));
        break;
      case Opcode::Endrep:
      case Opcode::Endloop:
      case Opcode::Endif:
        if (stack.empty()) break;
        if (stack.back() == Block::Loop) --loops;
        else if (stack.back() == Block::StaticIf) --ifs;
        else --dyn;
        stack.pop_back();
        break;
      default: break;
    }
  }
  return u;
}

int SlotCost(const isa::Instruction& in, const isa::Program& prog, const Profile& p) {
  return Cost(in, prog, p, CubeSamplers(prog));
}

CheckResult Check(const isa::Program& prog, const Profile& p) {
  CheckResult r;
  Usage& u = r.usage;
  const isa::Version v = prog.version;
  auto add = [&](int code, int inst, std::string msg) { r.violations.push_back({code, std::move(msg), inst}); };
  if (v.IsPixel() != p.IsPixel() || v.major != p.major || (v.major == 1 && v.minor != p.minor) ||
      (v.major == 2 && v.minor != p.tokenMinor)) {
    add(4532, -1, fmt::format("the bytecode is {} but the target is {}", v.Name(), p.name));
    return r;
  }
  int phase = 0;
  // Dependent reads, per component of each temporary: the order of the texture read its contents depend on
  // (-1 none). A write replaces the components it writes (docs/isa-and-profiles.md "Dependent reads").
  std::map<int, std::array<int, 4>> texOrder;
  std::set<int> written;
  std::vector<int> samplerDims;  // s# -> coordinate components a texld reads (2d 2, cube/volume 3; 4 unknown)
  for (const isa::Instruction& in : prog.code)
    if (in.op == isa::Opcode::Dcl && in.dst.type == isa::RegType::Sampler) {
      if (in.dst.index >= samplerDims.size()) samplerDims.resize(size_t(in.dst.index) + 1, 4);
      samplerDims[in.dst.index] = in.samplerType == isa::SamplerType::Tex2D ? 2
                                  : in.samplerType == isa::SamplerType::Unknown ? 4 : 3;
    }
  const std::vector<bool> cubes = CubeSamplers(prog);
  int maxR = -1, maxC = -1, maxI = -1, maxB = -1, maxV = -1, maxT = -1, maxS = -1;
  for (size_t k = 0; k < prog.code.size(); ++k) {
    const isa::Instruction& in = prog.code[k];
    const int at = int(k);
    if (in.op == isa::Opcode::Phase) {
      phase = 1;
      continue;
    }
    const isa::OpInfo* info = isa::FindOp(uint16_t(in.op));
    if (!info) continue;
    // ---- availability, including the profile's capability bits ----
    bool available = isa::Available(*info, v);
    std::string why;
    using isa::Opcode;
    bool predicationOp = in.op == Opcode::Setp || in.op == Opcode::Breakp || in.predicated;
    bool gradientOp = in.op == Opcode::Dsx || in.op == Opcode::Dsy || in.op == Opcode::Texldd;
    bool staticFlow = in.op == Opcode::If || in.op == Opcode::Rep || in.op == Opcode::Loop || in.op == Opcode::Call ||
                      in.op == Opcode::Callnz || in.op == Opcode::Label || in.op == Opcode::Ret;
    bool dynamicFlow = in.op == Opcode::Ifc || in.op == Opcode::Breakc || in.op == Opcode::Break;
    if (available && predicationOp && !p.predication) available = false, why = "predication";
    if (available && gradientOp && !p.gradients) available = false, why = "gradient instructions";
    if (available && staticFlow && p.flow < 1) available = false, why = "flow control";
    if (available && dynamicFlow && p.flow < 2) available = false, why = "dynamic flow control";
    if (!available) {
      add(4532, at, fmt::format("cannot map expression to {} shader instruction set: '{}' is not available in {}{}",
                                StageWord(p), isa::FormatInstruction(in, v), p.name,
                                why.empty() ? "" : fmt::format(" (no {})", why)));
    }
    // ---- slots ----
    int cost = Cost(in, prog, p, cubes);
    switch (info->kind) {
      case isa::OpKind::Arith: u.arithmetic += cost; u.phaseArithmetic[size_t(phase)] += cost; break;
      case isa::OpKind::Texture: u.texture += cost; u.phaseTexture[size_t(phase)] += cost; break;
      case isa::OpKind::Flow: u.flow += cost; break;
      case isa::OpKind::Decl: break;
    }
    // ---- registers ----
    auto note = [&](isa::RegType t, int index) {
      switch (t) {
        case isa::RegType::Temp: maxR = std::max(maxR, index); break;
        case isa::RegType::Const: maxC = std::max(maxC, index); break;
        case isa::RegType::Const2: maxC = std::max(maxC, index + 2048); break;
        case isa::RegType::ConstInt: maxI = std::max(maxI, index); break;
        case isa::RegType::ConstBool: maxB = std::max(maxB, index); break;
        case isa::RegType::Input: maxV = std::max(maxV, index); break;
        case isa::RegType::Texture:  // a0 in vertex shaders
          if (p.IsPixel()) maxT = std::max(maxT, index);
          break;
        case isa::RegType::Sampler: maxS = std::max(maxS, index); break;
        default: break;
      }
    };
    if (in.hasDst) note(in.dst.type, in.dst.index);
    for (const isa::Src& s : in.srcs) note(s.type, s.index);
    if (in.op == Opcode::Dcl || in.op == Opcode::Def || in.op == Opcode::Defi || in.op == Opcode::Defb) continue;
    // ---- read ports ----
    struct Port {
      isa::RegType type;
      int limit;
      const char* what;
    };
    const Port ports[] = {{isa::RegType::Const, p.constReadPorts, "constant"},
                          {isa::RegType::Input, p.inputReadPorts, "input"},
                          {isa::RegType::Temp, p.tempReadPorts, "temporary"},
                          {isa::RegType::Texture, p.IsPixel() ? p.texReadPorts : 0, "texture coordinate"}};
    for (const Port& port : ports) {
      if (port.limit <= 0) continue;
      std::set<int> distinct;
      // SM2 sincos reads its two D3DSINCOSCONST registers outside the limit (fxc's sincos r1.xy, r0.x, c23, c24)
      size_t counted = in.op == Opcode::Sincos ? std::min<size_t>(1, in.srcs.size()) : in.srcs.size();
      for (size_t si = 0; si < counted; ++si)
        if (in.srcs[si].type == port.type) distinct.insert(in.srcs[si].index);
      if (int(distinct.size()) > port.limit)
        add(4562, at, fmt::format("'{}' reads {} different {} registers ({}). Max. allowed by the target ({}) is {}.",
                                  isa::FormatInstruction(in, v), distinct.size(), port.what, distinct.size(), p.name, port.limit));
    }
    // ---- swizzles and modifiers ----
    bool componentWise = info->kind == isa::OpKind::Arith && in.op != Opcode::Dp3 && in.op != Opcode::Dp4 &&
                         in.op != Opcode::Dp2add && in.op != Opcode::Nrm && in.op != Opcode::Crs;
    if (p.IsPixel() && !p.arbitrarySwizzle && p.major >= 2) {
      for (const isa::Src& s : in.srcs) {
        if (s.type == isa::RegType::Sampler) continue;
        std::array<int, 4> want{};
        for (int l = 0; l < 4; ++l) {
          bool used = componentWise ? (in.dst.mask & (1 << l)) != 0 : (in.op != Opcode::Dp3 && in.op != Opcode::Nrm && in.op != Opcode::Crs) || l < 3;
          want[size_t(l)] = used ? isa::SwizzleComp(s.swizzle, l) : -1;
        }
        if (!isa::IsPs20Swizzle(want))
          add(4565, at, fmt::format("'{}' uses a swizzle {} does not have (no arbitrary swizzle)", isa::FormatInstruction(in, v), p.name));
      }
    }
    if (p.IsPixel() && p.major == 1)
      for (const isa::Src& s : in.srcs) {
        int c0 = isa::SwizzleComp(s.swizzle, 0);
        bool replicate = true;
        for (int l = 1; l < 4; ++l) replicate = replicate && isa::SwizzleComp(s.swizzle, l) == c0;
        if (s.swizzle != isa::kSwizzleIdentity && !replicate)
          add(4565, at, fmt::format("'{}' uses a swizzle {} does not have (identity or replicate only)", isa::FormatInstruction(in, v), p.name));
      }
    if (in.hasDst && p.IsPixel() && p.major == 1 && p.minor < 4 && info->kind == isa::OpKind::Arith &&
        in.dst.mask != 0xF && in.dst.mask != 0x7 && in.dst.mask != 0x8)
      add(4565, at, fmt::format("'{}' uses a write mask {} does not have (.rgba, .rgb or .a only)", isa::FormatInstruction(in, v), p.name));
    if (in.hasDst) {
      const isa::Dst& d = in.dst;
      if (d.shift && !(p.IsPixel() && p.major == 1))
        add(4566, at, fmt::format("'{}': result shift modifiers exist only in ps_1_x", isa::FormatInstruction(in, v)));
      if ((d.shift == 3 || d.shift < -1) && !(p.IsPixel() && p.major == 1 && p.minor == 4))
        add(4566, at, fmt::format("'{}': _x8, _d4 and _d8 exist only in ps_1_4", isa::FormatInstruction(in, v)));
      if (d.pp && !p.IsPixel()) add(4566, at, fmt::format("'{}': _pp exists only in pixel shaders", isa::FormatInstruction(in, v)));
      if (d.sat && (in.op == Opcode::Frc || in.op == Opcode::Sincos || info->kind == isa::OpKind::Texture) && p.major >= 2)
        add(4566, at, fmt::format("'{}': _sat is not allowed on {}", isa::FormatInstruction(in, v), info->mnemonic));
      if (d.sat && p.IsPixel() && p.major == 2 && (d.type == isa::RegType::ColorOut || d.type == isa::RegType::DepthOut))
        add(4566, at, fmt::format("'{}': {} does not allow _sat on writes to oC#/oDepth", isa::FormatInstruction(in, v), p.name));
    }
    for (const isa::Src& s : in.srcs) {
      using isa::SrcMod;
      bool ps1 = p.IsPixel() && p.major == 1;
      bool ps1Only = s.mod == SrcMod::Bias || s.mod == SrcMod::BiasNeg || s.mod == SrcMod::Sign || s.mod == SrcMod::SignNeg ||
                     s.mod == SrcMod::Comp || s.mod == SrcMod::X2 || s.mod == SrcMod::X2Neg;
      if (ps1Only && !ps1)
        add(4566, at, fmt::format("'{}': bias, _bx2, 1-x and _x2 source modifiers exist only in ps_1_x", isa::FormatInstruction(in, v)));
      if ((s.mod == SrcMod::Abs || s.mod == SrcMod::AbsNeg) && p.major < 3)
        add(4566, at, fmt::format("'{}': the _abs source modifier needs shader model 3", isa::FormatInstruction(in, v)));
    }
    // ---- dependent texture reads (ps_2_0: at most third order) ----
    if (p.IsPixel() && p.major >= 2) {
      // the order of what `s` reads through its swizzle in the components of `mask` (bit k: swizzle slot k)
      auto orderOf = [&](const isa::Src& s, unsigned mask) {
        if (s.type != isa::RegType::Temp) return -1;
        auto it = texOrder.find(s.index);
        if (it == texOrder.end()) return -1;
        int o = -1;
        for (int slot = 0; slot < 4; ++slot)
          if (mask & (1u << slot)) o = std::max(o, it->second[size_t((s.swizzle >> (2 * slot)) & 3)]);
        return o;
      };
      if (info->kind == isa::OpKind::Texture && in.op != Opcode::Texkill && !in.srcs.empty()) {
        // the coordinate components the read uses: the sampler's dimension, .w for texldp/texldb; texldd's
        // gradients and texldl's lod as well
        int dims = 4;
        if (in.srcs.size() > 1 && in.srcs[1].type == isa::RegType::Sampler && in.srcs[1].index < samplerDims.size())
          dims = samplerDims[in.srcs[1].index];
        unsigned used = (1u << dims) - 1;
        if (in.control != 0 || in.op == Opcode::Texldl) used |= 8u;
        int order = 0;
        const isa::Src& c = in.srcs[0];
        if (c.type == isa::RegType::Temp) order = std::max(1, orderOf(c, used) + 1);
        for (size_t g = 2; g < in.srcs.size(); ++g)
          if (in.srcs[g].type == isa::RegType::Temp) order = std::max(order, std::max(1, orderOf(in.srcs[g], used) + 1));
        if (written.count(in.dst.index)) order = std::max(order, 1);  // "dst was previously written": first order
        u.dependentReadOrder = std::max(u.dependentReadOrder, order);
        if (p.dependentReadOrder >= 0 && order > p.dependentReadOrder)
          add(4563, at, fmt::format("'{}' is a dependent texture read of order {}. Max. allowed by the target ({}) is {}.",
                                    isa::FormatInstruction(in, v), order, p.name, p.dependentReadOrder));
        texOrder[in.dst.index] = {order, order, order, order};
      } else if (in.hasDst && in.dst.type == isa::RegType::Temp) {
        // component-wise instructions read swizzle slot k for destination component k; the others (dp3, dp4,
        // nrm, crs, the scalar ones, ...) may read any slot of their sources
        const bool perComponent = in.op == Opcode::Mov || in.op == Opcode::Add || in.op == Opcode::Mul ||
                                  in.op == Opcode::Mad || in.op == Opcode::Min || in.op == Opcode::Max ||
                                  in.op == Opcode::Slt || in.op == Opcode::Sge || in.op == Opcode::Cmp ||
                                  in.op == Opcode::Lrp || in.op == Opcode::Frc || in.op == Opcode::Abs;
        std::array<int, 4> before{-1, -1, -1, -1};
        if (auto it = texOrder.find(in.dst.index); it != texOrder.end()) before = it->second;
        std::array<int, 4> after = before;
        bool any = false;
        for (int c = 0; c < 4; ++c) {
          if (!(in.dst.mask & (1u << c))) continue;
          int o = -1;
          for (const isa::Src& s : in.srcs) o = std::max(o, orderOf(s, perComponent ? 1u << c : 0xFu));
          after[size_t(c)] = in.predicated ? std::max(o, before[size_t(c)]) : o;  // (p0) keeps old values
          any = any || o >= 0 || before[size_t(c)] >= 0;
        }
        if (any) texOrder[in.dst.index] = after;
      }
      if (in.hasDst && in.dst.type == isa::RegType::Temp) written.insert(in.dst.index);
    }
  }
  std::vector<FlowViolation> flow;
  FlowUsage fu = MeasureFlow(prog, FlowLimitsOf(p), &flow);
  u.loopDepth = fu.loopDepth;
  u.staticIfDepth = fu.staticIfDepth;
  u.dynamicDepth = fu.dynamicDepth;
  u.staticFlowCount = fu.staticFlowCount;
  if (p.flow > 0)
    for (const FlowViolation& f : flow)
      add(4564, f.instruction, fmt::format("{}. Max. allowed by the target ({}) is {}.", f.what, p.name, f.limit));
  u.temps = maxR + 1;
  u.floatConsts = maxC + 1;
  u.intConsts = maxI + 1;
  u.boolConsts = maxB + 1;
  u.inputs = maxV + 1;
  u.texcoords = maxT + 1;
  u.samplers = maxS + 1;
  auto limit = [&](int used, int max, int code, const char* what) {
    if (used > max)
      add(code, -1, fmt::format("Compiled shader code uses too many {} ({}). Max. allowed by the target ({}) is {}.", what,
                                used, p.name, max));
  };
  limit(u.temps, p.temps, 4560, "temporary registers");
  limit(u.floatConsts, p.floatConsts, 4559, "constant registers");
  limit(u.intConsts, p.intConsts, 4559, "integer constant registers");
  limit(u.boolConsts, p.boolConsts, 4559, "boolean constant registers");
  limit(u.inputs, p.IsPixel() ? p.inputs : p.inputs, 4561, "input registers");
  if (p.IsPixel()) limit(u.texcoords, p.texcoords, 4561, "texture coordinate registers");
  limit(u.samplers, p.samplers, 4561, "samplers");
  if (p.slots >= 0) {
    if (p.phases == 2) {
      for (int ph = 0; ph < 2; ++ph) {
        if (u.phaseArithmetic[size_t(ph)] > p.arithSlots)
          add(5608, -1, fmt::format("Compiled shader code uses too many arithmetic instruction slots in phase {} ({}). Max. allowed by the target ({}) is {}.",
                                    ph + 1, u.phaseArithmetic[size_t(ph)], p.name, p.arithSlots));
        if (u.phaseTexture[size_t(ph)] > p.texSlots)
          add(5609, -1, fmt::format("Compiled shader code uses too many texture instruction slots in phase {} ({}). Max. allowed by the target ({}) is {}.",
                                    ph + 1, u.phaseTexture[size_t(ph)], p.name, p.texSlots));
      }
    } else if (p.arithSlots > 0) {
      if (u.arithmetic + u.flow > p.arithSlots)
        add(5608, -1, fmt::format("Compiled shader code uses too many arithmetic instruction slots ({}). Max. allowed by the target ({}) is {}.",
                                  u.arithmetic + u.flow, p.name, p.arithSlots));
      if (u.texture > p.texSlots)
        add(5609, -1, fmt::format("Compiled shader code uses too many texture instruction slots ({}). Max. allowed by the target ({}) is {}.",
                                  u.texture, p.name, p.texSlots));
    } else if (u.Total() > p.slots) {
      add(5608, -1, fmt::format("Compiled shader code uses too many instruction slots ({}). Max. allowed by the target ({}) is {}.",
                                u.Total(), p.name, p.slots));
    }
  }
  return r;
}

}  // namespace hlslc::profiles
