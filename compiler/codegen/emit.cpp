// Program, constant table (CTAB), /Fc listing and /Fh header.
#include <fmt/format.h>

#include <algorithm>
#include <cstring>
#include <functional>

#include "compiler/codegen/codegen.h"

namespace hlslc::codegen {

namespace {

// dcl_2d / dcl_cube / dcl_volume of a sampler: by its type; an untyped `sampler` by what samples it (D3D9 has
// no 1D texture type: sampler1D is a 2D texture of height 1).
// `member`: the sampler member of a struct uniform's sampler part (ir::Uniform::samplerMembers).
isa::SamplerType SamplerDeclType(const ir::Function& f, int uniform, int member = 0) {
  const ir::Uniform& u = f.uniforms[size_t(uniform)];
  ir::Uniform::Kind kind = u.kind;
  const std::string* typeText = &u.typeText;
  if (size_t(member) < u.samplerMembers.size()) {
    kind = u.samplerMembers[size_t(member)].kind;
    typeText = &u.samplerMembers[size_t(member)].typeText;
  }
  if (kind == ir::Uniform::Kind::SamplerCube) return isa::SamplerType::Cube;
  if (kind == ir::Uniform::Kind::Sampler3D) return isa::SamplerType::Volume;
  if (*typeText == "sampler" || *typeText == "SamplerState")
    for (const ir::Inst& in : f.insts)
      if (!in.dead && (in.op == ir::Op::Tex || in.op == ir::Op::TexGrad) && in.param == uniform &&
          ir::TexSamplerMember(in.param2) == member) {
        int d = ir::TexDimension(in.param2);
        if (d == ir::kTexCube) return isa::SamplerType::Cube;
        if (d == ir::kTexVolume) return isa::SamplerType::Volume;
      }
  return isa::SamplerType::Tex2D;
}

constexpr const char* kCreator = "hlslc 0.1.0";

isa::DclUsage UsageOf(const std::string& sem) {
  static const std::pair<const char*, isa::DclUsage> kMap[] = {
      {"POSITION", isa::DclUsage::Position}, {"BLENDWEIGHT", isa::DclUsage::BlendWeight},
      {"BLENDINDICES", isa::DclUsage::BlendIndices}, {"NORMAL", isa::DclUsage::Normal},
      {"PSIZE", isa::DclUsage::PSize}, {"TEXCOORD", isa::DclUsage::TexCoord}, {"TANGENT", isa::DclUsage::Tangent},
      {"BINORMAL", isa::DclUsage::Binormal}, {"TESSFACTOR", isa::DclUsage::TessFactor},
      {"POSITIONT", isa::DclUsage::PositionT}, {"COLOR", isa::DclUsage::Color}, {"FOG", isa::DclUsage::Fog},
      {"DEPTH", isa::DclUsage::Depth}, {"SAMPLE", isa::DclUsage::Sample}};
  for (auto& [n, u] : kMap)
    if (sem == n) return u;
  return isa::DclUsage::TexCoord;
}

struct Emitter {
  const ir::Function& f;
  const Selection& sel;
  const profiles::Profile& p;
  isa::Version v;

  int PhysComp(const Operand& o, int logical) const {
    if (logical < 0) return -1;
    if (o.kind == OperandKind::VReg) {
      const VReg& r = sel.vregs[o.id];
      return r.vector ? logical : r.comp;
    }
    return logical;
  }

  uint8_t Swizzle(const std::array<int8_t, 4>& lanes) const {
    std::array<int, 4> s{-1, -1, -1, -1};
    int first = -1;
    bool same = true;
    for (int l = 0; l < 4; ++l) {
      s[size_t(l)] = lanes[size_t(l)];
      if (lanes[size_t(l)] >= 0) {
        if (first < 0) first = lanes[size_t(l)];
        same = same && lanes[size_t(l)] == first;
      }
    }
    if (first < 0) return isa::kSwizzleIdentity;
    if (same) return isa::MakeSwizzle(first, first, first, first);
    // Unused lanes: identity when that keeps the swizzle simple, else repeat the previous lane.
    bool identityUsed = true;
    for (int l = 0; l < 4; ++l) identityUsed = identityUsed && (s[size_t(l)] < 0 || s[size_t(l)] == l);
    // ps_2_x without arbitrary swizzles: the unused lanes of .yzxw, .zxyw and .wzyx are those patterns' own
    // (r.yz = v.zy reads .wzyx), so the encoded swizzle is the legal one codegen chose
    std::array<int, 4> legal{};
    if (!identityUsed && !p.arbitrarySwizzle && p.IsPixel() && p.major == 2 && isa::Ps20SwizzleFor(s, legal))
      return isa::MakeSwizzle(legal[0], legal[1], legal[2], legal[3]);
    int last = first;
    for (int l = 0; l < 4; ++l) {
      if (s[size_t(l)] < 0) s[size_t(l)] = identityUsed || p.arbitrarySwizzle ? l : last;
      last = s[size_t(l)];
    }
    if (!identityUsed && !p.arbitrarySwizzle) {
      // keep the legal patterns intact (.yzxw / .zxyw need w in lane 3)
      if (lanes[3] < 0) s[3] = 3;
    }
    return isa::MakeSwizzle(s[0], s[1], s[2], s[3]);
  }

  isa::Src Src(const MInst& m, const Operand& o) const {
    isa::Src s;
    switch (o.kind) {
      case OperandKind::VReg:
        s.type = isa::RegType::Temp;
        s.index = uint16_t(sel.vregs[o.id].reg);
        break;
      case OperandKind::Input: {
        auto [type, reg] = InputRegister(f.inputs[o.id], p, sel.inputReg[o.id]);
        s.type = type;
        s.index = uint16_t(p.IsPixel() && p.major < 3 ? reg : sel.inputReg[o.id]);
        break;
      }
      case OperandKind::ConstReg:
        s.type = isa::RegType::Const;
        s.index = uint16_t(o.id);
        if (o.rel != RelKind::None) {  // c[a0.x + n] / c[aL + n]
          s.relative = true;
          s.relType = o.rel == RelKind::AL ? isa::RegType::Loop : isa::RegType::Addr;
          s.relIndex = 0;
          s.relSwizzle = o.rel == RelKind::AL ? isa::kSwizzleIdentity : isa::MakeSwizzle(0, 0, 0, 0);
        }
        break;
      case OperandKind::Sampler:
      case OperandKind::ConstInt:
      case OperandKind::ConstBool:
      case OperandKind::Predicate:
      case OperandKind::LoopCounter:
        s.type = o.kind == OperandKind::Sampler    ? isa::RegType::Sampler
                 : o.kind == OperandKind::ConstInt ? isa::RegType::ConstInt
                 : o.kind == OperandKind::ConstBool ? isa::RegType::ConstBool
                 : o.kind == OperandKind::Predicate ? isa::RegType::Predicate
                                                    : isa::RegType::Loop;
        s.index = uint16_t(o.id);
        s.swizzle = isa::kSwizzleIdentity;
        return s;
    }
    std::array<int8_t, 4> phys{-1, -1, -1, -1};
    if (m.componentWise) {
      for (int k = 0; k < 4; ++k) {
        if (!(m.dst.mask & (1 << k)) || o.lane[size_t(k)] < 0) continue;
        int lane = m.dst.isOutput || m.dst.isFixed ? k : PhysComp(Operand{OperandKind::VReg, m.dst.id, {}, false}, k);
        phys[size_t(lane)] = int8_t(PhysComp(o, o.lane[size_t(k)]));
      }
    } else {
      for (int l = 0; l < 4; ++l) phys[size_t(l)] = int8_t(PhysComp(o, o.lane[size_t(l)]));
    }
    s.swizzle = Swizzle(phys);
    // a texture coordinate (or texldd gradient) read in place: no swizzle (ps_2_x texld takes none; tex1D's
    // coordinate is the register's x, not x replicated)
    bool sample = m.op == isa::Opcode::Tex || m.op == isa::Opcode::Texldl || m.op == isa::Opcode::Texldd;
    bool inPlace = true;
    for (int l = 0; l < 4; ++l) inPlace = inPlace && (phys[size_t(l)] < 0 || phys[size_t(l)] == l);
    if (sample && inPlace) s.swizzle = isa::kSwizzleIdentity;
    s.mod = o.neg ? isa::SrcMod::Neg : isa::SrcMod::None;
    using isa::SrcMod;
    if (o.mod == SrcMod::Bias) s.mod = o.neg ? SrcMod::BiasNeg : SrcMod::Bias;
    if (o.mod == SrcMod::Sign) s.mod = o.neg ? SrcMod::SignNeg : SrcMod::Sign;
    if (o.mod == SrcMod::Comp) s.mod = SrcMod::Comp;
    return s;
  }

  isa::Dst Dst(const MInst& m) const {
    isa::Dst d;
    if (m.dst.isFixed) {
      d.type = m.dst.fixedType;
      d.index = uint16_t(m.dst.id);
      d.mask = m.dst.mask;
      d.sat = m.sat;
      return d;
    }
    if (m.dst.isOutput) {
      auto [type, reg] = OutputRegister(f.outputs[m.dst.id], p, sel.outputReg[m.dst.id]);
      d.type = type;
      d.index = uint16_t(reg);
      d.mask = m.dst.mask;
    } else {
      const VReg& r = sel.vregs[m.dst.id];
      d.type = isa::RegType::Temp;
      d.index = uint16_t(r.reg);
      d.mask = r.vector ? m.dst.mask : uint8_t(1 << r.comp);
    }
    d.sat = m.sat;
    d.shift = m.shift;
    d.pp = m.pp;
    return d;
  }

  isa::Program Build() const {
    isa::Program prog;
    prog.version = v;
    prog.code.reserve(sel.defs.size() + sel.defis.size() + f.inputs.size() + f.outputs.size() + sel.bindings.size() +
                      sel.code.size() + 1);
    for (const ConstDef& d : sel.defs) {
      isa::Instruction in;
      in.op = isa::Opcode::Def;
      in.hasDst = true;
      in.dst.type = isa::RegType::Const;
      in.dst.index = uint16_t(d.reg);
      std::memcpy(in.values.data(), d.v.data(), 16);
      prog.code.push_back(in);
    }
    for (const IntDef& d : sel.defis) {  // defi i#: a loop's constant count, start and step
      isa::Instruction in;
      in.op = isa::Opcode::Defi;
      in.hasDst = true;
      in.dst.type = isa::RegType::ConstInt;
      in.dst.index = uint16_t(d.reg);
      std::memcpy(in.values.data(), d.v.data(), 16);
      prog.code.push_back(in);
    }
    const bool ps2 = p.IsPixel() && p.major < 3;
    const bool ps1 = p.IsPixel() && p.major == 1;  // ps_1_x declares nothing
    for (size_t i = 0; i < f.inputs.size() && !ps1; ++i) {
      if (sel.inputReg[i] < 0) continue;
      isa::Instruction in;
      in.op = isa::Opcode::Dcl;
      in.hasDst = true;
      auto [type, reg] = InputRegister(f.inputs[i], p, sel.inputReg[i]);
      in.dst.type = type;
      in.dst.index = uint16_t(ps2 ? reg : sel.inputReg[i]);
      in.dst.mask = p.IsPixel() ? sel.inputMask[i] : 0xF;
      in.usage = UsageOf(f.inputs[i].semantic);
      in.usageIndex = uint8_t(f.inputs[i].index);
      in.dst.centroid = f.inputs[i].centroid;
      in.dst.pp = f.inputs[i].partial;
      if (type == isa::RegType::MiscType) {  // dcl vPos.xy / dcl vFace: no usage
        in.usage = isa::DclUsage::Position;
        in.usageIndex = 0;
        in.dst.mask = in.dst.index == 0 ? 0x3 : 0xF;
        in.dst.centroid = in.dst.pp = false;
      }
      prog.code.push_back(in);
    }
    if (p.major >= 3 && !p.IsPixel())
      for (size_t o = 0; o < f.outputs.size(); ++o) {
        isa::Instruction in;
        in.op = isa::Opcode::Dcl;
        in.hasDst = true;
        in.dst.type = isa::RegType::Output;
        in.dst.index = uint16_t(sel.outputReg[o]);
        in.dst.mask = f.outputs[o].semantic == "POSITION" ? 0xF : uint8_t((1 << f.outputs[o].width) - 1);
        in.usage = UsageOf(f.outputs[o].semantic);
        in.usageIndex = uint8_t(f.outputs[o].index);
        prog.code.push_back(in);
      }
    for (const RegisterBinding& b : sel.bindings) {
      if (b.set != 's' || ps1) continue;
      // a struct uniform's sampler part declares each of its members' samplers (the others one)
      for (int k = 0; k < std::max(1, int(f.uniforms[size_t(b.uniform)].samplerMembers.size())); ++k) {
        isa::Instruction in;
        in.op = isa::Opcode::Dcl;
        in.hasDst = true;
        in.dst.type = isa::RegType::Sampler;
        in.dst.index = uint16_t(b.reg + k);
        in.samplerType = SamplerDeclType(f, b.uniform, k);
        prog.code.push_back(in);
      }
    }
    for (const MInst& m : sel.code) {
      isa::Instruction in;
      in.op = m.op;
      if (m.op == isa::Opcode::Phase) {
        prog.code.push_back(in);
        continue;
      }
      if (m.op == isa::Opcode::Texkill) {
        in.hasDst = true;
        in.dst = Dst(m);
        prog.code.push_back(in);
        continue;
      }
      in.hasDst = m.hasDst;
      if (m.hasDst) in.dst = Dst(m);
      in.control = m.control;
      if (m.predicate) {  // (p0) / (!p0)
        in.predicated = true;
        in.predicate.type = isa::RegType::Predicate;
        in.predicate.index = 0;
        in.predicate.swizzle = isa::kSwizzleIdentity;
        in.predicate.mod = m.predicate < 0 ? isa::SrcMod::Not : isa::SrcMod::None;
      }
      for (const Operand& o : m.srcs) in.srcs.push_back(Src(m, o));
      prog.code.push_back(in);
    }
    if (p.IsPixel() && p.major == 1) CoIssue(prog);
    return prog;
  }

  // ps_1_x co-issue: an instruction writing only .rgb next to one writing only .a run in one slot ('+'), when the
  // second does not read what the first writes.
  static void CoIssue(isa::Program& prog) {
    auto pairable = [](const isa::Instruction& in) {
      const isa::OpInfo* info = isa::FindOp(uint16_t(in.op));
      return info && info->kind == isa::OpKind::Arith && in.hasDst && in.op != isa::Opcode::Dp4 &&
             in.op != isa::Opcode::Bem && in.op != isa::Opcode::Cmp && !in.coissue;
    };
    for (size_t k = 1; k < prog.code.size(); ++k) {
      isa::Instruction& a = prog.code[k - 1];
      isa::Instruction& b = prog.code[k];
      if (!pairable(a) || !pairable(b) || a.coissue) continue;
      bool split = (a.dst.mask == 0x7 && b.dst.mask == 0x8 && b.op != isa::Opcode::Dp3) ||
                   (a.dst.mask == 0x8 && b.dst.mask == 0x7 && a.op != isa::Opcode::Dp3);
      if (!split) continue;
      bool reads = false;
      for (const isa::Src& s : b.srcs) reads = reads || (s.type == a.dst.type && s.index == a.dst.index);
      if (reads) continue;
      b.coissue = true;
      ++k;  // a pair is complete
    }
  }
};

void Put16(std::vector<uint8_t>& b, size_t at, uint16_t v) {
  b[at] = uint8_t(v);
  b[at + 1] = uint8_t(v >> 8);
}
void Put32(std::vector<uint8_t>& b, size_t at, uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + size_t(i)] = uint8_t(v >> (8 * i));
}

// D3DXSHADER_CONSTANTTABLE: header (28 bytes), D3DXSHADER_CONSTANTINFO[n] (20 bytes), D3DXSHADER_TYPEINFO[n]
// (16 bytes), then strings. Offsets are relative to the table (after the 'CTAB' tag).
std::vector<uint32_t> ConstantTable(const ir::Function& f, const Selection& sel, const profiles::Profile& p) {
  std::vector<RegisterBinding> binds = sel.bindings;
  std::sort(binds.begin(), binds.end(), [&](const RegisterBinding& a, const RegisterBinding& b) {
    return f.uniforms[size_t(a.uniform)].name < f.uniforms[size_t(b.uniform)].name;
  });
  size_t n = binds.size();
  size_t infoAt = 28, typeAt = infoAt + 20 * n, strAt = typeAt + 16 * n;
  std::vector<uint8_t> b(strAt, 0);
  auto addString = [&](const std::string& s) {
    size_t at = b.size();
    b.insert(b.end(), s.begin(), s.end());
    b.push_back(0);
    while (b.size() % 4) b.push_back(0xAB);
    return uint32_t(at);
  };
  Put32(b, 0, 28);
  Put32(b, 12, uint32_t(n));
  Put32(b, 16, uint32_t(infoAt));
  Put32(b, 20, 0);
  Put32(b, 8, p.Version().Token());
  for (size_t i = 0; i < n; ++i) {
    const ir::Uniform& u = f.uniforms[size_t(binds[i].uniform)];
    size_t at = infoAt + 20 * i;
    // D3DXREGISTER_SET of the register the uniform is bound in: BOOL 0, INT4 1, FLOAT4 2, SAMPLER 3
    uint16_t set = binds[i].set == 's' ? 3 : binds[i].set == 'b' ? 0 : binds[i].set == 'i' ? 1 : 2;
    Put16(b, at + 4, set);
    Put16(b, at + 6, uint16_t(binds[i].reg));
    Put16(b, at + 8, uint16_t(binds[i].count));
    Put32(b, at + 12, uint32_t(typeAt + 16 * i));
    size_t t = typeAt + 16 * i;
    uint16_t cls = uint16_t(u.cls), type = 3;
    switch (u.kind) {
      case ir::Uniform::Kind::Float: type = 3; break;
      case ir::Uniform::Kind::Int: type = 2; break;
      case ir::Uniform::Kind::Bool: type = 1; break;
      case ir::Uniform::Kind::Sampler2D: type = 12; break;
      case ir::Uniform::Kind::SamplerCube: type = 14; break;
      case ir::Uniform::Kind::Sampler: type = 10; break;
      case ir::Uniform::Kind::Sampler1D: type = 11; break;
      case ir::Uniform::Kind::Sampler3D: type = 13; break;
    }
    // An untyped `sampler` takes its type from what samples it, as its dcl does (Wine's d3dcompiler constant-table
    // test, checked against the native compiler: `sampler m` read by tex3D is D3DXPT_SAMPLER3D; read by tex2D,
    // SAMPLER2D)
    if (u.cls == ir::Uniform::Class::Object && type == 12) {
      isa::SamplerType st = SamplerDeclType(f, binds[i].uniform);
      if (st == isa::SamplerType::Volume) type = 13;
      if (st == isa::SamplerType::Cube) type = 14;
    }
    Put16(b, t, cls);
    Put16(b, t + 2, type);
    Put16(b, t + 4, uint16_t(u.cls == ir::Uniform::Class::Object ? 1 : u.rows));
    Put16(b, t + 6, uint16_t(u.cls == ir::Uniform::Class::Object ? 1 : u.cols));
    Put16(b, t + 8, uint16_t(u.elements));
  }
  // Struct members: D3DXSHADER_STRUCTMEMBERINFO[m] (name, type info; 8 bytes) and the members' type infos
  // (16 bytes), after the uniforms' type infos; StructMembers and StructMemberInfo of the struct's type info.
  std::vector<std::pair<size_t, const std::string*>> memberNames;
  // the members of a struct type info at `t`: their infos and type infos appended; a struct member's own members
  // after them (recursively)
  std::function<void(size_t, const std::vector<ir::Uniform::Member>&)> writeMembers =
      [&](size_t t, const std::vector<ir::Uniform::Member>& ms) {
        size_t m = ms.size();
        Put16(b, t, 5);      // D3DXPC_STRUCT
        Put16(b, t + 2, 0);  // D3DXPT_VOID
        size_t infos = b.size(), types = infos + 8 * m;
        b.resize(types + 16 * m, 0);
        Put16(b, t + 10, uint16_t(m));
        Put32(b, t + 12, uint32_t(infos));
        for (size_t k = 0; k < m; ++k) {
          const ir::Uniform::Member& mb = ms[k];
          size_t mt = types + 16 * k;
          Put32(b, infos + 8 * k + 4, uint32_t(mt));
          memberNames.push_back({infos + 8 * k, &mb.name});
          Put16(b, mt + 4, uint16_t(mb.rows));
          Put16(b, mt + 6, uint16_t(mb.cols));
          Put16(b, mt + 8, uint16_t(mb.elements));
          if (!mb.members.empty()) {
            writeMembers(mt, mb.members);
          } else {
            Put16(b, mt, uint16_t(mb.cls));
            Put16(b, mt + 2, uint16_t(mb.type));  // D3DXPT_FLOAT / INT / BOOL
          }
        }
      };
  for (size_t i = 0; i < n; ++i) {
    const ir::Uniform& u = f.uniforms[size_t(binds[i].uniform)];
    if (!u.members.empty()) writeMembers(typeAt + 16 * i, u.members);
  }
  for (size_t i = 0; i < n; ++i) Put32(b, infoAt + 20 * i, addString(f.uniforms[size_t(binds[i].uniform)].name));
  for (auto& [at, name] : memberNames) Put32(b, at, addString(*name));
  Put32(b, 24, addString(p.name));
  Put32(b, 4, addString(kCreator));
  std::vector<uint32_t> words(1 + b.size() / 4);
  words[0] = 0x42415443;  // 'CTAB'
  std::memcpy(words.data() + 1, b.data(), b.size());
  return words;
}

std::string TypeText(const ir::Uniform& u) {
  std::string t = u.typeText;
  if (u.cls == ir::Uniform::Class::MatrixRows) t = "row_major " + t;
  return t;
}

}  // namespace

Output Emit(const ir::Function& f, const Selection& sel, const profiles::Profile& profile,
            const std::string& commandLine, bool partialPrecision) {
  Emitter e{f, sel, profile, profile.Version()};
  Output out;
  out.program = e.Build();
  // Build() emits defs and dcls, then one instruction per MInst, in order.
  out.locs.assign(out.program.code.size() - sel.code.size(), SourceLoc{});
  for (const MInst& m : sel.code) out.locs.push_back(m.loc);
  if (partialPrecision && profile.IsPixel() && profile.major >= 2)
    for (isa::Instruction& in : out.program.code)
      if (in.hasDst && in.op != isa::Opcode::Def && in.op != isa::Opcode::Dcl && in.op != isa::Opcode::Texkill)
        in.dst.pp = true;
  out.program.comments.push_back(ConstantTable(f, sel, profile));
  out.tokens = isa::Encode(out.program);
  out.slots = isa::CountSlots(out.program);

  std::string L = "//\n// Generated by " + std::string(kCreator) + "\n//\n";
  if (!commandLine.empty()) L += "//   " + commandLine + "\n//\n";
  if (!sel.bindings.empty()) {
    std::vector<const RegisterBinding*> byName;
    for (const RegisterBinding& b : sel.bindings) byName.push_back(&b);
    std::sort(byName.begin(), byName.end(), [&](auto* a, auto* b) {
      return f.uniforms[size_t(a->uniform)].name < f.uniforms[size_t(b->uniform)].name;
    });
    L += "//\n// Parameters:\n//\n";
    for (size_t i = 0; i < byName.size(); ++i) {
      const RegisterBinding* b = byName[i];
      const ir::Uniform& u = f.uniforms[size_t(b->uniform)];
      // a struct with sampler members is two bindings (c# and s#) of one parameter: listed once
      if (i > 0 && f.uniforms[size_t(byName[i - 1]->uniform)].name == u.name) continue;
      std::string dims = u.elements > 1 ? fmt::format("[{}]", u.elements) : "";
      if (!u.members.empty()) {  // as fxc prints a struct parameter
        if (b != byName.front()) L += "//\n";
        L += "//   struct\n//   {\n";
        for (const ir::Uniform::Member& m : u.members)
          L += fmt::format("//       {}{} {}{};\n", m.cls == ir::Uniform::Class::MatrixRows ? "row_major " : "", m.typeText,
                           m.name, m.elements > 1 ? fmt::format("[{}]", m.elements) : "");
        L += fmt::format("//\n//   }} {}{};\n", u.name, dims);
        continue;
      }
      L += fmt::format("//   {} {}{};\n", TypeText(u), u.name, dims);
    }
    size_t w = 4;
    for (const RegisterBinding& b : sel.bindings) w = std::max(w, f.uniforms[size_t(b.uniform)].name.size());
    L += "//\n//\n// Registers:\n//\n";
    L += fmt::format("//   {:<{}} Reg   Size\n", "Name", w);
    L += fmt::format("//   {} ----- ----\n", std::string(w, '-'));
    for (const RegisterBinding& b : sel.bindings)
      L += fmt::format("//   {:<{}} {:<5} {:>4}\n", f.uniforms[size_t(b.uniform)].name, w, fmt::format("{}{}", b.set, b.reg),
                       b.count);
    L += "//\n";
  }
  L += "\n" + isa::Disassemble(out.program);
  const isa::SlotCount& s = out.slots;
  int total = s.Total();
  if (profile.IsPixel() && s.texture > 0)
    L += fmt::format("\n// approximately {} instruction slots used ({} texture, {} arithmetic)\n", total, s.texture,
                     s.arithmetic + s.flow);
  else
    L += fmt::format("\n// approximately {} instruction slot{} used\n", total, total == 1 ? "" : "s");
  out.listing = L;
  return out;
}

std::string HeaderFile(const Output& out, const std::string& name) {
  std::string h = "#if 0\n" + out.listing + "#endif\n\nconst BYTE " + name + "[] =\n{\n";
  std::vector<uint8_t> bytes(out.tokens.size() * 4);
  std::memcpy(bytes.data(), out.tokens.data(), bytes.size());
  // fxc's layout: six bytes a line, "    " + "{:>3}, " each, the last without a comma
  for (size_t i = 0; i < bytes.size(); ++i) {
    if (i % 6 == 0) h += "    ";
    h += fmt::format("{:>3}", bytes[i]);
    if (i + 1 < bytes.size()) h += ", ";
    if (i % 6 == 5 || i + 1 == bytes.size()) h += "\n";
  }
  h += "};\n";
  return h;
}

}  // namespace hlslc::codegen
