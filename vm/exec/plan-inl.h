// The planned steps of the float engine (included by vm/exec/ops-inl.h inside each SIMD target's namespace; no
// include guard on purpose). Plan() resolves each instruction once per Machine into a PlanStep: a handler
// specialised for the opcode, the source modifiers (none, or neg/abs/-abs as bit operations) and _sat, and the
// component rows of every operand (the swizzle and the register file applied) as pointers. Running a step is
// one indirect call; the handler loads, computes and stores Highway vectors of the target's width with no
// per-source switch, no Resolve and no copy of a source or the result. What a step computes is the generic
// path's (Interpreter::Exec) operation for operation, so the bits are the same; everything a handler does not
// cover (relative addressing, other modifiers, predication, shifts, texture reads, transcendentals, math
// d3d9, ZeroTimesInf::Zero, the double engine, a destination row a later component of the same instruction
// reads) keeps the generic path.

namespace hn = hwy::HWY_NAMESPACE;
using DF = hn::ScalableTag<float>;
using VF = hn::Vec<DF>;
using DU = hn::RebindToUnsigned<DF>;

// Source k's modifier applied to v when the step has any (kMod).
template <bool kMod> HWY_INLINE VF Mod(const PlanStep& st, int k, VF v) {
  if constexpr (kMod) {
    const DF d;
    const DU du;
    v = hn::BitCast(d, hn::Xor(hn::And(hn::BitCast(du, v), hn::Set(du, st.andBits[k])), hn::Set(du, st.xorBits[k])));
  }
  return v;
}
// A source vector at lane l: the row's values, the modifier applied.
template <bool kMod> HWY_INLINE VF In(const PlanStep& st, int k, int c, size_t l) {
  return Mod<kMod>(st, k, hn::LoadU(DF(), st.s[k][c] + l));
}
// _sat: x > 1 ? 1 : (x > 0 ? x : 0) (NaN saturates to 0), as Interpreter::Write.
template <bool kSat> HWY_INLINE VF Sat(VF x) {
  if constexpr (kSat) {
    const DF d;
    const VF one = hn::Set(d, 1.0f);
    return hn::IfThenElse(hn::Gt(x, one), one, hn::IfThenElseZero(hn::Gt(x, hn::Zero(d)), x));
  } else {
    return x;
  }
}

// The component-wise operations, as Exec's lambdas (no FMA: the multiply rounds before the add).
struct OpMov { static VF F(VF a, VF, VF) { return a; } };
struct OpAdd { static VF F(VF a, VF b, VF) { return hn::Add(a, b); } };
struct OpSub { static VF F(VF a, VF b, VF) { return hn::Sub(a, b); } };
struct OpMul { static VF F(VF a, VF b, VF) { return hn::Mul(a, b); } };
struct OpMad { static VF F(VF a, VF b, VF e) { return hn::Add(hn::Mul(a, b), e); } };
struct OpMin { static VF F(VF a, VF b, VF) { return hn::IfThenElse(hn::Lt(a, b), a, b); } };
struct OpMax { static VF F(VF a, VF b, VF) { return hn::IfThenElse(hn::Ge(a, b), a, b); } };
struct OpSlt { static VF F(VF a, VF b, VF) { return hn::IfThenElseZero(hn::Lt(a, b), hn::Set(DF(), 1.0f)); } };
struct OpSge { static VF F(VF a, VF b, VF) { return hn::IfThenElseZero(hn::Ge(a, b), hn::Set(DF(), 1.0f)); } };
struct OpCmp { static VF F(VF a, VF b, VF e) { return hn::IfThenElse(hn::Ge(a, hn::Zero(DF())), b, e); } };
struct OpAbs { static VF F(VF a, VF, VF) { return hn::Abs(a); } };
struct OpLrp { static VF F(VF a, VF b, VF e) { return hn::Add(hn::Mul(a, hn::Sub(b, e)), e); } };

template <class Op, int kN, bool kMod, bool kSat> void MapStep(const PlanStep& st) {
  const DF d;
  const size_t n = hn::Lanes(d);
  for (int c = 0; c < 4; ++c) {
    if (!(st.mask & (1 << c))) continue;
    float* o = st.o[c];
    const float *x = st.s[0][c], *y = st.s[1][c], *z = st.s[2][c];
    for (size_t l = 0; l < size_t(kLanes); l += n) {
      VF a = Mod<kMod>(st, 0, hn::LoadU(d, x + l));
      VF b = kN > 1 ? Mod<kMod>(st, 1, hn::LoadU(d, y + l)) : a;
      VF e = kN > 2 ? Mod<kMod>(st, 2, hn::LoadU(d, z + l)) : a;
      hn::StoreU(Sat<kSat>(Op::F(a, b, e)), d, o + l);
    }
  }
}

// A scalar result per lane replicated to the write mask's components (all loads of a vector before its stores).
template <bool kSat> HWY_INLINE void Replicate(const PlanStep& st, VF r, size_t l) {
  const DF d;
  r = Sat<kSat>(r);
  for (int c = 0; c < 4; ++c)
    if (st.mask & (1 << c)) hn::StoreU(r, d, st.o[c] + l);
}

// dp3/dp4: ((0 + a0 b0) + a1 b1) + a2 b2 (+ a3 b3), as Exec (the leading 0 + turns -0 into +0).
template <int kN, bool kMod, bool kSat> void DotStep(const PlanStep& st) {
  const DF d;
  const size_t n = hn::Lanes(d);
  for (size_t l = 0; l < size_t(kLanes); l += n) {
    VF s = hn::Add(hn::Zero(d), hn::Mul(In<kMod>(st, 0, 0, l), In<kMod>(st, 1, 0, l)));
    for (int c = 1; c < kN; ++c) s = hn::Add(s, hn::Mul(In<kMod>(st, 0, c, l), In<kMod>(st, 1, c, l)));
    Replicate<kSat>(st, s, l);
  }
}

// rcp: x == 0 ? FLT_MAX : 1 / x; rsq: |x| == 0 ? FLT_MAX : 1 / sqrt(|x|) (math exact; the source row is the
// replicated component, else .w, resolved by Plan).
template <bool kRsq, bool kMod, bool kSat> void RcpStep(const PlanStep& st) {
  const DF d;
  const size_t n = hn::Lanes(d);
  const VF one = hn::Set(d, 1.0f), big = hn::Set(d, FLT_MAX);
  for (size_t l = 0; l < size_t(kLanes); l += n) {
    VF x = In<kMod>(st, 0, 0, l);
    if constexpr (kRsq) x = hn::Abs(x);
    VF r = hn::Div(one, kRsq ? hn::Sqrt(x) : x);
    Replicate<kSat>(st, hn::IfThenElse(hn::Eq(x, hn::Zero(d)), big, r), l);
  }
}

// nrm: the plain formula in vectors, then Normalize for the lanes whose sum is not a normal float (computed
// from the sources before any row is written); Normalize gives the plain formula's bits for the other lanes, so
// this is Exec's result (which runs Normalize on every lane of such a batch).
template <bool kMod, bool kSat> void NrmStep(const PlanStep& st) {
  const DF d;
  const size_t n = hn::Lanes(d);
  alignas(64) float f[kLanes];
  float fix[kLanes][4];  // the special lanes' results (only those are written)
  LaneMask special = 0;
  constexpr float kMin = std::numeric_limits<float>::min(), kMax = std::numeric_limits<float>::max();
  const VF lo = hn::Set(d, kMin), hi = hn::Set(d, kMax);
  auto value = [&](int c, size_t l) {
    uint32_t bits;
    std::memcpy(&bits, st.s[0][c] + l, 4);
    if constexpr (kMod) bits = (bits & st.andBits[0]) ^ st.xorBits[0];
    float v;
    std::memcpy(&v, &bits, 4);
    return v;
  };
  for (size_t l = 0; l < size_t(kLanes); l += n) {
    VF x = In<kMod>(st, 0, 0, l), y = In<kMod>(st, 0, 1, l), z = In<kMod>(st, 0, 2, l);
    VF s = hn::Add(hn::Add(hn::Mul(x, x), hn::Mul(y, y)), hn::Mul(z, z));
    hn::Store(s, d, f + l);
    if (hn::AllFalse(d, hn::Not(hn::And(hn::Ge(s, lo), hn::Le(s, hi))))) continue;
    for (size_t i = l; i < l + n; ++i) {
      if (f[i] >= kMin && f[i] <= kMax) continue;
      special |= LaneMask(1) << i;
      Normalize(value(0, i), value(1, i), value(2, i), value(3, i), fix[i][0], fix[i][1], fix[i][2], fix[i][3]);
    }
  }
  const VF one = hn::Set(d, 1.0f);
  for (size_t l = 0; l < size_t(kLanes); l += n) hn::Store(hn::Div(one, hn::Sqrt(hn::Load(d, f + l))), d, f + l);
  for (int c = 0; c < 4; ++c) {
    if (!(st.mask & (1 << c))) continue;
    float* o = st.o[c];
    for (size_t l = 0; l < size_t(kLanes); l += n) hn::StoreU(Sat<kSat>(hn::Mul(In<kMod>(st, 0, c, l), hn::Load(d, f + l))), d, o + l);
  }
  for (; special; special &= special - 1) {
    const int i = __builtin_ctzll(special);
    for (int c = 0; c < 4; ++c) {
      if (!(st.mask & (1 << c))) continue;
      float x = fix[i][c];
      if constexpr (kSat) x = x > 1 ? 1.0f : (x > 0 ? x : 0.0f);
      st.o[c][i] = x;
    }
  }
}

// The handler of each form: [kMod][kSat].
template <template <bool, bool> class H> constexpr void (*Pick(bool mod, bool sat))(const PlanStep&) {
  return mod ? (sat ? &H<true, true>::Run : &H<true, false>::Run) : (sat ? &H<false, true>::Run : &H<false, false>::Run);
}
template <class Op, int kN> struct Map {
  template <bool kMod, bool kSat> struct H { static void Run(const PlanStep& st) { MapStep<Op, kN, kMod, kSat>(st); } };
};
template <int kN> struct Dot {
  template <bool kMod, bool kSat> struct H { static void Run(const PlanStep& st) { DotStep<kN, kMod, kSat>(st); } };
};
template <bool kRsq> struct RcpH {
  template <bool kMod, bool kSat> struct H { static void Run(const PlanStep& st) { RcpStep<kRsq, kMod, kSat>(st); } };
};
template <bool kMod, bool kSat> struct NrmH { static void Run(const PlanStep& st) { NrmStep<kMod, kSat>(st); } };

// Resolves instruction `in` for Machine m (float engine, straight or inside flow control; the caller runs the
// step only when every lane executes the instruction). Returns a step without a handler for what it does not
// cover.
inline PlanStep PlanInstruction(Machine& M, const XInst& in, int pc, bool round) {
  using isa::Opcode;
  PlanStep st;
  if (in.predicated || in.dst.shift || M.fixedRange_ != 0) return st;
  const bool d3d9 = M.numerics_.math == MathMode::D3D9;
  int nsrc = 0;
  void (*fn)(const PlanStep&) = nullptr;
  bool componentWise = true;  // the result's component c reads component c of each source
  bool mod = false;  // a source has a modifier (all of them are then applied as bit operations)
  for (int k = 0; k < in.nsrc && k < 3; ++k) mod = mod || in.src[size_t(k)].mod != isa::SrcMod::None;
  const bool sat = in.dst.sat;
  switch (in.op) {
    case Opcode::Mov:
      if (in.dst.file == File::Addr) return st;  // vs_1_1 mov a0 rounds: the generic path
      nsrc = 1, fn = Pick<Map<OpMov, 1>::H>(mod, sat);
      break;
    case Opcode::Add: nsrc = 2, fn = Pick<Map<OpAdd, 2>::H>(mod, sat); break;
    case Opcode::Sub: nsrc = 2, fn = Pick<Map<OpSub, 2>::H>(mod, sat); break;
    case Opcode::Mul: nsrc = 2, fn = Pick<Map<OpMul, 2>::H>(mod, sat); break;
    case Opcode::Mad: nsrc = 3, fn = Pick<Map<OpMad, 3>::H>(mod, sat); break;
    case Opcode::Min: nsrc = 2, fn = Pick<Map<OpMin, 2>::H>(mod, sat); break;
    case Opcode::Max: nsrc = 2, fn = Pick<Map<OpMax, 2>::H>(mod, sat); break;
    case Opcode::Slt: nsrc = 2, fn = Pick<Map<OpSlt, 2>::H>(mod, sat); break;
    case Opcode::Sge: nsrc = 2, fn = Pick<Map<OpSge, 2>::H>(mod, sat); break;
    case Opcode::Cmp: nsrc = 3, fn = Pick<Map<OpCmp, 3>::H>(mod, sat); break;
    case Opcode::Abs: nsrc = 1, fn = Pick<Map<OpAbs, 1>::H>(mod, sat); break;
    case Opcode::Lrp: nsrc = 3, fn = Pick<Map<OpLrp, 3>::H>(mod, sat); break;
    case Opcode::Dp3: nsrc = 2, componentWise = false, fn = Pick<Dot<3>::H>(mod, sat); break;
    case Opcode::Dp4: nsrc = 2, componentWise = false, fn = Pick<Dot<4>::H>(mod, sat); break;
    case Opcode::Rcp:
      if (d3d9) return st;
      nsrc = 1, componentWise = false, fn = Pick<RcpH<false>::H>(mod, sat);
      break;
    case Opcode::Rsq:
      if (d3d9) return st;
      nsrc = 1, componentWise = false, fn = Pick<RcpH<true>::H>(mod, sat);
      break;
    case Opcode::Nrm: nsrc = 1, fn = Pick<NrmH>(mod, sat); break;
    default: return st;
  }
  if (in.nsrc != nsrc) return st;
  if (in.dst.file == File::Const || in.dst.file == File::ConstInt || in.dst.file == File::ConstBool) return st;
  Vec& dst = M.regs_[size_t(M.base_[size_t(in.dst.file)] + in.dst.index)];
  for (int c = 0; c < 4; ++c)
    if (in.dst.mask & (1 << c)) st.o[c] = dst[size_t(c)].data();
  for (int k = 0; k < nsrc; ++k) {
    const XSrc& s = in.src[size_t(k)];
    if (s.relative) return st;
    switch (s.mod) {
      case isa::SrcMod::None: break;
      case isa::SrcMod::Neg: st.xorBits[k] = 0x80000000u; break;
      case isa::SrcMod::Abs: st.andBits[k] = 0x7fffffffu; break;
      case isa::SrcMod::AbsNeg: st.andBits[k] = 0x7fffffffu, st.xorBits[k] = 0x80000000u; break;
      default: return st;
    }
    const int slot = M.srcSlot_[size_t(pc) * 5 + size_t(k)];
    const Vec* r = nullptr;
    if (slot >= 0) r = &M.constF_[size_t(slot)];
    else if (s.file != File::Const && s.file != File::ConstInt && s.file != File::ConstBool)
      r = &M.regs_[size_t(M.base_[size_t(s.file)] + s.index)];
    if (!r) return st;
    for (int c = 0; c < 4; ++c) st.s[k][c] = (*r)[s.swz[size_t(c)]].data();
    if (in.op == Opcode::Rcp || in.op == Opcode::Rsq) {
      // a scalar instruction reads the replicated component, else .w (Exec)
      bool replicated = s.swz[0] == s.swz[1] && s.swz[1] == s.swz[2] && s.swz[2] == s.swz[3];
      st.s[k][0] = st.s[k][replicated ? 0 : 3];
    }
  }
  // The rows are written component by component: a later component must not read a row an earlier one wrote
  // (rows read and written by the same component are fine: each vector is loaded before it is stored).
  if (componentWise)
    for (int c = 0; c < 4; ++c) {
      if (!st.o[c]) continue;
      for (int later = c + 1; later < 4; ++later)
        if (st.o[later])
          for (int k = 0; k < nsrc; ++k)
            if (st.s[k][later] == st.o[c]) return st;
    }
  st.mask = in.dst.mask;
  st.round = round;
  st.fn = fn;
  return st;
}
