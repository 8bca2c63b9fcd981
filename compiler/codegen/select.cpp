// Instruction selection (see codegen.h). Two phases over the straight-line IR:
//   1. backwards: decide where each computed value lives: its own virtual register, the components of the
//      vector it is composed into, an output register, or (for a saturate) its operand's register with _sat;
//   2. forwards: emit instructions; free values (inputs, uniforms, literals, swizzles, negations) become
//      operands with swizzles and source modifiers instead of instructions.
#include <fmt/format.h>

#include <algorithm>
#include <cstring>
#include <map>
#include <set>
#include <tuple>
#include <unordered_map>

#include "compiler/codegen/codegen.h"
#include "compiler/codegen/flow.h"
#include "compiler/codegen/lanes.h"

namespace hlslc::codegen {

using ir::Op;

std::pair<isa::RegType, int> OutputRegister(const ir::Signature& s, const profiles::Profile& p, int sequential) {
  if (p.IsPixel()) {
    if (s.semantic == "DEPTH") return {isa::RegType::DepthOut, 0};
    return {isa::RegType::ColorOut, s.index};
  }
  if (p.major >= 3) return {isa::RegType::Output, sequential};
  if (s.semantic == "POSITION") return {isa::RegType::RastOut, 0};
  if (s.semantic == "FOG") return {isa::RegType::RastOut, 1};
  if (s.semantic == "PSIZE") return {isa::RegType::RastOut, 2};
  if (s.semantic == "COLOR") return {isa::RegType::AttrOut, s.index};
  return {isa::RegType::TexCrdOut, s.index};
}

std::pair<isa::RegType, int> InputRegister(const ir::Signature& s, const profiles::Profile& p, int sequential) {
  if (p.IsPixel() && p.major >= 3 && s.semantic == "VPOS") return {isa::RegType::MiscType, 0};
  if (p.IsPixel() && p.major >= 3 && s.semantic == "VFACE") return {isa::RegType::MiscType, 1};
  if (p.IsPixel() && p.major < 3) {
    if (s.semantic == "COLOR") return {isa::RegType::Input, s.index};
    return {isa::RegType::Texture, s.index};
  }
  return {isa::RegType::Input, sequential};
}

namespace {

bool Computed(Op op) {
  switch (op) {
    case Op::Input: case Op::Uniform: case Op::Const: case Op::Swizzle: case Op::Neg: case Op::Output: case Op::Kill:
    case Op::If: case Op::Else: case Op::EndIf: case Op::Loop: case Op::EndLoop: case Op::Break: case Op::BreakIf:
    case Op::Load: case Op::Store: case Op::UniformIndexed: case Op::LoopIndex:
      return false;
    default: return true;
  }
}

// A texture sample (texld*, texldl, texldd): writes a whole register, takes no modifier of its own.
bool IsSample(Op op) { return op == Op::Tex || op == Op::TexGrad; }

bool ComponentWise(Op op) {
  switch (op) {
    case Op::Dsx: case Op::Dsy:
    case Op::Abs: case Op::Sat: case Op::Frc: case Op::Add: case Op::Mul: case Op::Min: case Op::Max:
    case Op::Slt: case Op::Sge: case Op::Mad: case Op::Lrp: case Op::Cmp: case Op::Compose:
    case Op::Rcp: case Op::Rsq: case Op::Exp2: case Op::Log2: case Op::Pow:
      return true;
    default: return false;
  }
}

isa::Opcode Opcode(Op op, int argWidth) {
  switch (op) {
    case Op::Abs: return isa::Opcode::Abs;
    case Op::Sat: return isa::Opcode::Mov;
    case Op::Frc: return isa::Opcode::Frc;
    case Op::Add: return isa::Opcode::Add;
    case Op::Mul: return isa::Opcode::Mul;
    case Op::Min: return isa::Opcode::Min;
    case Op::Max: return isa::Opcode::Max;
    case Op::Slt: return isa::Opcode::Slt;
    case Op::Sge: return isa::Opcode::Sge;
    case Op::Mad: return isa::Opcode::Mad;
    case Op::Lrp: return isa::Opcode::Lrp;
    case Op::Cmp: return isa::Opcode::Cmp;
    case Op::Rcp: return isa::Opcode::Rcp;
    case Op::Rsq: return isa::Opcode::Rsq;
    case Op::Exp2: return isa::Opcode::Exp;
    case Op::Log2: return isa::Opcode::Log;
    case Op::Pow: return isa::Opcode::Pow;
    case Op::Nrm: return isa::Opcode::Nrm;
    case Op::Cross: return isa::Opcode::Crs;
    case Op::Sincos: return isa::Opcode::Sincos;
    case Op::Dot: return argWidth == 4 ? isa::Opcode::Dp4 : isa::Opcode::Dp3;
    case Op::Tex: return isa::Opcode::Tex;
    case Op::TexGrad: return isa::Opcode::Texldd;
    case Op::Dsx: return isa::Opcode::Dsx;
    case Op::Dsy: return isa::Opcode::Dsy;
    default: return isa::Opcode::Nop;
  }
}

bool LegalSwizzle(const std::array<int8_t, 4>& want) {
  return isa::IsPs20Swizzle({want[0], want[1], want[2], want[3]});
}

struct Place {
  enum Kind : uint8_t { None, InVReg, InOutput } kind = None;
  uint32_t id = 0;
  int offset = 0;
};

class Selector {
 public:
  Selector(const ir::Function& f, const profiles::Profile& p, DiagEngine& d)
      : f_(f), p_(p), v_(p.Version()), diags_(d) {}

  std::optional<Selection> Run() {
    uses_ = ir::UseCounts(f_);
    if (!PlanFlow(f_, p_, diags_, plan_)) return std::nullopt;
    BindRegisters();
    FoldConditions();  // a comparison folded into if_comp/break_comp/setp needs no instruction of its own
    if (!CheckExpressible()) return std::nullopt;
    Decide();
    PlanVariables();
    if (ps1_) Ps1Prologue();
    for (size_t i = 0; i < f_.insts.size(); ++i) {
      EmitScheduled(ir::ValueId(i));
      EmitInst(ir::ValueId(i));
    }
    if (diags_.HasErrors()) return std::nullopt;
    return std::move(sel_);
  }

 private:
  bool Has(isa::Opcode op) const {
    const isa::OpInfo* info = isa::FindOp(uint16_t(op));
    return info && isa::Available(*info, v_);
  }

  // X4532 for every operation the profile has no instruction for (after legalisation).
  bool CheckExpressible() {
    bool ok = true;
    const char* stage = p_.IsPixel() ? "pixel" : "vertex";
    std::vector<SourceLoc> bad;
    for (size_t i = 0; i < f_.insts.size(); ++i) {
      const ir::Inst& in = f_.insts[i];
      if (folded_[i]) continue;
      isa::Opcode op = isa::Opcode::Nop;
      if (in.op == Op::Dot) op = Opcode(in.op, f_.insts[in.args[0]].width);
      else if (Computed(in.op) && in.op != Op::Compose) op = Opcode(in.op, in.width);
      else if (in.op == Op::Kill) op = isa::Opcode::Texkill;
      bool missing = op != isa::Opcode::Nop && !Has(op);
      if (in.op == Op::Dot && f_.insts[in.args[0]].width == 2 && !Has(isa::Opcode::Dp3)) missing = true;
      if (in.op == Op::Tex && !p_.IsPixel() && p_.major < 3) missing = true;
      if (in.op == Op::Tex && ir::TexExplicitLod(in.param2)) missing = !Has(isa::Opcode::Texldl);  // ps_3_0, vs_3_0
      // texldp/texldb: ps_2_0 and up (ps_1_x has no projected or biased texld; in a vertex shader only texldl)
      if (in.op == Op::Tex && (ir::TexProjected(in.param2) || ir::TexBiased(in.param2)))
        missing = !p_.IsPixel() || p_.major < 2;
      // dsx/dsy/texldd: where the profile has gradient instructions (ps_2_a, ps_2_x with the caps, ps_3_0)
      if ((in.op == Op::Dsx || in.op == Op::Dsy || in.op == Op::TexGrad) && (!p_.IsPixel() || !p_.gradients)) missing = true;
      if (missing) bad.push_back(in.loc);
    }
    // A uniform bound in i# (a loop count) or b# (if b#) cannot also be read as a float value.
    for (const ir::Inst& in : f_.insts)
      if (!in.dead && (in.op == Op::Uniform || in.op == Op::UniformIndexed) &&
          (plan_.intUniform[size_t(in.param)] || plan_.boolUniform[size_t(in.param)]) && !ConditionOnly(in)) {
        diags_.Error(in.loc, 9001, fmt::format("not supported by hlslc: '{}' is a loop count (i#) and is also read as a value; "
                                               "copy it into a float uniform", f_.uniforms[size_t(in.param)].name));
        ok = false;
      }
    // Every expression the profile cannot express, in source order.
    std::sort(bad.begin(), bad.end(), [](const SourceLoc& a, const SourceLoc& b) {
      return std::tie(a.physFile, a.physLine, a.col) < std::tie(b.physFile, b.physLine, b.col);
    });
    for (const SourceLoc& loc : bad) {
      diags_.Error(loc, 4532, fmt::format("cannot map expression to {} shader instruction set", stage));
      ok = false;
    }
    if (ok && ps1_) ok = CheckPs1();
    return ok;
  }

  // ps_1_x: texture reads sample a stage with an interpolated coordinate (no dependent reads by hlslc); in
  // ps_1_1-1_3 the stage is the coordinate's t# (tex t0), so a texture coordinate is either sampled or read.
  bool CheckPs1() {
    bool ok = true;
    for (const ir::Inst& in : f_.insts) {
      if (in.op != Op::Tex) continue;
      ir::ValueId c = in.args[0];
      while (f_.insts[c].op == Op::Swizzle) c = f_.insts[c].args[0];
      if (f_.insts[c].op != Op::Input || f_.inputs[size_t(f_.insts[c].param)].semantic != "TEXCOORD") {
        diags_.Error(in.loc, 9001, fmt::format("not supported by hlslc: a texture read in {} whose coordinate is computed "
                                               "(dependent read); sample with an interpolated TEXCOORD", p_.name));
        ok = false;
      }
    }
    return ok;
  }

  bool IsSplat(ir::ValueId v, float value) const {
    const ir::Inst& c = f_.insts[v];
    if (c.op != Op::Const) return false;
    for (int k = 0; k < c.width; ++k)
      if (c.f[size_t(k)] != value) return false;
    return true;
  }

  // ps_1_x source modifiers: 1 - y (complement), y - 0.5 (_bias) and 2 (y - 0.5) (_bx2) are read as y with a
  // modifier instead of being computed. Returns the modifier and y, or None.
  std::pair<isa::SrcMod, ir::ValueId> Ps1Modifier(ir::ValueId v) const {
    const ir::Inst& in = f_.insts[v];
    if (!ps1_ || in.op != Op::Add) return {isa::SrcMod::None, 0};
    ir::ValueId a = in.args[0], b = in.args[1];
    if (a == b && f_.insts[a].op == Op::Add) {
      auto [m, y] = Ps1Modifier(a);
      if (m == isa::SrcMod::Bias) return {isa::SrcMod::Sign, y};
    }
    for (int k = 0; k < 2; ++k) {
      ir::ValueId c = k ? a : b, y = k ? b : a;
      if (f_.insts[y].width != in.width) continue;
      if (IsSplat(c, -0.5f) && f_.insts[c].width == in.width) return {isa::SrcMod::Bias, y};
      if (IsSplat(c, 1.0f) && f_.insts[y].op == Op::Neg) return {isa::SrcMod::Comp, f_.insts[y].args[0]};
    }
    return {isa::SrcMod::None, 0};
  }
  bool IsPs1View(ir::ValueId v) const { return Ps1Modifier(v).first != isa::SrcMod::None; }

  // The input a ps_1_x texture read samples with, or -1 when its coordinate is not an input (CheckPs1 reports
  // that read; the passes before the check must not index the inputs with it).
  int TexInput(const ir::Inst& tex) const {
    ir::ValueId c = tex.args[0];
    while (f_.insts[c].op == Op::Swizzle) c = f_.insts[c].args[0];
    if (f_.insts[c].op != Op::Input || f_.insts[c].param < 0 || size_t(f_.insts[c].param) >= f_.inputs.size()) return -1;
    return f_.insts[c].param;
  }

  void BindRegisters() {
    // Uniforms that live code reads get registers: explicit register(c#) first, then declaration order.
    std::vector<bool> used(f_.uniforms.size(), false);
    for (const ir::Inst& in : f_.insts)
      if (!in.dead && (in.op == Op::Uniform || IsSample(in.op) || in.op == Op::UniformIndexed)) used[size_t(in.param)] = true;
    for (const ir::LoopInfo& li : f_.loops)
      if (li.tripUniform >= 0) used[size_t(li.tripUniform)] = true;
    std::vector<int> order;
    for (size_t u = 0; u < f_.uniforms.size(); ++u)
      if (used[u]) order.push_back(int(u));
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
      const SourceLoc& la = f_.uniforms[size_t(a)].loc;
      const SourceLoc& lb = f_.uniforms[size_t(b)].loc;
      return std::tie(la.physFile, la.physLine, la.col) < std::tie(lb.physFile, lb.physLine, lb.col);
    });
    std::map<char, std::vector<bool>> taken;
    auto setOf = [&](const ir::Uniform& u) {
      size_t index = size_t(&u - f_.uniforms.data());
      if (plan_.intUniform[index]) return 'i';  // a loop's trip count (rep/loop i#)
      if (plan_.boolUniform[index]) return 'b';  // if b#
      switch (u.kind) {
        case ir::Uniform::Kind::Sampler:
        case ir::Uniform::Kind::Sampler1D:
        case ir::Uniform::Kind::Sampler3D:
        case ir::Uniform::Kind::Sampler2D:
        case ir::Uniform::Kind::SamplerCube: return 's';
        default: return 'c';
      }
    };
    auto fits = [&](char set, int reg, int count) {
      auto& t = taken[set];
      for (int r = reg; r < reg + count; ++r)
        if (size_t(r) < t.size() && t[size_t(r)]) return false;
      return true;
    };
    // Every register below firstFree[set] is taken, so the first-fit search starts there (a scan from 0 per
    // uniform would be quadratic in the number of used uniforms).
    std::map<char, int> firstFree;
    auto take = [&](char set, int reg, int count) {
      auto& t = taken[set];
      if (t.size() < size_t(reg + count)) t.resize(size_t(reg + count), false);
      for (int r = reg; r < reg + count; ++r) t[size_t(r)] = true;
      int& ff = firstFree[set];
      while (size_t(ff) < t.size() && t[size_t(ff)]) ++ff;
    };
    uniformReg_.assign(f_.uniforms.size(), -1);
    for (int pass = 0; pass < 2; ++pass)
      for (int u : order) {
        const ir::Uniform& un = f_.uniforms[size_t(u)];
        if ((un.explicitReg >= 0) != (pass == 0)) continue;
        char set = setOf(un);
        int reg = un.explicitReg;
        if (reg < 0)
          for (reg = firstFree[set]; !fits(set, reg, un.regCount); ++reg) {
          }
        take(set, reg, un.regCount);
        uniformReg_[size_t(u)] = reg;
        sel_.bindings.push_back({u, reg, un.regCount, set});
      }
    if (ps1_ && p_.minor < 4) {
      // tex t<n> samples stage n with texture coordinate n: the sampler register is the coordinate's index
      for (const ir::Inst& in : f_.insts) {
        if (in.op != Op::Tex || TexInput(in) < 0) continue;
        int stage = f_.inputs[size_t(TexInput(in))].index;
        for (RegisterBinding& b : sel_.bindings)
          if (b.uniform == in.param) {
            if (f_.uniforms[size_t(b.uniform)].explicitReg >= 0 && f_.uniforms[size_t(b.uniform)].explicitReg != stage)
              diags_.Error(in.loc, 4532, fmt::format("cannot map expression to pixel shader instruction set: in {} a "
                                                     "texture read with TEXCOORD{} must use sampler s{}", p_.name, stage, stage));
            b.reg = stage;
            uniformReg_[size_t(b.uniform)] = stage;
          }
      }
    }
    std::sort(sel_.bindings.begin(), sel_.bindings.end(),
              [](const RegisterBinding& a, const RegisterBinding& b) { return std::tie(a.set, a.reg) < std::tie(b.set, b.reg); });
    nextConst_ = int(taken['c'].size());
    nextInt_ = int(taken['i'].size());
    // Inputs and outputs.
    sel_.inputReg.assign(f_.inputs.size(), -1);
    sel_.inputMask.assign(f_.inputs.size(), 0);
    std::vector<bool> inputUsed(f_.inputs.size(), false);
    for (const ir::Inst& in : f_.insts)
      if (in.op == Op::Input) inputUsed[size_t(in.param)] = true;
    int seq = 0;
    for (size_t i = 0; i < f_.inputs.size(); ++i)
      if (inputUsed[i]) {
        sel_.inputReg[i] = InputRegister(f_.inputs[i], p_, seq).second;
        if (InputRegister(f_.inputs[i], p_, seq).first != isa::RegType::MiscType) ++seq;  // vPos/vFace take no v#
        sel_.inputMask[i] = uint8_t((1u << f_.inputs[i].width) - 1);
      }
    sel_.outputReg.assign(f_.outputs.size(), -1);
    for (size_t o = 0; o < f_.outputs.size(); ++o) sel_.outputReg[o] = OutputRegister(f_.outputs[o], p_, int(o)).second;
  }

  bool CanWriteOutput(Op op) const {
    if (p_.IsPixel() && p_.major < 3) return false;  // ps_2_x: oC#/oDepth are written by mov only
    return op != Op::Nrm && op != Op::Pow && op != Op::Cross && !IsSample(op) && op != Op::Sincos;
  }
  bool CanSat(Op op) const { return op != Op::Frc && !IsSample(op) && op != Op::Compose && op != Op::Sat; }

  uint32_t NewVReg(int width, bool vector) {
    VReg r;
    r.width = uint8_t(width);
    r.vector = vector;
    sel_.vregs.push_back(r);
    return uint32_t(sel_.vregs.size() - 1);
  }

  void Decide() {
    place_.assign(f_.insts.size(), {});
    satFolded_.assign(f_.insts.size(), false);
    satOn_.assign(f_.insts.size(), false);
    shiftFolded_.assign(f_.insts.size(), false);
    shiftOn_.assign(f_.insts.size(), 0);
    if (ps1_) {
      colorVreg_ = NewVReg(4, true);
      sel_.vregs[colorVreg_].fixedReg = 0;
    }
    for (size_t i = f_.insts.size(); i-- > 0;) {
      const ir::Inst& in = f_.insts[i];
      if (ps1_ && in.op == Op::Output) {
        // ps_1_x has no oC0: the colour is what r0 holds at the end
        ir::ValueId x = in.args[0];
        if (Computed(f_.insts[x].op) && !IsSample(f_.insts[x].op) && uses_[x] == 1 && !IsPs1View(x) &&
            place_[x].kind == Place::None)
          place_[x] = {Place::InVReg, colorVreg_, 0};
        continue;
      }
      if (IsPs1View(ir::ValueId(i))) continue;  // read through a source modifier, never computed
      if (ps1_ && in.op == Op::Tex) {
        if (p_.minor == 4) {  // texld r<stage>, t<n>
          uint32_t r = NewVReg(4, true);
          sel_.vregs[r].fixedReg = uniformReg_[size_t(in.param)];
          place_[i] = {Place::InVReg, r, 0};
        }
        continue;  // ps_1_1-1_3: the sample lands in t<n> (tex t<n>)
      }
      if (in.op == Op::Output) {
        ir::ValueId x = in.args[0];
        if (Computed(f_.insts[x].op) && uses_[x] == 1 && place_[x].kind == Place::None && CanWriteOutput(f_.insts[x].op) &&
            f_.insts[x].width == in.width)
          place_[x] = {Place::InOutput, uint32_t(in.param), 0};
        continue;
      }
      if (in.op == Op::Store) {
        DecideStore(ir::ValueId(i));
        continue;
      }
      if (!Computed(in.op) || folded_[i]) continue;
      if (place_[i].kind == Place::None) {
        bool vector = in.width > 1 || in.op == Op::Nrm || in.op == Op::Cross || IsSample(in.op);
        // SM2's sincos macro leaves .z (and an unwritten .x/.y) undefined: it takes a register of its own
        int width = in.op == Op::Sincos && in.args.size() == 3 ? 4 : in.width;
        // ps_1_x: every value takes a whole register; a scalar is replicated into all four channels
        place_[i] = ps1_ ? Place{Place::InVReg, NewVReg(4, true), 0} : Place{Place::InVReg, NewVReg(width, vector), 0};
      }
      if (in.op == Op::Compose && ps1_) {
        // float4(rgb, a): the parts write .rgb and .a of one register (and may co-issue)
        if (in.args.size() == 2 && f_.insts[in.args[0]].width == 3 && f_.insts[in.args[1]].width == 1)
          for (int k = 0; k < 2; ++k) {
            ir::ValueId part = in.args[size_t(k)];
            const ir::Inst& p = f_.insts[part];
            bool ok = Computed(p.op) && !IsSample(p.op) && p.op != Op::Compose && !IsPs1View(part) && uses_[part] == 1 &&
                      place_[part].kind == Place::None && (k == 0 || p.op != Op::Dot);
            if (ok) place_[part] = {Place::InVReg, place_[i].id, k ? 3 : 0};
          }
      } else if (in.op == Op::Compose) {
        int offset = 0;
        for (ir::ValueId part : in.args) {
          const ir::Inst& p = f_.insts[part];
          bool vectorOk = offset == 0 && p.op != Op::Nrm && p.op != Op::Cross && !IsSample(p.op) && p.op != Op::Sincos;
          if (Computed(p.op) && uses_[part] == 1 && place_[part].kind == Place::None && (p.width == 1 || vectorOk) &&
              (place_[i].kind == Place::InVReg || CanWriteOutput(p.op)))
            place_[part] = {place_[i].kind, place_[i].id, place_[i].offset + offset};
          offset += p.width;
        }
      } else if (ps1_ && (in.op == Op::Add || in.op == Op::Mul)) {
        // ps_1_x result modifiers: x + x -> _x2, x * 4 -> _x4, x * 0.5 -> _d2 on the instruction computing x
        ir::ValueId x = in.args[0];
        int shift = 0;
        if (in.op == Op::Add && in.args[1] == x) shift = 1;
        if (in.op == Op::Mul && IsSplat(in.args[1], 4.f)) shift = 2;
        if (in.op == Op::Mul && IsSplat(in.args[1], 0.5f)) shift = -1;
        const ir::Inst& xi = f_.insts[x];
        // x must be computed by an instruction of its own: when x is itself a shift that will fold into the
        // instruction before it (t = y * 4; t + t), this one is a real instruction (add r, t, t) and x folds
        // (mul_x4): one instruction carries one modifier
        bool foldable = shift && Computed(xi.op) && !IsSample(xi.op) && xi.op != Op::Compose && !IsPs1View(x) &&
                        place_[x].kind == Place::None && xi.width == in.width && (in.op == Op::Mul || uses_[x] == 2) &&
                        !WillShiftFold(x, 0);
        if (foldable) {
          place_[x] = place_[i];
          shiftFolded_[i] = true;
          shiftOn_[x] = int8_t(shift);
          if (satOn_[i]) satOn_[x] = true;
        }
      } else if (in.op == Op::Sat) {
        ir::ValueId x = in.args[0];
        if (Computed(f_.insts[x].op) && uses_[x] == 1 && place_[x].kind == Place::None && CanSat(f_.insts[x].op) &&
            !IsPs1View(x) && f_.insts[x].width == in.width) {
          place_[x] = place_[i];
          satFolded_[i] = true;
          satOn_[x] = true;
        }
      }
    }
  }

  // ps_1_x prologue: the texture-address instructions come first. ps_1_1-1_3: texcoord t<n> for a coordinate read
  // as a value, tex t<n> for a sample; ps_1_4: texcrd r#, t<n> and texld r<stage>, t<n>, then phase when the
  // colour inputs v# are read (they exist in the second phase only).
  void Ps1Prologue() {
    inputVreg_.assign(f_.inputs.size(), -1);
    std::vector<bool> sampled(f_.inputs.size(), false), read(f_.inputs.size(), false);
    for (size_t i = 0; i < f_.insts.size(); ++i) {
      const ir::Inst& in = f_.insts[i];
      if (in.op == Op::Tex && TexInput(in) >= 0) sampled[size_t(TexInput(in))] = true;
      if (in.op == Op::Tex || in.op == Op::Swizzle || in.op == Op::Neg) continue;  // views count where they are used
      for (ir::ValueId a : in.args) {
        ir::ValueId b = a;
        while (f_.insts[b].op == Op::Swizzle || f_.insts[b].op == Op::Neg) b = f_.insts[b].args[0];
        if (f_.insts[b].op == Op::Input && in.op != Op::Tex) read[size_t(f_.insts[b].param)] = true;
      }
    }
    bool colors = false;
    for (size_t k = 0; k < f_.inputs.size(); ++k) {
      const ir::Signature& s = f_.inputs[k];
      if (s.semantic == "COLOR") {
        colors = colors || read[k];
        continue;
      }
      if (p_.minor < 4 && sampled[k] && read[k]) {
        diags_.Error(s.loc, 4532, fmt::format("cannot map expression to pixel shader instruction set: in {} TEXCOORD{} "
                                              "cannot be both sampled and read", p_.name, s.index));
        continue;
      }
      if (read[k] && p_.minor < 4)
        diags_.Warning(s.loc, 4570, fmt::format("{} reads TEXCOORD{} through texcoord, which clamps it to 0..1: a signed "
                                                "vector loses its negative part (ps_1_4's texcrd keeps -8..8)", p_.name, s.index));
      if (read[k]) {
        MInst m;
        m.op = isa::Opcode::Texcoord;
        m.loc = s.loc;
        if (p_.minor < 4) {
          m.dst = {false, uint32_t(sel_.inputReg[k]), 0xF, true, isa::RegType::Texture};
        } else {
          uint32_t r = NewVReg(4, true);
          inputVreg_[k] = int(r);
          m.dst = {false, r, uint8_t((1 << std::min<int>(3, s.width)) - 1)};
          Operand o{OperandKind::Input, uint32_t(k), {0, 1, 2, 3}, false};
          m.srcs = {o};
        }
        Push(m, true);
      }
    }
    for (size_t i = 0; i < f_.insts.size(); ++i) {
      const ir::Inst& in = f_.insts[i];
      if (in.op != Op::Tex || TexInput(in) < 0) continue;
      int k = TexInput(in);
      MInst m;
      m.op = isa::Opcode::Tex;
      m.loc = in.loc;
      if (p_.minor < 4) {
        m.dst = {false, uint32_t(sel_.inputReg[size_t(k)]), 0xF, true, isa::RegType::Texture};
      } else {
        m.dst = {false, place_[i].id, 0xF};
        m.srcs = {Operand{OperandKind::Input, uint32_t(k), {0, 1, 2, 3}, false}};
      }
      Push(m, true);
    }
    if (colors && p_.minor == 4) {
      MInst ph;
      ph.op = isa::Opcode::Phase;
      ph.hasDst = false;
      Push(ph, true);
    }
  }

  // ps_1_x: whether `v` (x + x, x * 4, x * 0.5) folds into the instruction computing its x as a result modifier:
  // it does when that x is not such a shift folding in turn (the folds alternate along a chain of shifts).
  bool IsShiftOp(ir::ValueId v) const {
    const ir::Inst& in = f_.insts[v];
    return (in.op == Op::Add && in.args.size() == 2 && in.args[1] == in.args[0]) ||
           (in.op == Op::Mul && in.args.size() == 2 && (IsSplat(in.args[1], 4.f) || IsSplat(in.args[1], 0.5f)));
  }
  bool WillShiftFold(ir::ValueId v, int depth) const {
    if (depth > 64 || !IsShiftOp(v)) return false;
    ir::ValueId x = f_.insts[v].args[0];
    const ir::Inst& xi = f_.insts[x];
    if (!Computed(xi.op) || IsSample(xi.op) || xi.op == Op::Compose || IsPs1View(x)) return false;
    return !WillShiftFold(x, depth + 1);
  }

  // ---- operands ----
  struct Base {
    OperandKind kind;
    uint32_t id;
    std::array<int8_t, 4> map;  // logical component of the value -> logical component of the base
    bool neg;
    bool scalarBase;            // base holds one component (replicate-friendly)
    bool replicated = false;    // ps_1_x: a scalar held in all four channels
    isa::SrcMod mod = isa::SrcMod::None;
    RelKind rel = RelKind::None;  // UniformIndexed: c[a0.x + id] / c[aL + id]
    ir::ValueId relValue = 0;     // the index value a0 must hold
  };

  // Literal constants are packed into def registers: a scalar reuses any def component holding its bits, else
  // takes the first free component of any def; a vector keeps its components in place in the first def whose
  // components match (or are free). Indexed by bit pattern, so a shader with thousands of literals packs them
  // without scanning every def per literal.
  static uint32_t Bits(float v) {
    uint32_t b;
    std::memcpy(&b, &v, sizeof b);
    return b;
  }
  void UseComponent(size_t di, int k, float v) {
    ConstDef& d = sel_.defs[di];
    d.v[size_t(k)] = v;
    d.used |= uint8_t(1 << k);
    auto [it, inserted] = constAt_.emplace(Bits(v), std::make_pair(di, k));
    if (!inserted && std::make_pair(di, k) < it->second) it->second = {di, k};
    if (k == 0) firstComp_[Bits(v)].push_back(di);
    if (d.used == 0xF) defsWithFree_.erase(di);
  }
  size_t NewDef() {
    sel_.defs.push_back({nextConst_++, {0, 0, 0, 0}, 0});
    defsWithFree_.insert(sel_.defs.size() - 1);
    return sel_.defs.size() - 1;
  }

  Base ConstBase(const ir::Inst& c) {
    Base b{OperandKind::ConstReg, 0, {0, 1, 2, 3}, false, false};
    if (ps1_) {
      // ps_1_x constants hold -1..+1 (fixed point); a scalar is replicated so it reads without a swizzle
      for (int k = 0; k < c.width; ++k)
        if (c.f[size_t(k)] < -1 || c.f[size_t(k)] > 1)
          diags_.Error(c.loc, 4532, fmt::format("cannot map expression to pixel shader instruction set: the constant {} is "
                                                "outside {}'s constant range -1..1", isa::FormatFloat(c.f[size_t(k)]), p_.name));
      std::array<float, 4> v{};
      for (int k = 0; k < 4; ++k) v[size_t(k)] = c.width == 1 ? c.f[0] : (k < c.width ? c.f[size_t(k)] : 0.f);
      std::array<uint32_t, 4> key;
      std::memcpy(key.data(), v.data(), sizeof key);
      auto [it, inserted] = ps1Defs_.emplace(key, sel_.defs.size());
      if (inserted) sel_.defs.push_back({nextConst_++, v, 0xF});
      b.id = uint32_t(sel_.defs[it->second].reg);
      b.replicated = c.width == 1;
      return b;
    }
    if (c.width == 1) {
      size_t di;
      int k;
      if (auto it = constAt_.find(Bits(c.f[0])); it != constAt_.end()) {
        std::tie(di, k) = it->second;
      } else {
        di = defsWithFree_.empty() ? NewDef() : *defsWithFree_.begin();
        k = 0;
        while (sel_.defs[di].used & (1 << k)) ++k;
        UseComponent(di, k, c.f[0]);
      }
      b.id = uint32_t(sel_.defs[di].reg);
      b.map = {int8_t(k), int8_t(k), int8_t(k), int8_t(k)};
      b.scalarBase = true;
      return b;
    }
    // Vectors keep their components in place: reuse a def whose components match (or are free). Every def
    // holds a value in .x (defs are created by a literal's first component), so the candidates are the defs
    // whose .x holds this vector's first component.
    auto fitsIn = [&](const ConstDef& d) {
      for (int k = 0; k < c.width; ++k)
        if ((d.used & (1 << k)) && Bits(d.v[size_t(k)]) != Bits(c.f[size_t(k)])) return false;
      return true;
    };
    size_t di = SIZE_MAX;
    if (auto it = firstComp_.find(Bits(c.f[0])); it != firstComp_.end())
      for (size_t cand : it->second)
        if (fitsIn(sel_.defs[cand])) {
          di = cand;
          break;
        }
    if (di == SIZE_MAX) di = NewDef();
    for (int k = 0; k < c.width; ++k)
      if (!(sel_.defs[di].used & (1 << k))) UseComponent(di, k, c.f[size_t(k)]);
    b.id = uint32_t(sel_.defs[di].reg);
    return b;
  }

  Base Resolve(ir::ValueId v) {
    const ir::Inst& in = f_.insts[v];
    switch (in.op) {
      case Op::Swizzle: {
        Base b = Resolve(in.args[0]);
        std::array<int8_t, 4> m{-1, -1, -1, -1};
        for (int k = 0; k < in.width; ++k) m[size_t(k)] = b.map[in.swz[size_t(k)]];
        b.map = m;
        return b;
      }
      case Op::Neg: {
        Base b = Resolve(in.args[0]);
        b.neg = !b.neg;
        return b;
      }
      case Op::Input:
        if (ps1_ && !inputVreg_.empty() && inputVreg_[size_t(in.param)] >= 0)  // ps_1_4: texcrd copied it
          return {OperandKind::VReg, uint32_t(inputVreg_[size_t(in.param)]), {0, 1, 2, 3}, false, false};
        return {OperandKind::Input, uint32_t(in.param), {0, 1, 2, 3}, false, false};
      case Op::Uniform:
        return {OperandKind::ConstReg, uint32_t(uniformReg_[size_t(in.param)] + in.param2), {0, 1, 2, 3}, false, false};
      case Op::UniformIndexed: {
        Base b{OperandKind::ConstReg, uint32_t(uniformReg_[size_t(in.param)] + in.param2), {0, 1, 2, 3}, false, false};
        b.rel = plan_.indexAL[v] ? RelKind::AL : RelKind::A0;
        b.relValue = in.args[0];
        return b;
      }
      case Op::LoopIndex: {
        Base b{OperandKind::VReg, shadow_[size_t(in.param)], {0, -1, -1, -1}, false, true};
        return b;
      }
      case Op::Load:
        if (!loadCopy_[v]) {
          uint32_t r = VarVreg(in);
          Base b{OperandKind::VReg, r, {-1, -1, -1, -1}, false, !sel_.vregs[r].vector};
          for (int k = 0; k < in.width; ++k) b.map[size_t(k)] = int8_t(k);
          return b;
        }
        return PlacedBase(v);  // copied (the variable is written while the loaded value is still read)
      case Op::Const: return ConstBase(in);
      case Op::Add:
        if (auto [mod, y] = Ps1Modifier(v); mod != isa::SrcMod::None) {
          Base b = Resolve(y);
          if (b.neg || b.mod != isa::SrcMod::None) {
            diags_.Error(in.loc, 4532, fmt::format("cannot map expression to pixel shader instruction set: {} cannot apply "
                                                   "two source modifiers", p_.name));
            return b;
          }
          b.mod = mod;
          return b;
        }
        [[fallthrough]];
      default: {
        if (in.op == Op::Tex && ps1_ && p_.minor < 4 && TexInput(in) >= 0)  // tex t<n>: the sample replaced t<n>
          return {OperandKind::Input, uint32_t(TexInput(in)), {0, 1, 2, 3}, false, false};
        return PlacedBase(v);
      }
    }
  }

  // A computed value: the register (and offset) Decide placed it in.
  Base PlacedBase(ir::ValueId v) {
    const ir::Inst& in = f_.insts[v];
    const Place& pl = place_[v];
    Base b{OperandKind::VReg, pl.id, {-1, -1, -1, -1}, false, false};
    for (int k = 0; k < in.width; ++k) b.map[size_t(k)] = int8_t(pl.offset + k);
    b.scalarBase = !sel_.vregs[pl.id].vector;
    b.replicated = ps1_ && in.width == 1;
    return b;
  }

  // Operand reading logical components `comps` of value v (comps[lane] = component of v, -1 = unused lane).
  // legalizeSwizzle false: the caller deals with a swizzle the profile does not have (Compose splits its mov).
  Operand MakeOperand(ir::ValueId v, const std::array<int8_t, 4>& comps, const SourceLoc& loc, bool allowModifiers = true,
                      bool legalizeSwizzle = true) {
    Base b = Resolve(v);
    Operand o;
    o.kind = b.kind;
    o.id = b.id;
    o.neg = b.neg;
    o.mod = b.mod;
    o.rel = b.rel;
    o.relValue = b.relValue;
    for (int l = 0; l < 4; ++l) o.lane[size_t(l)] = comps[size_t(l)] < 0 ? -1 : b.map[size_t(comps[size_t(l)])];
    if (ps1_) {
      if (b.replicated)  // every channel holds the scalar: read each lane straight
        for (int l = 0; l < 4; ++l) o.lane[size_t(l)] = comps[size_t(l)] < 0 ? -1 : int8_t(l);
      // ps_1_4: identity or a replicate; ps_1_1-1_3: identity or the .z/.w replicates
      int first = -1;
      bool identity = true, replicate = true;
      for (int l = 0; l < 4; ++l) {
        int c = o.lane[size_t(l)];
        if (c < 0) continue;
        identity = identity && c == l;
        if (first < 0) first = c;
        replicate = replicate && c == first;
      }
      bool ok = identity || (replicate && (p_.minor == 4 || first >= 2));
      if (!ok)
        diags_.Error(loc, 4532, fmt::format("cannot map expression to pixel shader instruction set: {} cannot swizzle "
                                            "this way (identity or replicate only)", p_.name));
      return o;
    }
    bool legal = p_.arbitrarySwizzle || b.scalarBase || LegalSwizzle(o.lane) || !legalizeSwizzle;
    if (legal && (allowModifiers || !o.neg)) return o;
    // Copy the needed lanes into a temporary that the instruction then reads with the identity swizzle: the lanes
    // already in place with one mov, the others with one replicate-swizzled mov per source component (both
    // always legal), so `float4(a.xy, b.xy)` in ps_2_0 is mov t.xy, a / mov t.z, b.x / mov t.w, b.y.
    uint32_t t = NewVReg(4, true);
    auto copy = [&](uint8_t mask, std::array<int8_t, 4> lanes) {
      MInst m;
      m.op = isa::Opcode::Mov;
      m.dst = {false, t, mask};
      Operand s;
      s.kind = b.kind;
      s.id = b.id;
      s.neg = b.neg;
      s.rel = b.rel;
      s.relValue = b.relValue;
      s.lane = lanes;
      m.srcs = {s};
      m.loc = loc;
      Push(m, true);
    };
    for (const auto& [mask, lanes] : CoverLanes(o.lane)) copy(mask, lanes);
    Operand r;
    r.kind = OperandKind::VReg;
    r.id = t;
    for (int l = 0; l < 4; ++l) r.lane[size_t(l)] = o.lane[size_t(l)] < 0 ? -1 : int8_t(l);
    return r;
  }

  // Read-port limits: an instruction reads at most p_.constReadPorts distinct c# (and inputReadPorts v# in
  // vertex shaders); the rest are copied to temporaries first. Relative reads through a0 get a0 loaded first (an
  // instruction reading two different a0 indices copies all but one through temporaries). Inside a predicated
  // branch every instruction is predicated.
  void Push(MInst m, bool componentWise) {
    auto raw = [&](MInst x) {
      if (predicate_ && x.op != isa::Opcode::Setp) x.predicate = predicate_;
      sel_.code.push_back(std::move(x));
    };
    auto copyToTemp = [&](Operand& s) {
      uint32_t t = NewVReg(4, true);
      MInst mv;
      mv.op = isa::Opcode::Mov;
      mv.dst = {false, t, 0xF};
      Operand src = s;
      src.neg = false;
      src.lane = {0, 1, 2, 3};
      mv.srcs = {src};
      mv.loc = m.loc;
      mv.componentWise = true;
      raw(mv);
      return t;
    };
    std::vector<uint32_t> a0Values;
    for (const Operand& s : m.srcs)
      if (s.rel == RelKind::A0 && std::find(a0Values.begin(), a0Values.end(), s.relValue) == a0Values.end())
        a0Values.push_back(s.relValue);
    for (size_t g = 0; g < a0Values.size(); ++g) {
      LoadA0(a0Values[g], m.loc);
      if (g + 1 == a0Values.size()) break;
      for (Operand& s : m.srcs)
        if (s.rel == RelKind::A0 && s.relValue == a0Values[g]) {
          Operand copy = s;
          uint32_t t = copyToTemp(copy);
          for (Operand& other : m.srcs)
            if (other.rel == RelKind::A0 && other.relValue == a0Values[g] && other.id == copy.id && other.kind == copy.kind) {
              other.kind = OperandKind::VReg;
              other.id = t;
              other.rel = RelKind::None;
            }
        }
    }
    auto key = [](const Operand& s) {
      return (uint64_t(s.rel == RelKind::A0 ? s.relValue : 0) << 34) | (uint64_t(s.rel) << 32) | s.id;
    };
    for (int kind = 0; kind < 2; ++kind) {
      OperandKind k = kind == 0 ? OperandKind::ConstReg : OperandKind::Input;
      int limit = kind == 0 ? p_.constReadPorts : (p_.IsPixel() ? 99 : p_.inputReadPorts);
      std::vector<uint64_t> distinct;
      // SM2 sincos reads its D3DSINCOSCONST registers outside the read-port limit (fxc: sincos r1.xy, r0.x, c23, c24)
      size_t counted = m.op == isa::Opcode::Sincos ? 1 : m.srcs.size();
      for (size_t si = 0; si < counted; ++si) {
        Operand& s = m.srcs[si];
        if (s.kind != k) continue;
        if (std::find(distinct.begin(), distinct.end(), key(s)) != distinct.end()) continue;
        if (int(distinct.size()) < limit) {
          distinct.push_back(key(s));
          continue;
        }
        uint64_t old = key(s);
        uint32_t t = copyToTemp(s);
        for (Operand& other : m.srcs)
          if (other.kind == k && key(other) == old) {
            other.kind = OperandKind::VReg;
            other.id = t;
            other.rel = RelKind::None;
          }
      }
    }
    m.componentWise = componentWise;
    raw(std::move(m));
  }

  // a0.x = the index value (mova; vs_1_1: mov a0.x), unless it already holds it.
  void LoadA0(ir::ValueId index, const SourceLoc& loc) {
    if (a0Value_ == index) return;
    MInst mv;
    mv.op = p_.major >= 2 ? isa::Opcode::Mova : isa::Opcode::Mov;
    mv.dst = {false, 0, 0x1, true, isa::RegType::Addr};
    mv.srcs = {MakeOperand(index, {0, -1, -1, -1}, loc)};
    mv.loc = loc;
    Push(mv, true);
    a0Value_ = index;
  }

  Dest DestFor(ir::ValueId v, int width) {
    const Place& pl = place_[v];
    Dest d;
    d.isOutput = pl.kind == Place::InOutput;
    d.id = pl.id;
    for (int k = 0; k < width; ++k) d.mask |= uint8_t(1 << (pl.offset + k));
    if (ps1_ && pl.offset == 0 && (width == 1 || width == 4)) d.mask = 0xF;  // scalars replicate
    return d;
  }

  void EmitInst(ir::ValueId v) {
    const ir::Inst& in = f_.insts[v];
    if (in.dead) return;
    if (plan_.hoistTo[v] >= 0 && !emittingHoisted_) return;  // emitted before its divergent construct
    switch (in.op) {
      case Op::If: case Op::Else: case Op::EndIf: case Op::Loop: case Op::EndLoop: case Op::Break: case Op::BreakIf:
        EmitFlow(v);
        return;
      case Op::Store: EmitStore(v); return;
      case Op::Load:
        if (loadCopy_[v]) {
          Operand o{OperandKind::VReg, VarVreg(in), {-1, -1, -1, -1}, false};
          for (int k = 0; k < in.width; ++k) o.lane[size_t(k)] = int8_t(k);
          EmitCopy(v, o);
        }
        return;
      default: break;
    }
    if (folded_[v]) return;  // a comparison the if/break tests directly
    if (!Computed(in.op) && in.op != Op::Output && in.op != Op::Kill) return;
    if (in.op == Op::Sat && satFolded_[v]) return;
    if (shiftFolded_[v] || IsPs1View(v)) return;
    const Place& pl = place_[v];
    auto cwComps = [&](ir::ValueId a) {
      // component-wise: instruction lane = destination component (pl.offset + k) reads component k of a
      std::array<int8_t, 4> c{-1, -1, -1, -1};
      int w = f_.insts[a].width;
      for (int k = 0; k < in.width; ++k) c[size_t(pl.offset + k)] = int8_t(w == 1 ? 0 : k);
      if (ps1_ && in.width == 1)
        for (int k = 0; k < 4; ++k) c[size_t(k)] = 0;  // a replicated scalar result
      return c;
    };
    if (ps1_ && in.op == Op::Tex) return;  // in the prologue
    if (ps1_ && in.op == Op::Output) {
      ir::ValueId x = in.args[0];
      if (place_[x].kind == Place::InVReg && place_[x].id == colorVreg_) return;
      MInst m;
      m.op = isa::Opcode::Mov;
      m.dst = {false, colorVreg_, 0xF};
      std::array<int8_t, 4> c{0, 1, 2, 3};
      int w = f_.insts[x].width;
      for (int k = 0; k < 4; ++k) c[size_t(k)] = int8_t(w == 1 ? 0 : std::min(k, w - 1));
      m.srcs = {MakeOperand(x, c, in.loc)};
      m.loc = in.loc;
      Push(m, true);
      return;
    }
    if (in.op == Op::Output) {
      ir::ValueId x = in.args[0];
      if (place_[x].kind == Place::InOutput && place_[x].id == uint32_t(in.param)) return;
      MInst m;
      m.op = isa::Opcode::Mov;
      m.pp = f_.insts[x].partial && p_.IsPixel() && p_.major >= 2;
      m.dst = {true, uint32_t(in.param), uint8_t((1 << in.width) - 1)};
      std::array<int8_t, 4> c{-1, -1, -1, -1};
      int w = f_.insts[x].width;
      for (int k = 0; k < in.width; ++k) c[size_t(k)] = int8_t(w == 1 ? 0 : k);
      m.srcs = {MakeOperand(x, c, in.loc)};
      m.loc = in.loc;
      Push(m, true);
      return;
    }
    if (in.op == Op::Kill) {
      // texkill reads a register: put the condition in every component.
      uint32_t t = NewVReg(4, true);
      MInst mv;
      mv.op = isa::Opcode::Mov;
      mv.dst = {false, t, 0xF};
      // (clip(float4) tests four components, discard and clip(float) one)
      std::array<int8_t, 4> lanes{0, 0, 0, 0};
      if (f_.insts[in.args[0]].width == 4) lanes = {0, 1, 2, 3};
      mv.srcs = {MakeOperand(in.args[0], lanes, in.loc)};
      mv.loc = in.loc;
      Push(mv, true);
      MInst k;
      k.op = isa::Opcode::Texkill;
      k.dst = {false, t, 0xF};
      k.loc = in.loc;
      Push(k, true);
      return;
    }
    if (in.op == Op::Compose) {
      int offset = 0;
      for (ir::ValueId part : in.args) {
        const ir::Inst& p = f_.insts[part];
        const Place& pp = place_[part];
        bool coalesced = pp.kind == pl.kind && pp.id == pl.id && pp.offset == pl.offset + offset && Computed(p.op);
        if (!coalesced) {
          MInst m;
          m.op = isa::Opcode::Mov;
          m.dst = {pl.kind == Place::InOutput, pl.id, 0};
          std::array<int8_t, 4> c{-1, -1, -1, -1};
          // a splat constant (r.yzw = 0) reads one component (a replicate swizzle every profile has)
          bool splat = p.op == Op::Const;
          for (int k = 1; k < p.width && splat; ++k) splat = std::memcmp(&p.f[size_t(k)], &p.f[0], sizeof(float)) == 0;
          for (int k = 0; k < p.width; ++k) {
            m.dst.mask |= uint8_t(1 << (pl.offset + offset + k));
            c[size_t(pl.offset + offset + k)] = int8_t(splat ? 0 : k);
          }
          Operand src = MakeOperand(part, c, in.loc, true, false);
          m.loc = in.loc;
          if (ps1_ || p_.arbitrarySwizzle || LegalSwizzle(src.lane)) {
            m.srcs = {src};
            Push(m, true);
          } else {
            // ps_2_0 has no arbitrary swizzle: the fewest movs with the swizzles it has (CoverLanes: r.zw = v.xy
            // is mov r.z, v.x / mov r.w, v.y; r.xyz = v.xzy is mov r.x, v.x / mov r.yz, v.wzyx)
            for (const auto& [mask, lanes] : CoverLanes(src.lane)) {
              MInst g = m;
              g.dst.mask = mask;
              Operand gs = src;
              gs.lane = lanes;
              g.srcs = {gs};
              Push(g, true);
            }
          }
        }
        offset += p.width;
      }
      return;
    }
    MInst m;
    m.loc = in.loc;
    m.dst = DestFor(v, in.width);
    m.sat = satOn_[v];
    m.shift = shiftOn_[v];
    m.pp = in.partial && p_.IsPixel() && p_.major >= 2;
    m.op = Opcode(in.op, in.args.empty() ? 0 : f_.insts[in.args[0]].width);
    bool cw = ComponentWise(in.op);
    if (cw) {
      for (ir::ValueId a : in.args) m.srcs.push_back(MakeOperand(a, cwComps(a), in.loc));
      if (in.op == Op::Sat) m.sat = true;
      if (in.op == Op::Pow) m.dstNotSrc = true;
      Push(m, true);
      return;
    }
    switch (in.op) {
      case Op::Dot: {
        int n = f_.insts[in.args[0]].width;
        std::array<int8_t, 4> c{-1, -1, -1, -1};
        for (int k = 0; k < n; ++k) c[size_t(k)] = int8_t(k);
        if (n == 2) {
          // dp2: dp3 with z of one operand forced to 0 is not expressible without a constant; use mul + add.
          uint32_t t = NewVReg(2, true);
          MInst mul;
          mul.op = isa::Opcode::Mul;
          mul.dst = {false, t, 3};
          mul.srcs = {MakeOperand(in.args[0], {0, 1, -1, -1}, in.loc), MakeOperand(in.args[1], {0, 1, -1, -1}, in.loc)};
          mul.loc = in.loc;
          Push(mul, true);
          m.op = isa::Opcode::Add;
          Operand x{OperandKind::VReg, t, {-1, -1, -1, -1}, false}, y = x;
          for (int l = 0; l < 4; ++l) {
            x.lane[size_t(l)] = 0;
            y.lane[size_t(l)] = 1;
          }
          m.srcs = {x, y};
          Push(m, false);
          return;
        }
        m.srcs = {MakeOperand(in.args[0], c, in.loc), MakeOperand(in.args[1], c, in.loc)};
        Push(m, false);
        return;
      }
      case Op::Nrm:
      case Op::Cross: {
        for (ir::ValueId a : in.args) m.srcs.push_back(MakeOperand(a, {0, 1, 2, -1}, in.loc));
        m.dstNotSrc = true;
        Push(m, true);
        return;
      }
      case Op::Sincos: {
        // sincos dst.xy, src.x (a replicate) [, D3DSINCOSCONST1, D3DSINCOSCONST2 at SM2]; dst a temp other than src
        m.srcs.push_back(MakeOperand(in.args[0], {0, 0, 0, 0}, in.loc));
        for (size_t n = 1; n < in.args.size(); ++n) m.srcs.push_back(MakeOperand(in.args[n], {0, 1, 2, 3}, in.loc, false));
        m.dstNotSrc = true;
        Push(m, true);
        return;
      }
      case Op::Tex:
      case Op::TexGrad: {
        // texldl reads the level from .w, texldp divides by .w, texldb adds .w to the level: with a control all
        // four lanes are the coordinate. texldd takes the gradients as two more sources (src2, src3).
        int n = ir::TexCoordWidth(in.param2);
        if (in.op == Op::Tex && ir::TexExplicitLod(in.param2)) m.op = isa::Opcode::Texldl;
        if (in.op == Op::Tex && ir::TexProjected(in.param2)) m.control = 1;  // texldp
        if (in.op == Op::Tex && ir::TexBiased(in.param2)) m.control = 2;     // texldb
        std::array<int8_t, 4> c{0, int8_t(n >= 2 ? 1 : -1), int8_t(n >= 3 ? 2 : -1), int8_t(n == 4 ? 3 : -1)};
        // ps_2_x texld takes a plain register: no swizzle, no modifier (the gradients of texldd too).
        auto plainOperand = [&](ir::ValueId x) {
          Operand o = MakeOperand(x, c, in.loc, false);
          bool plain = o.kind != OperandKind::ConstReg && !o.neg;
          for (int l = 0; l < n; ++l) plain = plain && o.lane[size_t(l)] == l;
          if (!plain) {
            uint32_t t = NewVReg(4, true);
            MInst mv;
            mv.op = isa::Opcode::Mov;
            mv.dst = {false, t, uint8_t((1 << n) - 1)};
            mv.srcs = {o};
            mv.loc = in.loc;
            Push(mv, true);
            o = Operand{OperandKind::VReg, t, c, false};
          }
          for (int l = n; l < 4; ++l) o.lane[size_t(l)] = -1;
          return o;
        };
        Operand coord = plainOperand(in.args[0]);
        Operand s;
        s.kind = OperandKind::Sampler;
        s.id = uint32_t(uniformReg_[size_t(in.param)] + ir::TexSamplerMember(in.param2));  // a struct's sampler k
        s.lane = {0, 1, 2, 3};
        m.srcs = {coord, s};
        if (in.op == Op::TexGrad) {
          m.srcs.push_back(plainOperand(in.args[1]));
          m.srcs.push_back(plainOperand(in.args[2]));
        }
        m.dst.mask = 0xF;
        Push(m, true);
        return;
      }
      default:
        diags_.Error(in.loc, 4532, fmt::format("cannot map expression to {} shader instruction set",
                                               p_.IsPixel() ? "pixel" : "vertex"));
        return;
    }
  }


  // ---- variables (Load/Store): one temp per (variable, element) ----
  uint32_t VarVreg(const ir::Inst& in) {
    uint64_t key = (uint64_t(uint32_t(in.param)) << 32) | uint32_t(in.param2);
    auto it = varVreg_.find(key);
    if (it != varVreg_.end()) return it->second;
    const ir::VarInfo& var = f_.vars[size_t(in.param)];
    uint32_t r = NewVReg(var.width, var.width > 1);
    sel_.vregs[r].variable = true;
    varVreg_[key] = r;
    return r;
  }
  static bool SameElement(const ir::Inst& a, const ir::Inst& b) { return a.param == b.param && a.param2 == b.param2; }

  // A stored value computed by one instruction in the Store's block, with no other access to the element in
  // between, is computed straight into the variable's register (no mov).
  void DecideStore(ir::ValueId s) {
    const ir::Inst& st = f_.insts[s];
    uint32_t var = VarVreg(st);
    ir::ValueId x = st.args[0];
    const ir::Inst& xi = f_.insts[x];
    bool oneInstruction = xi.op != Op::Compose && xi.op != Op::Sat && xi.op != Op::Nrm && xi.op != Op::Pow &&
                          xi.op != Op::Cross && !IsSample(xi.op) && xi.op != Op::Sincos && !(xi.op == Op::Dot && f_.insts[xi.args[0]].width == 2);
    bool ok = Computed(xi.op) && oneInstruction && uses_[x] == 1 && place_[x].kind == Place::None && !folded_[x] &&
              xi.width == sel_.vregs[var].width && plan_.blockOf[x] == plan_.blockOf[s] && plan_.hoistTo[x] < 0 &&
              !IsPs1View(x);
    for (ir::ValueId k = x + 1; ok && k < s; ++k) {
      const ir::Inst& o = f_.insts[k];
      if (!o.dead && (o.op == Op::Load || o.op == Op::Store) && SameElement(o, st)) ok = false;
    }
    if (!ok) return;
    place_[x] = {Place::InVReg, var, 0};
    storeCoalesced_[s] = true;
  }

  // Loads read the variable's register directly unless the variable is written while the loaded value is still
  // to be read (then the Load copies it); variables read before any write on some path start at 0.
  void PlanVariables() {
    const size_t n = f_.insts.size();
    loadCopy_.assign(n, false);
    shadow_.assign(f_.loops.size(), 0);
    for (size_t k = 0; k < f_.loops.size(); ++k)
      if (plan_.loopShadow[k]) {
        shadow_[k] = NewVReg(1, false);
        sel_.vregs[shadow_[k]].variable = true;
      }
    if (!plan_.any) return;
    std::vector<std::vector<ir::ValueId>> users(n);
    for (size_t i = 0; i < n; ++i)
      if (!f_.insts[i].dead)
        for (ir::ValueId a : f_.insts[i].args) users[a].push_back(ir::ValueId(i));
    std::map<uint64_t, std::vector<size_t>> writes;  // element -> positions its register is written at
    auto keyOf = [](const ir::Inst& in) { return (uint64_t(uint32_t(in.param)) << 32) | uint32_t(in.param2); };
    for (size_t i = 0; i < n; ++i) {
      const ir::Inst& in = f_.insts[i];
      if (in.dead || in.op != Op::Store) continue;
      writes[keyOf(in)].push_back(storeCoalesced_[i] ? size_t(in.args[0]) : i);
    }
    for (size_t i = 0; i < n; ++i) {
      const ir::Inst& in = f_.insts[i];
      if (in.dead || in.op != Op::Load) continue;
      size_t last = i;
      for (ir::ValueId u : users[i]) last = std::max(last, plan_.hoistTo[u] >= 0 ? size_t(plan_.hoistTo[u]) : size_t(u));
      for (size_t w : writes[keyOf(in)])
        if (w > i && w < last) loadCopy_[i] = true;
      if (loadCopy_[i]) place_[i] = {Place::InVReg, NewVReg(in.width, in.width > 1), 0};
    }
    // definite assignment over the structure: a Load of an element not stored on every path before it
    struct Frame {
      bool loop;
      std::set<uint64_t> saved, then;
      bool hasElse = false;
    };
    std::vector<Frame> frames;
    std::set<uint64_t> assigned, initialised;
    for (size_t i = 0; i < n; ++i) {
      const ir::Inst& in = f_.insts[i];
      if (in.dead) continue;
      switch (in.op) {
        case Op::If: frames.push_back({false, assigned, {}, false}); break;
        case Op::Loop: frames.push_back({true, assigned, {}, false}); break;
        case Op::Else:
          if (!frames.empty()) {
            frames.back().then = assigned;
            frames.back().hasElse = true;
            assigned = frames.back().saved;
          }
          break;
        case Op::EndIf:
        case Op::EndLoop:
          if (frames.empty()) break;
          if (in.op == Op::EndIf && frames.back().hasElse) {
            std::set<uint64_t> both;
            for (uint64_t k : assigned)
              if (frames.back().then.count(k)) both.insert(k);
            assigned = std::move(both);
          } else {
            assigned = frames.back().saved;
          }
          frames.pop_back();
          break;
        case Op::Store: assigned.insert(keyOf(in)); break;
        case Op::Load:
          if (!assigned.count(keyOf(in)) && !initialised.count(keyOf(in))) {
            initialised.insert(keyOf(in));
            int at = plan_.outerOf[i] >= 0 ? plan_.outerOf[i] : int(i);
            zeroInit_[size_t(at)].push_back(VarVreg(in));
          }
          break;
        default: break;
      }
    }
    for (size_t i = 0; i < n; ++i)
      if (plan_.hoistTo[i] >= 0) hoisted_[size_t(plan_.hoistTo[i])].push_back(ir::ValueId(i));
  }

  // Before instruction i: variables that start at 0, texture reads moved out of the construct i opens.
  void EmitScheduled(ir::ValueId i) {
    if (auto it = zeroInit_.find(i); it != zeroInit_.end())
      for (uint32_t r : it->second) {
        ir::Inst zero;
        zero.op = Op::Const;
        zero.width = sel_.vregs[r].width;
        Base b = ConstBase(zero);
        Operand o;
        o.kind = b.kind;
        o.id = b.id;
        o.lane = {-1, -1, -1, -1};
        for (int k = 0; k < zero.width; ++k) o.lane[size_t(k)] = b.map[size_t(k)];
        MInst m;
        m.op = isa::Opcode::Mov;
        m.dst = {false, r, uint8_t((1 << zero.width) - 1)};
        m.srcs = {o};
        m.loc = f_.insts[i].loc;
        Push(m, true);
      }
    if (auto it = hoisted_.find(i); it != hoisted_.end())
      for (ir::ValueId t : it->second) {
        emittingHoisted_ = true;
        EmitInst(t);
        emittingHoisted_ = false;
      }
  }

  void EmitCopy(ir::ValueId v, const Operand& src) {
    const ir::Inst& in = f_.insts[v];
    MInst m;
    m.op = isa::Opcode::Mov;
    m.dst = DestFor(v, in.width);
    m.pp = in.partial && p_.IsPixel() && p_.major >= 2;
    m.srcs = {src};
    m.loc = in.loc;
    Push(m, true);
  }

  void EmitStore(ir::ValueId s) {
    if (storeCoalesced_[s]) return;
    const ir::Inst& st = f_.insts[s];
    uint32_t var = VarVreg(st);
    ir::ValueId x = st.args[0];
    // storing what the element already holds (its own Load, not written since): nothing to do
    if (f_.insts[x].op == Op::Load && SameElement(f_.insts[x], st) && !loadCopy_[x]) return;
    int w = sel_.vregs[var].width, xw = f_.insts[x].width;
    std::array<int8_t, 4> c{-1, -1, -1, -1};
    for (int k = 0; k < w; ++k) c[size_t(k)] = int8_t(xw == 1 ? 0 : k);
    MInst m;
    m.op = isa::Opcode::Mov;
    m.dst = {false, var, uint8_t((1 << w) - 1)};
    m.pp = f_.insts[x].partial && p_.IsPixel() && p_.major >= 2;
    m.srcs = {MakeOperand(x, c, st.loc)};
    m.loc = st.loc;
    Push(m, true);
  }

  // ---- flow control ----
  // A Uniform read only as the condition of an if b# (or as a loop count) is no float operand.
  bool ConditionOnly(const ir::Inst& in) const {
    if (in.op != Op::Uniform) return false;
    size_t u = size_t(in.param);
    return plan_.boolUniform[u];
  }

  // Comparisons an if_comp / break_comp / setp tests directly are not computed when nothing else reads them.
  void FoldConditions() {
    folded_.assign(f_.insts.size(), false);
    storeCoalesced_.assign(f_.insts.size(), false);
    for (size_t i = 0; i < f_.insts.size(); ++i) {
      const ir::Inst& in = f_.insts[i];
      if (in.dead || !(in.op == Op::BreakIf || (in.op == Op::If && plan_.ifKind[i] != IfKind::Static))) continue;
      Comparison c = ConditionOf(f_, in.args[0]);
      if (!c.againstNeg && uses_[in.args[0]] == 1) folded_[in.args[0]] = true;
    }
  }

  OperandList CompareOperands(ir::ValueId cond, const SourceLoc& loc, uint8_t& control) {
    Comparison c = ConditionOf(f_, cond);
    control = c.control;
    const std::array<int8_t, 4> rep{0, 0, 0, 0};
    if (c.againstNeg) {
      Operand a = MakeOperand(cond, rep, loc), b = a;
      b.neg = !b.neg;
      return {a, b};
    }
    return {MakeOperand(c.a, rep, loc), MakeOperand(c.b, rep, loc)};
  }

  uint32_t IntRegister(const ir::LoopInfo& li) {
    if (li.tripUniform >= 0) return uint32_t(uniformReg_[size_t(li.tripUniform)] + li.tripUniformReg);
    std::array<int32_t, 4> v{li.trip, li.start, li.step, 0};
    for (const IntDef& d : sel_.defis)
      if (d.v == v) return uint32_t(d.reg);
    sel_.defis.push_back({nextInt_++, v});
    return uint32_t(sel_.defis.back().reg);
  }

  void EmitFlow(ir::ValueId v) {
    const ir::Inst& in = f_.insts[v];
    a0Value_ = kNoValue;  // control flow joins: a0 is loaded again after every marker
    MInst m;
    m.hasDst = false;
    m.loc = in.loc;
    m.componentWise = false;
    auto scalarOperand = [](OperandKind k, uint32_t id) {
      Operand o;
      o.kind = k;
      o.id = id;
      o.lane = {0, 1, 2, 3};
      return o;
    };
    switch (in.op) {
      case Op::If: {
        IfKind k = plan_.ifKind[v];
        flowStack_.push_back(k);
        if (k == IfKind::Static) {
          m.op = isa::Opcode::If;
          m.srcs = {scalarOperand(OperandKind::ConstBool, uint32_t(uniformReg_[size_t(plan_.ifBool[v])]))};
          Push(m, false);
          return;
        }
        if (k == IfKind::Predicated) {
          MInst sp;
          sp.op = isa::Opcode::Setp;
          sp.loc = in.loc;
          sp.dst = {false, 0, 0xF, true, isa::RegType::Predicate};
          sp.srcs = CompareOperands(in.args[0], in.loc, sp.control);
          Push(sp, false);
          predicate_ = 1;
          return;
        }
        m.op = isa::Opcode::Ifc;
        m.srcs = CompareOperands(in.args[0], in.loc, m.control);
        Push(m, false);
        return;
      }
      case Op::Else:
        if (!flowStack_.empty() && flowStack_.back() == IfKind::Predicated) {
          predicate_ = -1;
          return;
        }
        m.op = isa::Opcode::Else;
        Push(m, false);
        return;
      case Op::EndIf: {
        IfKind k = flowStack_.empty() ? IfKind::Dynamic : flowStack_.back();
        if (!flowStack_.empty()) flowStack_.pop_back();
        if (k == IfKind::Predicated) {
          predicate_ = 0;
          return;
        }
        m.op = isa::Opcode::Endif;
        Push(m, false);
        return;
      }
      case Op::Loop: {
        const ir::LoopInfo& li = f_.loops[size_t(in.param)];
        size_t l = size_t(in.param);
        loopStack_.push_back(l);
        if (plan_.loopShadow[l]) {
          ir::Inst start;
          start.op = Op::Const;
          start.width = 1;
          start.f[0] = float(li.start);
          Base b = ConstBase(start);
          Operand o;
          o.kind = b.kind;
          o.id = b.id;
          o.lane = {b.map[0], -1, -1, -1};
          MInst mv;
          mv.op = isa::Opcode::Mov;
          mv.dst = {false, shadow_[l], 1};
          mv.srcs = {o};
          mv.loc = in.loc;
          Push(mv, true);
        }
        uint32_t reg = IntRegister(li);
        if (plan_.loopAL[l]) {
          m.op = isa::Opcode::Loop;
          m.srcs = {scalarOperand(OperandKind::LoopCounter, 0), scalarOperand(OperandKind::ConstInt, reg)};
        } else {
          m.op = isa::Opcode::Rep;
          m.srcs = {scalarOperand(OperandKind::ConstInt, reg)};
        }
        Push(m, false);
        return;
      }
      case Op::EndLoop: {
        size_t l = loopStack_.empty() ? 0 : loopStack_.back();
        if (!loopStack_.empty()) loopStack_.pop_back();
        if (l < f_.loops.size() && plan_.loopShadow[l]) {
          ir::Inst step;
          step.op = Op::Const;
          step.width = 1;
          step.f[0] = float(f_.loops[l].step);
          Base b = ConstBase(step);
          Operand o;
          o.kind = b.kind;
          o.id = b.id;
          o.lane = {b.map[0], -1, -1, -1};
          Operand self{OperandKind::VReg, shadow_[l], {0, -1, -1, -1}, false};
          MInst add;
          add.op = isa::Opcode::Add;
          add.dst = {false, shadow_[l], 1};
          add.srcs = {self, o};
          add.loc = in.loc;
          Push(add, true);
        }
        m.op = l < f_.loops.size() && plan_.loopAL[l] ? isa::Opcode::Endloop : isa::Opcode::Endrep;
        Push(m, false);
        return;
      }
      case Op::Break:
        m.op = isa::Opcode::Break;
        Push(m, false);
        return;
      case Op::BreakIf:
        m.op = isa::Opcode::Breakc;
        m.srcs = CompareOperands(in.args[0], in.loc, m.control);
        Push(m, false);
        return;
      default: return;
    }
  }

  const ir::Function& f_;
  const profiles::Profile& p_;
  isa::Version v_;
  DiagEngine& diags_;
  Selection sel_;
  std::vector<int> uses_;
  std::vector<int> uniformReg_;
  std::vector<Place> place_;
  std::vector<bool> satFolded_;
  std::vector<bool> shiftFolded_;   // ps_1_x: x + x folded into x's _x2
  std::vector<int8_t> shiftOn_;
  std::vector<bool> satOn_;         // _sat on the instruction computing the value (a saturate folded into it)
  int nextConst_ = 0;
  int nextInt_ = 0;  // the first i# register after the int uniforms (defi for constant trip counts)
  static constexpr ir::ValueId kNoValue = ~ir::ValueId(0);
  FlowPlan plan_;
  std::map<uint64_t, uint32_t> varVreg_;             // (variable, element) -> its register
  std::vector<bool> storeCoalesced_, loadCopy_, folded_;
  std::vector<uint32_t> shadow_;                     // per loop: the register counting its LoopIndex
  std::map<ir::ValueId, std::vector<uint32_t>> zeroInit_;     // before instruction: variables that start at 0
  std::map<ir::ValueId, std::vector<ir::ValueId>> hoisted_;   // before marker: texture reads moved out
  bool emittingHoisted_ = false;
  int8_t predicate_ = 0;                             // inside a predicated branch: 1 (p0), -1 (!p0)
  std::vector<IfKind> flowStack_;
  std::vector<size_t> loopStack_;
  ir::ValueId a0Value_ = kNoValue;                   // the index a0.x holds
  std::unordered_map<uint32_t, std::pair<size_t, int>> constAt_;   // literal bits -> first (def, component) holding them
  std::unordered_map<uint32_t, std::vector<size_t>> firstComp_;   // bits of a def's .x -> defs, in order
  std::set<size_t> defsWithFree_;                                 // defs with a free component
  std::map<std::array<uint32_t, 4>, size_t> ps1Defs_;             // ps_1_x: def bits -> def
  const bool ps1_ = p_.IsPixel() && p_.major == 1;
  std::vector<int> inputVreg_;  // ps_1_4: the register texcrd copied an input into
  uint32_t colorVreg_ = UINT32_MAX;  // ps_1_x: r0, the output colour
};

}  // namespace

std::optional<Selection> Select(const ir::Function& f, const profiles::Profile& profile, DiagEngine& diags) {
  Selector s(f, profile, diags);
  auto sel = s.Run();
  if (sel) sel->registerLevelDependentReads = profile.IsPixel() && profile.dependentReadOrder >= 0;
  return sel;
}

}  // namespace hlslc::codegen
