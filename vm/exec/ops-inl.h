// The interpreter's instructions over a batch (included by vm/exec/run.cpp inside each SIMD target's namespace;
// no include guard on purpose: one copy per target). See run.cpp for the design and the numeric policy.

constexpr LaneMask kAll = kAllLanes;

template <class T> inline T Rcp(T f) { return f == 0 ? T(FLT_MAX) : (f == 1 ? T(1) : 1 / f); }
template <class T> inline T Rsq(T f) {
  f = std::fabs(f);
  return f == 0 ? T(FLT_MAX) : (f == 1 ? T(1) : 1 / std::sqrt(f));
}
template <class T> inline T Log2(T f) {
  f = std::fabs(f);
  return f == 0 ? T(-FLT_MAX) : std::log2(f);
}
// The lanes where pred(l) holds, as a mask. One place builds lane masks from per-lane conditions: gcc 12 under
// -fsanitize=address,undefined miscompiled the reduction `m |= LaneMask(cond) << l` (a predicated write lost
// every lane, tests/unit/test_vm.cpp "predication"); a branch per lane keeps it out of that vectoriser path.
template <class F> inline LaneMask LanesWhere(F pred) {
  LaneMask m = 0;
  for (int l = 0; l < kLanes; ++l)
    if (pred(l)) m |= LaneMask(1) << l;
  return m;
}
template <class T> inline T Min(T a, T b) { return a < b ? a : b; }
template <class T> inline T Max(T a, T b) { return a >= b ? a : b; }
// a * b, and under ZeroTimesInf::Zero (kZ) 0 times inf or NaN is +0 (docs/vm.md); every other product is IEEE's.
template <bool kZ, class T> inline T Mul(T a, T b) {
  if constexpr (kZ) {
    if ((a == 0 && !std::isfinite(b)) || (b == 0 && !std::isfinite(a))) return T(0);
  }
  return a * b;
}
// The fraction bits math mode d3d9 keeps (docs/vm.md): MSDocs rcp/rsq (abs error 2^-22 on their range),
// exp/log (21 bits), expp/logp (10 bits), pow (15 bits).
inline int GuaranteedBits(isa::Opcode op) {
  switch (op) {
    case isa::Opcode::Rcp: case isa::Opcode::Rsq: case isa::Opcode::Exp: case isa::Opcode::Log: return 21;
    case isa::Opcode::Expp: case isa::Opcode::Logp: return 10;
    case isa::Opcode::Pow: return 15;
    default: return 64;
  }
}
// rcp, rsq, exp(p), log(p) in double: the base math mode d3d9 truncates (so the bound holds whatever libm's
// float error).
inline double Transcendental(isa::Opcode op, double x) {
  switch (op) {
    case isa::Opcode::Rcp: return Rcp(x);
    case isa::Opcode::Rsq: return Rsq(x);
    case isa::Opcode::Exp: case isa::Opcode::Expp: return std::exp2(x);
    default: return Log2(x);
  }
}
template <class T> inline bool Compare(uint8_t c, T a, T b) {
  switch (c) {
    case 1: return a > b;
    case 2: return a == b;
    case 3: return a >= b;
    case 4: return a < b;
    case 5: return a != b;
    case 6: return a <= b;
    default: return false;
  }
}
// frc: x - floor(x), which rounds up to 1.0 for tiny negative x (-1e-9); the result stays below 1 as the
// instruction requires (docs/vm.md). NaN and infinities give NaN.
template <class T> inline T Fraction(T x) {
  T r = x - std::floor(x);
  return r >= 1 ? std::nextafter(T(1), T(0)) : r;
}

// nrm: Normalize in vm/exec/normalize.h (shared with the JIT's helper).

// An address-register value (a0, aL) as a register offset: out-of-range values (huge, infinite, NaN) give an
// offset that is out of every register file, so the read returns 0 instead of converting out of int range.
template <class T> inline int AddressIndex(T v) { return v > -1e6f && v < 1e6f ? int(v) : (1 << 24); }

// A source operand: the four component rows after the swizzle (and the modifier, applied into scratch).
template <class T> struct Src {
  const T* c[4];
};

#include "vm/exec/plan-inl.h"

template <class T, bool kZ, bool kRound> class Interpreter {
 public:
  using V = VecT<T>;
  explicit Interpreter(Machine& m) : M(m) {}
  ExecStatus Run();

 private:
  // The float engine plans its steps (plan-inl.h); ZeroTimesInf::Zero and the double engine take the generic path.
  static constexpr bool kPlanned = std::is_same_v<T, float> && !kZ;
  static inline const char kPlanTag = 0;  // one address per SIMD target and instantiation
  const PlanStep* Plan();
  void RunStep(const PlanStep& st, const XDst& dst) {
    st.fn(st);
    if constexpr (kRound)
      if (st.round) RoundWritten(R(dst.file, dst.index), dst.mask, kAll);
  }
  ExecStatus Exec(const XInst& in, int pc, LaneMask m);
  V& R(File f, int index) {
    size_t at = size_t(M.base_[size_t(f)] + index);
    if constexpr (std::is_same_v<T, float>) return M.regs_[at];
    else return M.regsD_[at];
  }
  AlignedVector<V>& Table() {
    if constexpr (std::is_same_v<T, float>) return M.constF_;
    else return M.constD_;
  }
  Src<T> Resolve(const XSrc& s, int slot, V& scratch);
  void Materialize(const XSrc& s, int slot, V& out);
  void Write(const XDst& d, const V& v, LaneMask mask);
  void WriteLanes(const XDst& d, const V& v, LaneMask mask, V& r);
  [[gnu::noinline]] void RoundWritten(V& r, uint8_t writeMask, LaneMask mask);
  void Finish(const XDst& d);

  Machine& M;
  V scratch_[5];  // materialised sources (a modifier, relative addressing, the predicate)
  V result_;      // the result when it cannot be computed in place
};

template <class T, bool kZ, bool kRound>
Src<T> Interpreter<T, kZ, kRound>::Resolve(const XSrc& s, int slot, V& scratch) {
  if (!s.relative && s.mod == isa::SrcMod::None) {
    const V* r = nullptr;
    if (slot >= 0) r = &Table()[size_t(slot)];
    else if (s.file != File::Const && s.file != File::ConstInt && s.file != File::ConstBool) r = &R(s.file, s.index);
    if (r) return {{(*r)[s.swz[0]].data(), (*r)[s.swz[1]].data(), (*r)[s.swz[2]].data(), (*r)[s.swz[3]].data()}};
  }
  Materialize(s, slot, scratch);
  return {{scratch[0].data(), scratch[1].data(), scratch[2].data(), scratch[3].data()}};
}

// A source as values: the register (relative addressing per lane), the swizzle, the modifier.
template <class T, bool kZ, bool kRound>
void Interpreter<T, kZ, kRound>::Materialize(const XSrc& s, int slot, V& v) {
  V raw;
  const bool isConst = s.file == File::Const || s.file == File::ConstInt || s.file == File::ConstBool;
  if (isConst && !s.relative && slot >= 0) {
    raw = Table()[size_t(slot)];
  } else if (isConst) {
    const Constants* constants = M.constants_;
    for (int lane = 0; lane < kLanes; ++lane) {
      int idx = s.index;
      if (s.relative) idx += AddressIndex(R(s.relFile, 0)[s.relComp][size_t(lane)]);
      std::array<float, 4> c4{0, 0, 0, 0};
      if (constants) {
        if (s.file == File::Const && idx >= 0 && size_t(idx) < constants->f.size()) c4 = constants->f[size_t(idx)];
        if (s.file == File::ConstInt && idx >= 0 && size_t(idx) < constants->i.size())
          for (int c = 0; c < 4; ++c) c4[size_t(c)] = float(constants->i[size_t(idx)][size_t(c)]);
        if (s.file == File::ConstBool && idx >= 0 && size_t(idx) < constants->b.size()) c4.fill(constants->b[size_t(idx)] ? 1.f : 0.f);
      }
      for (int c = 0; c < 4; ++c) raw[size_t(c)][size_t(lane)] = M.fixedRange_ > 0 ? std::clamp(c4[size_t(c)], -1.f, 1.f) : c4[size_t(c)];
    }
    // fp24/fp16: constants are held in the model's format, rounded as they are read
    if (M.rounding_ == Machine::Rounding::Fp24 || M.rounding_ == Machine::Rounding::Fp16)
      for (auto& comp : raw)
        for (T& x : comp) x = RoundAs(x, M.rounding_ == Machine::Rounding::Fp24);
  } else if (s.relative) {
    int size = kFileSizes[size_t(s.file)];
    for (int lane = 0; lane < kLanes; ++lane) {
      int idx = s.index + AddressIndex(R(s.relFile, 0)[s.relComp][size_t(lane)]);
      for (int c = 0; c < 4; ++c) raw[size_t(c)][size_t(lane)] = (idx >= 0 && idx < size) ? R(s.file, idx)[size_t(c)][size_t(lane)] : T(0);
    }
  } else {
    // a register: the swizzled rows copied once (no copy of the whole register first)
    const V& r = R(s.file, s.index);
    for (int c = 0; c < 4; ++c) v[size_t(c)] = r[s.swz[size_t(c)]];
  }
  if (isConst || s.relative)
    for (int c = 0; c < 4; ++c) v[size_t(c)] = raw[s.swz[size_t(c)]];
  using isa::SrcMod;
  if (s.mod == SrcMod::None) return;
  for (int c = 0; c < 4; ++c) {
    T* x = v[size_t(c)].data();
    switch (s.mod) {
      case SrcMod::None: break;
      case SrcMod::Neg: for (int l = 0; l < kLanes; ++l) x[l] = -x[l]; break;
      case SrcMod::Bias: for (int l = 0; l < kLanes; ++l) x[l] = x[l] - T(0.5f); break;
      case SrcMod::BiasNeg: for (int l = 0; l < kLanes; ++l) x[l] = -(x[l] - T(0.5f)); break;
      case SrcMod::Sign: for (int l = 0; l < kLanes; ++l) x[l] = 2 * x[l] - 1; break;
      case SrcMod::SignNeg: for (int l = 0; l < kLanes; ++l) x[l] = -(2 * x[l] - 1); break;
      case SrcMod::Comp: for (int l = 0; l < kLanes; ++l) x[l] = 1 - x[l]; break;
      case SrcMod::X2: for (int l = 0; l < kLanes; ++l) x[l] = 2 * x[l]; break;
      case SrcMod::X2Neg: for (int l = 0; l < kLanes; ++l) x[l] = -2 * x[l]; break;
      case SrcMod::Abs: for (int l = 0; l < kLanes; ++l) x[l] = std::fabs(x[l]); break;
      case SrcMod::AbsNeg: for (int l = 0; l < kLanes; ++l) x[l] = -std::fabs(x[l]); break;
      case SrcMod::Not: for (int l = 0; l < kLanes; ++l) x[l] = x[l] != 0 ? T(0) : T(1); break;
      case SrcMod::Dz:
      case SrcMod::Dw: break;  // applied by the texture instructions
    }
  }
  if (s.mod == SrcMod::Dz || s.mod == SrcMod::Dw) {
    int d = s.mod == SrcMod::Dz ? 2 : 3;
    for (int lane = 0; lane < kLanes; ++lane) {
      T w = v[size_t(d)][size_t(lane)];
      for (int c = 0; c < 2; ++c) v[size_t(c)][size_t(lane)] = w != 0 ? v[size_t(c)][size_t(lane)] / w : 0;
    }
  }
}

// The one place registers are written from a separate result: shift, _sat, write mask, execution mask, then the
// precision model's rounding (fp24, fp16, _pp under pp; ps_1_x fixed point).
template <class T, bool kZ, bool kRound>
void Interpreter<T, kZ, kRound>::Write(const XDst& d, const V& v, LaneMask mask) {
  V& r = R(d.file, d.index);
  if (mask == kAll && !d.shift && M.fixedRange_ == 0) {
    for (int c = 0; c < 4; ++c) {
      if (!(d.mask & (1 << c))) continue;
      T* __restrict out = r[size_t(c)].data();
      const T* __restrict in = v[size_t(c)].data();
      if (d.sat) {
        for (int lane = 0; lane < kLanes; ++lane) {
          T x = in[lane];
          out[lane] = x > 1 ? T(1) : (x > 0 ? x : T(0));  // NaN saturates to 0
        }
      } else {
        for (int lane = 0; lane < kLanes; ++lane) out[lane] = in[lane];
      }
    }
  } else {
    WriteLanes(d, v, mask, r);
  }
  if constexpr (kRound)
    if (M.rounding_ != Machine::Rounding::None && (M.rounding_ != Machine::Rounding::Pp || d.pp)) RoundWritten(r, d.mask, mask);
}

// A result computed in place (all lanes, no shift, no fixed point): _sat and the model's rounding.
template <class T, bool kZ, bool kRound> void Interpreter<T, kZ, kRound>::Finish(const XDst& d) {
  V& r = R(d.file, d.index);
  if (d.sat)
    for (int c = 0; c < 4; ++c) {
      if (!(d.mask & (1 << c))) continue;
      T* x = r[size_t(c)].data();
      for (int lane = 0; lane < kLanes; ++lane) x[lane] = x[lane] > 1 ? T(1) : (x[lane] > 0 ? x[lane] : T(0));
    }
  if constexpr (kRound)
    if (M.rounding_ != Machine::Rounding::None && (M.rounding_ != Machine::Rounding::Pp || d.pp)) RoundWritten(r, d.mask, kAll);
}

template <class T, bool kZ, bool kRound>
void Interpreter<T, kZ, kRound>::WriteLanes(const XDst& d, const V& v, LaneMask mask, V& r) {
  T scale = d.shift >= 0 ? T(1 << d.shift) : T(1) / T(1 << -d.shift);
  const T range = T(M.fixedRange_);
  for (int c = 0; c < 4; ++c) {
    if (!(d.mask & (1 << c))) continue;
    for (int lane = 0; lane < kLanes; ++lane) {
      if (!(mask & (LaneMask(1) << lane))) continue;
      T x = v[size_t(c)][size_t(lane)];
      if (d.shift) x *= scale;
      if (d.sat) x = x > 1 ? T(1) : (x > 0 ? x : T(0));  // NaN saturates to 0
      if (range > 0 && (d.file == File::Temp || d.file == File::Texture)) {
        // ps_1_x fixed point: -range..+range with 8 fractional bits (docs/vm.md)
        x = std::isnan(x) ? T(0) : std::clamp(x, -range, range);
        x = std::nearbyint(x * 256) / 256;
      }
      r[size_t(c)][size_t(lane)] = x;
    }
  }
}

template <class T, bool kZ, bool kRound>
void Interpreter<T, kZ, kRound>::RoundWritten(V& r, uint8_t writeMask, LaneMask mask) {
  const bool fp24 = M.rounding_ == Machine::Rounding::Fp24;
  for (int c = 0; c < 4; ++c) {
    if (!(writeMask & (1 << c))) continue;
    for (int lane = 0; lane < kLanes; ++lane)
      if (mask & (LaneMask(1) << lane)) r[size_t(c)][size_t(lane)] = RoundAs(r[size_t(c)][size_t(lane)], fp24);
  }
}

// The planned steps of this Machine for this instantiation, built on the first Run (and again after SetNumerics
// or when the register or constant storage moved).
template <class T, bool kZ, bool kRound> const PlanStep* Interpreter<T, kZ, kRound>::Plan() {
  if constexpr (!kPlanned) {
    return nullptr;
  } else {
    if (!M.planSteps_) return nullptr;
    if (M.planTag_ != &kPlanTag || M.planRegs_ != M.regs_.data() || M.planConsts_ != M.constF_.data() ||
        M.plan_.size() != M.p_.code.size()) {
      const auto& code = M.p_.code;
      M.plan_.assign(code.size(), PlanStep{});
      for (size_t pc = 0; pc < code.size(); ++pc) {
        const XDst& d = code[pc].dst;
        const bool round = kRound && M.rounding_ != Machine::Rounding::None && (M.rounding_ != Machine::Rounding::Pp || d.pp);
        M.plan_[pc] = PlanInstruction(M, code[pc], int(pc), round);
      }
      M.planTag_ = &kPlanTag;
      M.planRegs_ = M.regs_.data();
      M.planConsts_ = M.constF_.data();
    }
    return M.plan_.data();
  }
}

#include "vm/exec/ops_run-inl.h"
