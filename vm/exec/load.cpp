// Bytecode -> pre-decoded program, with the validation that must pass before anything executes.
#include <fmt/format.h>

#include <cstring>

#include "profiles/check.h"
#include "vm/exec/machine.h"

namespace hlslc::vm {

namespace {

struct Limits {
  int temps, consts, inputs, textures, outputs, colors, samplers, ints, bools, attrOut;
};

Limits LimitsFor(isa::Version v) {
  if (!v.IsPixel()) {
    int temps = v.major == 3 ? 32 : (v.minor ? 32 : 12);
    return {temps, 8192, 16, 0, v.major == 3 ? 12 : 8, 0, v.major == 3 ? 4 : 0, v.major >= 2 ? 2048 : 0,
            v.major >= 2 ? 2048 : 0, 2};
  }
  if (v.major == 1) return {v.minor == 4 ? 6 : 2, 8, 2, v.minor == 4 ? 6 : 4, 0, 0, v.minor == 4 ? 6 : 4, 0, 0, 0};
  if (v.major == 2) return {v.minor ? 32 : 12, 8192, 2, 8, 0, 4, 16, 2048, 2048, 0};
  return {32, 8192, 10, 0, 0, 4, 16, 2048, 2048, 0};
}

bool MapFile(isa::RegType t, isa::Version v, File& f, int& offset) {
  offset = 0;
  switch (t) {
    case isa::RegType::Temp: f = File::Temp; return true;
    case isa::RegType::Input: f = File::Input; return true;
    case isa::RegType::Const: f = File::Const; return true;
    case isa::RegType::Const2: f = File::Const; offset = 2048; return true;
    case isa::RegType::Const3: f = File::Const; offset = 4096; return true;
    case isa::RegType::Const4: f = File::Const; offset = 6144; return true;
    case isa::RegType::Addr: f = v.IsPixel() ? File::Texture : File::Addr; return true;
    case isa::RegType::RastOut: f = File::RastOut; return true;
    case isa::RegType::AttrOut: f = File::AttrOut; return true;
    case isa::RegType::TexCrdOut: f = File::Output; return true;
    case isa::RegType::ConstInt: f = File::ConstInt; return true;
    case isa::RegType::ColorOut: f = File::ColorOut; return true;
    case isa::RegType::DepthOut: f = File::DepthOut; return true;
    case isa::RegType::Sampler: f = File::Sampler; return true;
    case isa::RegType::ConstBool: f = File::ConstBool; return true;
    case isa::RegType::Loop: f = File::Loop; return true;
    case isa::RegType::MiscType: f = File::Misc; return true;
    case isa::RegType::Label: f = File::Label; return true;
    case isa::RegType::Predicate: f = File::Predicate; return true;
    default: return false;
  }
}

int FileSize(File f, const Limits& l) {
  switch (f) {
    case File::Temp: return l.temps;
    case File::Input: return l.inputs;
    case File::Texture: return l.textures;
    case File::Const: return l.consts;
    case File::ConstInt: return l.ints;
    case File::ConstBool: return l.bools;
    case File::Sampler: return l.samplers;
    case File::RastOut: return 3;
    case File::AttrOut: return l.attrOut;
    case File::Output: return l.outputs;
    case File::ColorOut: return l.colors;
    case File::DepthOut: return 1;
    case File::Addr: return 1;
    case File::Loop: return 1;
    case File::Predicate: return 1;
    case File::Misc: return 2;
    case File::Label: return 2048;
  }
  return 0;
}

}  // namespace

std::optional<Program> Load(std::span<const uint32_t> tokens, std::string& error) {
  isa::DecodeError de;
  auto decoded = isa::Decode(tokens, de);
  if (!decoded) {
    error = fmt::format("token {}: {}", de.tokenOffset, de.message);
    return std::nullopt;
  }
  Program p;
  p.version = decoded->version;
  // Flow-control nesting within what the version allows (profiles/profiles.def, the checker's data).
  std::vector<profiles::FlowViolation> flow;
  profiles::MeasureFlow(*decoded, profiles::FlowLimitsFor(p.version), &flow);
  if (!flow.empty()) {
    const isa::Instruction& bad = decoded->code[size_t(flow[0].instruction)];
    error = fmt::format("token {}: '{}': {}; {} allows {}", bad.tokenOffset, isa::FormatInstruction(bad, p.version),
                        flow[0].what, p.version.Name(), flow[0].limit);
    return std::nullopt;
  }
  const Limits lim = LimitsFor(p.version);
  std::vector<int> labels(2048, -1);
  auto regOk = [&](isa::RegType t, int index, File& f, int& idx, size_t instIndex) {
    size_t at = decoded->code[instIndex].tokenOffset;
    int offset;
    if (!MapFile(t, p.version, f, offset)) {
      error = fmt::format("token {}: register type {} is not supported", at, int(t));
      return false;
    }
    idx = index + offset;
    if (idx >= FileSize(f, lim)) {
      error = fmt::format("token {}: register {} is out of range for {}", at,
                          isa::FormatRegister(t, uint16_t(index), p.version), p.version.Name());
      return false;
    }
    return true;
  };
  std::vector<int> stack;  // flow-control opening instructions
  for (size_t at = 0; at < decoded->code.size(); ++at) {
    const isa::Instruction& in = decoded->code[at];
    if (in.op == isa::Opcode::Phase) continue;
    File f;
    int idx;
    if (in.op == isa::Opcode::Dcl) {
      if (!regOk(in.dst.type, in.dst.index, f, idx, at)) return std::nullopt;
      // Only inputs, outputs, samplers and vPos/vFace are declared (a dcl of c#, i# or l# would become a varying).
      if (f != File::Input && f != File::Texture && f != File::Sampler && f != File::Output && f != File::Misc) {
        error = fmt::format("token {}: '{}' declares a register that is not an input, an output or a sampler",
                            in.tokenOffset, isa::FormatInstruction(in, p.version));
        return std::nullopt;
      }
      p.decls.push_back({f, idx, in.usage, in.usageIndex, in.dst.mask, in.samplerType, in.dst.pp});
      continue;
    }
    if (in.op == isa::Opcode::Def || in.op == isa::Opcode::Defi || in.op == isa::Opcode::Defb) {
      if (!regOk(in.dst.type, in.dst.index, f, idx, at)) return std::nullopt;
      if (in.op == isa::Opcode::Def) {
        std::array<float, 4> v;
        std::memcpy(v.data(), in.values.data(), 16);
        p.defs.push_back({idx, v});
      } else if (in.op == isa::Opcode::Defi) {
        std::array<int32_t, 4> v;
        std::memcpy(v.data(), in.values.data(), 16);
        p.defis.push_back({idx, v});
      } else {
        p.defbs.push_back({idx, in.values[0] != 0});
      }
      continue;
    }
    XInst x;
    x.op = in.op;
    x.control = in.control;
    if (in.hasDst) {
      if (!regOk(in.dst.type, in.dst.index, f, idx, at)) return std::nullopt;
      if (f == File::Const || f == File::ConstInt || f == File::ConstBool || f == File::Sampler || f == File::Label) {
        error = fmt::format("token {}: '{}' writes a read-only register", in.tokenOffset, isa::FormatInstruction(in, p.version));
        return std::nullopt;
      }
      x.dst = {f, uint16_t(idx), in.dst.mask, in.dst.sat, in.dst.pp, in.dst.shift};
    }
    if (in.srcs.size() > 4) {
      error = fmt::format("token {}: too many operands", in.tokenOffset);
      return std::nullopt;
    }
    auto src = [&](const isa::Src& s, XSrc& out, size_t k) {
      if (!regOk(s.type, s.index, f, idx, at)) return false;
      // A label is only the target of call/callnz, a sampler only the sampler operand of a texture read: as the
      // source of arithmetic they name no register file the machine has.
      bool call = (in.op == isa::Opcode::Call || in.op == isa::Opcode::Callnz) && k == 0;
      bool sample = (in.op == isa::Opcode::Tex || in.op == isa::Opcode::Texldd || in.op == isa::Opcode::Texldl) && k == 1;
      bool label = in.op == isa::Opcode::Label && k == 0;
      if ((f == File::Label && !call && !label) || (f == File::Sampler && !sample) || ((call || label) && f != File::Label)) {
        error = fmt::format("token {}: '{}' cannot read {} here", in.tokenOffset, isa::FormatInstruction(in, p.version),
                            isa::FormatRegister(s.type, s.index, p.version));
        return false;
      }
      out.file = f;
      out.index = uint16_t(idx);
      for (int c = 0; c < 4; ++c) out.swz[size_t(c)] = uint8_t(isa::SwizzleComp(s.swizzle, c));
      out.mod = s.mod;
      out.relative = s.relative;
      if (s.relative) {
        File rf;
        int ri;
        if (p.version.major >= 2) {
          if (!regOk(s.relType, s.relIndex, rf, ri, at)) return false;
          out.relFile = rf;
          out.relComp = uint8_t(isa::SwizzleComp(s.relSwizzle, 0));
        } else {
          out.relFile = File::Addr;
          out.relComp = 0;
        }
      }
      return true;
    };
    x.nsrc = uint8_t(in.srcs.size());
    for (size_t k = 0; k < in.srcs.size(); ++k)
      if (!src(in.srcs[k], x.src[k], k)) return std::nullopt;
    if (in.predicated) {
      x.predicated = true;
      if (!src(in.predicate, x.pred, 99)) return std::nullopt;
    }
    int pc = int(p.code.size());
    switch (in.op) {
      case isa::Opcode::If:
      case isa::Opcode::Ifc:
      case isa::Opcode::Loop:
      case isa::Opcode::Rep: stack.push_back(pc); break;
      case isa::Opcode::Else:
        if (stack.empty() || (p.code[size_t(stack.back())].op != isa::Opcode::If && p.code[size_t(stack.back())].op != isa::Opcode::Ifc)) {
          error = fmt::format("token {}: else without if", in.tokenOffset);
          return std::nullopt;
        }
        p.code[size_t(stack.back())].target = pc;
        stack.back() = pc;
        break;
      case isa::Opcode::Endif:
      case isa::Opcode::Endloop:
      case isa::Opcode::Endrep: {
        if (stack.empty()) {
          error = fmt::format("token {}: unbalanced flow control", in.tokenOffset);
          return std::nullopt;
        }
        isa::Opcode open = p.code[size_t(stack.back())].op;
        bool ok = (in.op == isa::Opcode::Endif && (open == isa::Opcode::If || open == isa::Opcode::Ifc || open == isa::Opcode::Else)) ||
                  (in.op == isa::Opcode::Endloop && open == isa::Opcode::Loop) ||
                  (in.op == isa::Opcode::Endrep && open == isa::Opcode::Rep);
        if (!ok) {
          error = fmt::format("token {}: '{}' does not close the open block", in.tokenOffset, isa::FindOp(uint16_t(in.op))->mnemonic);
          return std::nullopt;
        }
        p.code[size_t(stack.back())].target = pc;
        x.target = stack.back();
        stack.pop_back();
        break;
      }
      case isa::Opcode::Break:
      case isa::Opcode::Breakc:
      case isa::Opcode::Breakp: {
        bool inLoop = false;
        for (int s : stack) inLoop = inLoop || p.code[size_t(s)].op == isa::Opcode::Loop || p.code[size_t(s)].op == isa::Opcode::Rep;
        if (!inLoop) {
          error = fmt::format("token {}: break outside a loop", in.tokenOffset);
          return std::nullopt;
        }
        break;
      }
      case isa::Opcode::Label:
        if (x.nsrc == 1) labels[x.src[0].index] = pc;
        break;
      default: break;
    }
    p.code.push_back(x);
  }
  if (!stack.empty()) {
    error = "unbalanced flow control: a block is not closed";
    return std::nullopt;
  }
  // ps_1_x declares nothing: its inputs are the t# the texture-address instructions use and the v# it reads.
  if (p.version.IsPixel() && p.version.major == 1) {
    std::vector<bool> t(8, false), v(2, false), s(8, false);
    for (const XInst& x : p.code) {
      bool texAddr = x.op == isa::Opcode::Texcoord || x.op == isa::Opcode::Tex || x.op == isa::Opcode::Texkill ||
                     (x.op >= isa::Opcode::Texbem && x.op <= isa::Opcode::Texm3x3vspec);
      if (texAddr && x.dst.file == File::Texture) t[x.dst.index] = true;
      if (x.op == isa::Opcode::Tex) s[x.dst.index] = true;
      for (int k = 0; k < x.nsrc; ++k) {
        if (x.src[size_t(k)].file == File::Texture) t[x.src[size_t(k)].index] = true;
        if (x.src[size_t(k)].file == File::Input) v[x.src[size_t(k)].index] = true;
      }
    }
    for (int n = 0; n < 8; ++n)
      if (t[size_t(n)]) p.decls.push_back({File::Texture, n, isa::DclUsage::TexCoord, n, 0xF, isa::SamplerType::Unknown});
    for (int n = 0; n < 2; ++n)
      if (v[size_t(n)]) p.decls.push_back({File::Input, n, isa::DclUsage::Color, n, 0xF, isa::SamplerType::Unknown});
    for (int n = 0; n < 8; ++n)
      if (s[size_t(n)]) p.decls.push_back({File::Sampler, n, isa::DclUsage::Position, 0, 0xF, isa::SamplerType::Tex2D});
  }
  for (XInst& x : p.code)
    if (x.op == isa::Opcode::Call || x.op == isa::Opcode::Callnz) {
      int l = labels[x.src[0].index];
      if (l < 0) {
        error = fmt::format("call to undefined label l{}", x.src[0].index);
        return std::nullopt;
      }
      x.target = l;
    }
  return p;
}

}  // namespace hlslc::vm
