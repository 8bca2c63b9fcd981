// The machine's state around the interpreter: register files, the model, what Reset clears, the constants
// broadcast over the lanes, and Run (the runner seam, then the interpreter of vm/exec/run.cpp).
#include "vm/exec/machine.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "vm/exec/run.h"

namespace hlslc::vm {

Machine::Machine(const Program& p, Numerics n) : p_(p) {
  // ps_1_x registers are fixed point: ps_1_1-1_3 hold -1..1 (PixelShader1xMaxValue minimum), ps_1_4 -8..8
  if (p.version.IsPixel() && p.version.major == 1) fixedRange_ = p.version.minor == 4 ? 8.f : 1.f;
  int total = 0;
  for (size_t f = 0; f < std::size(kFileSizes); ++f) {
    base_[f] = total;
    total += kFileSizes[f];
  }
  regs_.resize(size_t(total));
  Analyze();
  SetNumerics(n);
}

namespace {
bool IsConstFile(File f) { return f == File::Const || f == File::ConstInt || f == File::ConstBool; }
// Flow control as the ISA table classes it (vm/isa/opcodes.def, kind F), and label: not straight-line code.
bool IsFlow(isa::Opcode op) {
  if (op == isa::Opcode::Label) return true;
  const isa::OpInfo* info = isa::FindOp(uint16_t(op));
  return info && info->kind == isa::OpKind::Flow;
}
}  // namespace

// What the program touches: the registers (for Reset), the constants it reads directly (broadcast per Run), and
// which instructions may compute in place.
void Machine::Analyze() {
  const auto& code = p_.code;
  // reset: per register, the components Reset clears (a bit per component)
  std::vector<uint8_t> used(regs_.size(), 0), written(regs_.size(), 0), reset(regs_.size(), 0);
  bool straight = true;
  auto slotOf = [&](File f, int index) -> int {
    if (IsConstFile(f) || f == File::Sampler || f == File::Label) return -1;
    if (index < 0 || index >= kFileSizes[size_t(f)]) return -1;
    return base_[size_t(f)] + index;
  };
  auto wholeFile = [&](File f) {
    for (int i = 0; i < kFileSizes[size_t(f)]; ++i) used[size_t(base_[size_t(f)] + i)] = 1, reset[size_t(base_[size_t(f)] + i)] = 0xF;
  };
  auto constSlot = [&](File f, int index) {
    for (size_t i = 0; i < constSlots_.size(); ++i)
      if (constSlots_[i] == std::pair<File, int>{f, index}) return int(i);
    constSlots_.push_back({f, index});
    return int(constSlots_.size() - 1);
  };
  srcSlot_.assign(code.size() * 5, -1);
  inPlace_.assign(code.size(), 0);
  for (const XInst& in : code)
    if (IsFlow(in.op) || in.predicated) straight = false;
  if (p_.version.IsPixel() && p_.version.major == 1) straight = false;  // texture ops read their destination
  straight_ = straight;
  for (size_t pc = 0; pc < code.size(); ++pc) {
    const XInst& in = code[pc];
    bool matrix = in.op == isa::Opcode::M4x4 || in.op == isa::Opcode::M4x3 || in.op == isa::Opcode::M3x4 ||
                  in.op == isa::Opcode::M3x3 || in.op == isa::Opcode::M3x2;
    bool alias = false;
    int dslot = slotOf(in.dst.file, in.dst.index);
    // The components of source k the instruction reads: a component-wise operation reads, for each component
    // of its write mask, the one its swizzle puts there; dp3 and nrm the first three of the swizzle; any other
    // (and the predicate) every component its swizzle names.
    auto readComps = [&](const XSrc& s, int k) {
      using isa::Opcode;
      int n = 4;
      uint8_t lanesOf = 0xF;
      switch (in.op) {
        case Opcode::Mov: case Opcode::Add: case Opcode::Sub: case Opcode::Mul: case Opcode::Mad: case Opcode::Min:
        case Opcode::Max: case Opcode::Slt: case Opcode::Sge: case Opcode::Cmp: case Opcode::Lrp: case Opcode::Frc:
        case Opcode::Abs:
          if (k < 4 && !matrix) lanesOf = in.dst.mask;
          break;
        case Opcode::Dp3: case Opcode::Nrm:
          if (k < 4) n = 3;
          break;
        default: break;
      }
      uint8_t comps = 0;
      for (int c = 0; c < n; ++c)
        if (lanesOf & (1 << c)) comps = uint8_t(comps | (1 << s.swz[size_t(c)]));
      return comps;
    };
    auto readSrc = [&](const XSrc& s, int k) {
      if (s.relative) {
        int a = slotOf(s.relFile, 0);
        if (a >= 0) used[size_t(a)] = 1, reset[size_t(a)] = 0xF;
        if (!IsConstFile(s.file)) {
          wholeFile(s.file);
          alias = alias || s.file == in.dst.file;
        }
        return;
      }
      if (IsConstFile(s.file)) {
        int rows = matrix && k == 1 ? 4 : 1;
        int first = constSlot(s.file, s.index);
        for (int r = 1; r < rows; ++r) constSlot(s.file, s.index + r);
        srcSlot_[pc * 5 + size_t(k)] = first;
        return;
      }
      int rows = matrix && k == 1 ? 4 : 1;
      for (int r = 0; r < rows; ++r) {
        int sl = slotOf(s.file, s.index + r);
        if (sl < 0) continue;
        used[size_t(sl)] = 1;
        if (sl == dslot) alias = true;
        // straight-line code: only what is read before it is written (Reset clears a component row of 64 lanes)
        reset[size_t(sl)] |= straight ? uint8_t(readComps(s, k) & ~written[size_t(sl)] & 0xF) : 0xF;
      }
    };
    for (int k = 0; k < in.nsrc && k < 4; ++k) readSrc(in.src[size_t(k)], k);
    if (in.predicated) readSrc(in.pred, 4);
    if (matrix) {
      // the rows of a matrix come from consecutive constants: the slots must be consecutive too
      const XSrc& s = in.src[1];
      if (IsConstFile(s.file) && !s.relative) {
        int first = int(constSlots_.size());
        for (int r = 0; r < 4; ++r) constSlots_.push_back({s.file, s.index + r});
        srcSlot_[pc * 5 + 1] = first;
      }
    }
    if (dslot >= 0) {
      used[size_t(dslot)] = 1;
      // texkill, texcoord and tex read their destination register; outside straight-line code every register
      // the program touches is cleared
      bool readsDst = in.op == isa::Opcode::Texkill || in.op == isa::Opcode::Texcoord || in.op == isa::Opcode::Tex;
      if (!straight) reset[size_t(dslot)] = 0xF;
      else if (readsDst) reset[size_t(dslot)] |= uint8_t(~written[size_t(dslot)] & 0xF);
      written[size_t(dslot)] |= in.dst.mask;
    }
    // texcoord reads its destination lane by lane: never in place
    inPlace_[pc] = !alias && !in.predicated && dslot >= 0 && in.op != isa::Opcode::Texcoord;
  }
  // Registers read from outside the program (inputs the caller sets, vPos/vFace) are reset like the rest when
  // read; with flow control, the loop counter and the address registers always start at 0.
  if (!straight)
    for (File f : {File::Loop, File::Addr, File::Predicate})
      for (int i = 0; i < kFileSizes[size_t(f)]; ++i) used[size_t(base_[size_t(f)] + i)] = 1, reset[size_t(base_[size_t(f)] + i)] = 0xF;
  for (size_t i = 0; i < regs_.size(); ++i) {
    if (used[i]) usedSlots_.push_back(int(i));
    for (int c = 0; c < 4; ++c)
      if (reset[i] & (1 << c)) resetRows_.push_back(int(i) * 4 + c);
  }
}

void Machine::SetNumerics(Numerics n) {
  numerics_ = n;
  constCacheKind_ = 0;  // the broadcast constants are rounded by the model: broadcast again
  planTag_ = nullptr;   // the planned steps depend on the model (rounding, math mode): plan again
  // The model applies to ps_2_0 and later; vertex shaders and ps_1_x (fixed point) run fp32, or double under ref.
  bool floatPixel = p_.version.IsPixel() && p_.version.major >= 2;
  effective_ = n.precision == Precision::Ref || floatPixel ? n.precision : Precision::Fp32;
  rounding_ = effective_ == Precision::Fp24   ? Rounding::Fp24
              : effective_ == Precision::Fp16 ? Rounding::Fp16
              : effective_ == Precision::Pp   ? Rounding::Pp
                                              : Rounding::None;
  doubleEngine_ = effective_ == Precision::Fp24 || effective_ == Precision::Ref;
  regsD_.assign(doubleEngine_ ? regs_.size() : 0, VecD{});
  for (Vec& v : regs_)
    for (Lanes& l : v) l.fill(0);
  Reset();
}

void Machine::SetInputs(const std::vector<std::pair<File, int>>& regs) {
  for (auto [f, index] : regs) {
    int slot = base_[size_t(f)] + index;
    resetRows_.erase(std::remove_if(resetRows_.begin(), resetRows_.end(), [&](int r) { return r / 4 == slot; }), resetRows_.end());
  }
}

void Machine::Reset() {
  // (the double registers need no clearing: Interpret widens every register the program touches into them)
  for (int r : resetRows_) regs_[size_t(r / 4)][size_t(r % 4)].fill(0);
  killed = 0;
}

Vec& Machine::Reg(File f, int index) { return regs_[size_t(base_[size_t(f)] + index)]; }
VecD& Machine::RegD(File f, int index) {
  if (regsD_.empty()) regsD_.assign(regs_.size(), VecD{});  // under the float engine: zeros, never read
  return regsD_[size_t(base_[size_t(f)] + index)];
}
template <> VecT<float>& Machine::R<float>(File f, int index) { return regs_[size_t(base_[size_t(f)] + index)]; }
template <> VecT<double>& Machine::R<double>(File f, int index) { return regsD_[size_t(base_[size_t(f)] + index)]; }

// Inputs enter in the model's format: fp24/fp16 every input (v#, t#, vPos, vFace), pp the dcl_pp inputs.
template <class T> void Machine::RoundInputs() {
  auto roundReg = [&](File f, int index) {
    for (auto& comp : R<T>(f, index))
      for (T& x : comp) x = RoundAs(x, rounding_ == Rounding::Fp24);
  };
  if (rounding_ == Rounding::Pp) {
    for (const Program::Decl& d : p_.decls)
      if (d.pp && (d.file == File::Input || d.file == File::Texture)) roundReg(d.file, d.index);
    return;
  }
  for (File f : {File::Input, File::Texture, File::Misc})
    for (int i = 0; i < kFileSizes[size_t(f)]; ++i) roundReg(f, i);
}

// The constants the program reads directly, as the model stores them: ps_1_x clamps them to -1..1, fp24/fp16
// round them (as a read of the constant would).
template <class T> void Machine::BroadcastConstants() {
  auto& table = [&]() -> AlignedVector<VecT<T>>& {
    if constexpr (std::is_same_v<T, float>) return constF_;
    else return constD_;
  }();
  // The values of the last broadcast are kept: a batch whose constants (and model) did not change since, as in
  // every batch of a draw, rewrites nothing (the table holds those values already).
  const bool sameTable = table.size() == constSlots_.size() && constCacheKind_ == (std::is_same_v<T, float> ? 1 : 2);
  constCache_.resize(constSlots_.size());
  table.resize(constSlots_.size());
  constCacheKind_ = std::is_same_v<T, float> ? 1 : 2;
  for (size_t i = 0; i < constSlots_.size(); ++i) {
    auto [file, idx] = constSlots_[i];
    std::array<float, 4> v{0, 0, 0, 0};
    if (constants_) {
      if (file == File::Const && idx >= 0 && size_t(idx) < constants_->f.size()) v = constants_->f[size_t(idx)];
      if (file == File::ConstInt && idx >= 0 && size_t(idx) < constants_->i.size())
        for (int c = 0; c < 4; ++c) v[size_t(c)] = float(constants_->i[size_t(idx)][size_t(c)]);
      if (file == File::ConstBool && idx >= 0 && size_t(idx) < constants_->b.size()) v.fill(constants_->b[size_t(idx)] ? 1.f : 0.f);
    }
    if (sameTable && std::memcmp(&constCache_[i], &v, sizeof v) == 0) continue;  // bits, so NaNs compare too
    constCache_[i] = v;
    for (int c = 0; c < 4; ++c) {
      T x = fixedRange_ > 0 ? std::clamp(v[size_t(c)], -1.f, 1.f) : v[size_t(c)];
      if (rounding_ == Rounding::Fp24 || rounding_ == Rounding::Fp16) x = RoundAs(x, rounding_ == Rounding::Fp24);
      table[i][size_t(c)].fill(x);
    }
  }
}

ExecStatus Machine::Run() {
  if (runner) return runner->Run(*this);
  return Interpret();
}

ExecStatus Machine::Interpret() {
  const bool z = numerics_.zeroTimesInf == ZeroTimesInf::Zero;
  if (!doubleEngine_) {
    BroadcastConstants<float>();
    if (rounding_ != Rounding::None) RoundInputs<float>();
    return RunFloat(*this, rounding_ != Rounding::None, z);
  }
  // The double engine: widen (exact), run, narrow (fp24 values are floats; ref rounds to nearest float).
  // Only the registers the program touches (usedSlots_): no other is read or written by it, and their double
  // copies stay the zeros SetNumerics gave them.
  BroadcastConstants<double>();
  for (int i : usedSlots_)
    for (int c = 0; c < 4; ++c)
      for (int l = 0; l < kLanes; ++l) regsD_[size_t(i)][size_t(c)][size_t(l)] = regs_[size_t(i)][size_t(c)][size_t(l)];
  if (rounding_ != Rounding::None) RoundInputs<double>();
  ExecStatus st = RunDouble(*this, z);
  for (int i : usedSlots_)
    for (int c = 0; c < 4; ++c)
      for (int l = 0; l < kLanes; ++l) regs_[size_t(i)][size_t(c)][size_t(l)] = RoundFp32(regsD_[size_t(i)][size_t(c)][size_t(l)]);
  return st;
}

}  // namespace hlslc::vm
