// The batch interpreter. Numeric policy (docs/vm.md): rcp(0) = rsq(0) = FLT_MAX (the documented pseudo-code),
// rcp(1) = rsq(1) = 1 exactly, log(0) = -FLT_MAX, log and rsq of |x|, pow(x, y) = |x|^y, nrm of a zero vector = 0,
// min/max with a NaN operand return src1, exp overflows to +inf, scalar instructions read the replicated
// component (w when the swizzle is not a replicate, as vs_1_1 hardware does).
#include <cfloat>
#include <cmath>
#include <limits>
#include <cstring>

#include "vm/exec/machine.h"

namespace hlslc::vm {

namespace {
constexpr int kFileSizes[] = {32, 16, 8, 0, 0, 0, 0, 3, 2, 12, 4, 1, 1, 1, 1, 2, 0};
constexpr uint32_t kAll = (1u << kLanes) - 1;

template <class T> T Rcp(T f) { return f == 0 ? T(FLT_MAX) : (f == 1 ? T(1) : 1 / f); }
template <class T> T Rsq(T f) {
  f = std::fabs(f);
  return f == 0 ? T(FLT_MAX) : (f == 1 ? T(1) : 1 / std::sqrt(f));
}
template <class T> T Log2(T f) {
  f = std::fabs(f);
  return f == 0 ? T(-FLT_MAX) : std::log2(f);
}
template <class T> T Min(T a, T b) { return a < b ? a : b; }
template <class T> T Max(T a, T b) { return a >= b ? a : b; }
// a * b, and under ZeroTimesInf::Zero (kZ) 0 times inf or NaN is +0 (docs/vm.md); every other product is IEEE's.
template <bool kZ, class T> T Mul(T a, T b) {
  if constexpr (kZ) {
    if ((a == 0 && !std::isfinite(b)) || (b == 0 && !std::isfinite(a))) return T(0);
  }
  return a * b;
}
// The fraction bits math mode d3d9 keeps (docs/vm.md): MSDocs rcp/rsq (abs error 2^-22 on their range),
// exp/log (21 bits), expp/logp (10 bits), pow (15 bits).
int GuaranteedBits(isa::Opcode op) {
  switch (op) {
    case isa::Opcode::Rcp: case isa::Opcode::Rsq: case isa::Opcode::Exp: case isa::Opcode::Log: return 21;
    case isa::Opcode::Expp: case isa::Opcode::Logp: return 10;
    case isa::Opcode::Pow: return 15;
    default: return 64;
  }
}
// rcp, rsq, exp(p), log(p) in double: the base math mode d3d9 truncates (so the bound holds whatever libm's
// float error).
double Transcendental(isa::Opcode op, double x) {
  switch (op) {
    case isa::Opcode::Rcp: return Rcp(x);
    case isa::Opcode::Rsq: return Rsq(x);
    case isa::Opcode::Exp: case isa::Opcode::Expp: return std::exp2(x);
    default: return Log2(x);
  }
}
template <class T> bool Compare(uint8_t c, T a, T b) {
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
}  // namespace

Machine::Machine(const Program& p, Numerics n) : p_(p) {
  // ps_1_x registers are fixed point: ps_1_1-1_3 hold -1..1 (PixelShader1xMaxValue minimum), ps_1_4 -8..8
  if (p.version.IsPixel() && p.version.major == 1) fixedRange_ = p.version.minor == 4 ? 8.f : 1.f;
  int total = 0;
  for (size_t f = 0; f < std::size(kFileSizes); ++f) {
    base_[f] = total;
    total += kFileSizes[f];
  }
  regs_.resize(size_t(total));
  SetNumerics(n);
}

void Machine::SetNumerics(Numerics n) {
  numerics_ = n;
  // The model applies to ps_2_0 and later; vertex shaders and ps_1_x (fixed point) run fp32, or double under ref.
  bool floatPixel = p_.version.IsPixel() && p_.version.major >= 2;
  effective_ = n.precision == Precision::Ref || floatPixel ? n.precision : Precision::Fp32;
  rounding_ = effective_ == Precision::Fp24   ? Rounding::Fp24
              : effective_ == Precision::Fp16 ? Rounding::Fp16
              : effective_ == Precision::Pp   ? Rounding::Pp
                                              : Rounding::None;
  doubleEngine_ = effective_ == Precision::Fp24 || effective_ == Precision::Ref;
  regsD_.assign(doubleEngine_ ? regs_.size() : 0, VecD{});
  Reset();
}

void Machine::Reset() {
  for (Vec& v : regs_)
    for (Lanes& l : v) l.fill(0);
  for (VecD& v : regsD_)
    for (auto& l : v) l.fill(0);
  killed = 0;
}

namespace {

// frc: x - floor(x), which rounds up to 1.0 for tiny negative x (-1e-9); the result stays below 1 as the
// instruction requires (docs/vm.md). NaN and infinities give NaN.
template <class T> T Fraction(T x) {
  T r = x - std::floor(x);
  return r >= 1 ? std::nextafter(T(1), T(0)) : r;
}

// nrm: v * 1/sqrt(x*x + y*y + z*z). Where the sum overflows or leaves the normal range, the vector is scaled by a
// power of two first (exact), so the length stays right across the whole float range; elsewhere the result is
// the plain formula's, bit for bit. The zero vector gives 0 (Wine test_nrm_instruction); NaN stays NaN.
template <class T> [[gnu::always_inline]] inline void Normalize(T x, T y, T z, T w, T& ox, T& oy, T& oz, T& ow) {
  T f = x * x + y * y + z * z;
  if (f == 0 || !(f >= std::numeric_limits<T>::min()) || std::isinf(f)) {
    T m = std::fmax(std::fabs(x), std::fmax(std::fabs(y), std::fabs(z)));
    if (m == 0 || std::isnan(f) || std::isinf(m)) {
      T s = f == 0 ? 0 : 1 / std::sqrt(f);
      ox = x * s, oy = y * s, oz = z * s, ow = w * s;
      return;
    }
    int e;
    std::frexp(m, &e);
    x = std::ldexp(x, -e), y = std::ldexp(y, -e), z = std::ldexp(z, -e);
    T s = 1 / std::sqrt(x * x + y * y + z * z);
    ox = x * s, oy = y * s, oz = z * s;
    ow = std::ldexp(w, -e) * s;
    return;
  }
  T s = 1 / std::sqrt(f);
  ox = x * s, oy = y * s, oz = z * s, ow = w * s;
}

// An address-register value (a0, aL) as a register offset: out-of-range values (huge, infinite, NaN) give an
// offset that is out of every register file, so the read returns 0 instead of converting out of int range.
template <class T> int AddressIndex(T v) { return v > -1e6f && v < 1e6f ? int(v) : (1 << 24); }

}  // namespace

Vec& Machine::Reg(File f, int index) { return regs_[size_t(base_[size_t(f)] + index)]; }
VecD& Machine::RegD(File f, int index) {
  if (regsD_.empty()) regsD_.assign(regs_.size(), VecD{});  // under the float engine: zeros, never read
  return regsD_[size_t(base_[size_t(f)] + index)];
}
template <> VecT<float>& Machine::R<float>(File f, int index) { return regs_[size_t(base_[size_t(f)] + index)]; }
template <> VecT<double>& Machine::R<double>(File f, int index) { return regsD_[size_t(base_[size_t(f)] + index)]; }

namespace {
// A value as the model stores it (fp24/fp16 models: every pixel shader value; pp: only _pp results and inputs).
template <class T> T RoundAs(T x, bool fp24) {
  if (fp24) return T(RoundFp24(double(x)));
  return T(RoundFp16(double(x)));
}
}  // namespace

template <class T> VecT<T> Machine::Fetch(const XSrc& s) {
  using V = VecT<T>;
  V raw;
  if (s.file == File::Const || s.file == File::ConstInt || s.file == File::ConstBool) {
    for (int lane = 0; lane < kLanes; ++lane) {
      int idx = s.index;
      if (s.relative) idx += AddressIndex(R<T>(s.relFile, 0)[s.relComp][size_t(lane)]);
      std::array<float, 4> v{0, 0, 0, 0};
      if (constants_) {
        if (s.file == File::Const && idx >= 0 && size_t(idx) < constants_->f.size()) v = constants_->f[size_t(idx)];
        if (s.file == File::ConstInt && idx >= 0 && size_t(idx) < constants_->i.size())
          for (int c = 0; c < 4; ++c) v[size_t(c)] = float(constants_->i[size_t(idx)][size_t(c)]);
        if (s.file == File::ConstBool && idx >= 0 && size_t(idx) < constants_->b.size()) v.fill(constants_->b[size_t(idx)] ? 1.f : 0.f);
      }
      for (int c = 0; c < 4; ++c) raw[size_t(c)][size_t(lane)] = fixedRange_ > 0 ? std::clamp(v[size_t(c)], -1.f, 1.f) : v[size_t(c)];
    }
    // fp24/fp16: constants are held in the model's format, rounded as they are read
    if (rounding_ == Rounding::Fp24 || rounding_ == Rounding::Fp16)
      for (auto& comp : raw)
        for (T& x : comp) x = RoundAs(x, rounding_ == Rounding::Fp24);
  } else if (s.relative) {
    int size = kFileSizes[size_t(s.file)];
    for (int lane = 0; lane < kLanes; ++lane) {
      int idx = s.index + AddressIndex(R<T>(s.relFile, 0)[s.relComp][size_t(lane)]);
      for (int c = 0; c < 4; ++c) raw[size_t(c)][size_t(lane)] = (idx >= 0 && idx < size) ? R<T>(s.file, idx)[size_t(c)][size_t(lane)] : T(0);
    }
  } else {
    raw = R<T>(s.file, s.index);
  }
  V v;
  for (int c = 0; c < 4; ++c) v[size_t(c)] = raw[s.swz[size_t(c)]];
  using isa::SrcMod;
  if (s.mod == SrcMod::None) return v;  // the common case: no per-element work
  for (int c = 0; c < 4; ++c)
    for (T& x : v[size_t(c)]) {
      switch (s.mod) {
        case SrcMod::None: break;
        case SrcMod::Neg: x = -x; break;
        case SrcMod::Bias: x = x - 0.5f; break;
        case SrcMod::BiasNeg: x = -(x - 0.5f); break;
        case SrcMod::Sign: x = 2 * x - 1; break;
        case SrcMod::SignNeg: x = -(2 * x - 1); break;
        case SrcMod::Comp: x = 1 - x; break;
        case SrcMod::X2: x = 2 * x; break;
        case SrcMod::X2Neg: x = -2 * x; break;
        case SrcMod::Abs: x = std::fabs(x); break;
        case SrcMod::AbsNeg: x = -std::fabs(x); break;
        case SrcMod::Not: x = x != 0 ? 0.f : 1.f; break;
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
  return v;
}

// The one place registers are written: shift, _sat, write mask, execution mask, then the precision model's
// rounding (fp24, fp16, _pp under pp; ps_1_x fixed point).
template <class T, bool kRound> void Machine::Write(const XDst& d, const VecT<T>& v, uint32_t mask) {
  VecT<T>& r = R<T>(d.file, d.index);
  if (mask == kAll && !d.shift && fixedRange_ == 0) {
    // the common case, all lanes live and no shift or fixed point: whole components, which the compiler
    // vectorises (the same results as the lane loop below)
    for (int c = 0; c < 4; ++c) {
      if (!(d.mask & (1 << c))) continue;
      auto& out = r[size_t(c)];
      const auto& in = v[size_t(c)];
      if (d.sat) {
        for (int lane = 0; lane < kLanes; ++lane) {
          T x = in[size_t(lane)];
          out[size_t(lane)] = x > 1 ? T(1) : (x > 0 ? x : T(0));  // NaN saturates to 0
        }
      } else {
        out = in;
      }
    }
  } else {
    WriteLanes(d, v, mask, r);
  }
  // the model's rounding, out of the fp32 path's way
  if constexpr (kRound)
    if (rounding_ != Rounding::None && (rounding_ != Rounding::Pp || d.pp)) RoundWritten(r, d.mask, mask);
}

template <class T> void Machine::WriteLanes(const XDst& d, const VecT<T>& v, uint32_t mask, VecT<T>& r) {
  T scale = d.shift >= 0 ? T(1 << d.shift) : T(1) / T(1 << -d.shift);
  for (int c = 0; c < 4; ++c) {
    if (!(d.mask & (1 << c))) continue;
    for (int lane = 0; lane < kLanes; ++lane) {
      if (!(mask & (1u << lane))) continue;
      T x = v[size_t(c)][size_t(lane)];
      if (d.shift) x *= scale;
      if (d.sat) x = x > 1 ? T(1) : (x > 0 ? x : T(0));  // NaN saturates to 0
      if (fixedRange_ > 0 && (d.file == File::Temp || d.file == File::Texture)) {
        // ps_1_x fixed point: -range..+range with 8 fractional bits (docs/vm.md)
        x = std::isnan(x) ? T(0) : std::clamp(x, T(-fixedRange_), T(fixedRange_));
        x = std::nearbyint(x * 256) / 256;
      }
      r[size_t(c)][size_t(lane)] = x;
    }
  }
}

template <class T> void Machine::RoundWritten(VecT<T>& r, uint8_t writeMask, uint32_t mask) {
  for (int c = 0; c < 4; ++c) {
    if (!(writeMask & (1 << c))) continue;
    for (int lane = 0; lane < kLanes; ++lane)
      if (mask & (1u << lane)) r[size_t(c)][size_t(lane)] = RoundAs(r[size_t(c)][size_t(lane)], rounding_ == Rounding::Fp24);
  }
}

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

ExecStatus Machine::Run() {
  const bool z = numerics_.zeroTimesInf == ZeroTimesInf::Zero;
  if (!doubleEngine_) {
    if (rounding_ != Rounding::None) RoundInputs<float>();
    if (rounding_ == Rounding::None) return z ? RunT<float, true, false>() : RunT<float, false, false>();
    return z ? RunT<float, true, true>() : RunT<float, false, true>();
  }
  // The double engine: widen (exact), run, narrow (fp24 values are floats; ref rounds to nearest float).
  for (size_t i = 0; i < regs_.size(); ++i)
    for (int c = 0; c < 4; ++c)
      for (int l = 0; l < kLanes; ++l) regsD_[i][size_t(c)][size_t(l)] = regs_[i][size_t(c)][size_t(l)];
  if (rounding_ != Rounding::None) RoundInputs<double>();
  ExecStatus st = z ? RunT<double, true, true>() : RunT<double, false, true>();
  for (size_t i = 0; i < regs_.size(); ++i)
    for (int c = 0; c < 4; ++c)
      for (int l = 0; l < kLanes; ++l) regs_[i][size_t(c)][size_t(l)] = RoundFp32(regsD_[i][size_t(c)][size_t(l)]);
  return st;
}

template <class T, bool kZ, bool kRound> ExecStatus Machine::RunT() {
  using V = VecT<T>;
  const bool d3d9 = numerics_.math == MathMode::D3D9;
  struct Frame {
    isa::Opcode kind;
    uint32_t saved;
    uint32_t cond;
    int start;
    int count;
    int step;
    double savedLoop;
    uint32_t broken;
  };
  std::vector<Frame> frames;
  std::vector<int> calls;
  uint32_t m = kAll;
  const auto& code = p_.code;
  auto brokenMask = [&]() {
    for (auto it = frames.rbegin(); it != frames.rend(); ++it)
      if (it->kind == isa::Opcode::Loop || it->kind == isa::Opcode::Rep) return it->broken;
    return 0u;
  };
  V d{};
  uint64_t steps = 0;  // the step limit is per Run: per invocation (vertex or pixel), not per draw
  for (int pc = 0; pc < int(code.size()); ++pc) {
    const XInst& in = code[size_t(pc)];
    ++stats.instructions;
    if (++steps > stepLimit) return ExecStatus::StepLimit;
    stats.laneInstructions += kLanes;
    using isa::Opcode;
    auto S = [&](int k) { return Fetch<T>(in.src[size_t(k)]); };
    auto each = [&](auto fn) {
      for (int c = 0; c < 4; ++c)
        for (int l = 0; l < kLanes; ++l) d[size_t(c)][size_t(l)] = fn(c, l);
    };
    const uint32_t wm = m;
    bool write = in.op != Opcode::Texkill;
    switch (in.op) {
      case Opcode::Nop: write = false; break;
      case Opcode::Mov:
        d = S(0);
        // vs_1_1 writes a0 with mov: "converted from floating point using rounding to nearest" (MSDocs mov - vs),
        // as mova does; ties go to even (docs/vm.md).
        if (in.dst.file == File::Addr) each([&](int c, int l) { return std::nearbyint(d[c][l]); });
        break;
      case Opcode::Add: { V a = S(0), b = S(1); each([&](int c, int l) { return a[c][l] + b[c][l]; }); break; }
      case Opcode::Sub: { V a = S(0), b = S(1); each([&](int c, int l) { return a[c][l] - b[c][l]; }); break; }
      case Opcode::Mul: { V a = S(0), b = S(1); each([&](int c, int l) { return Mul<kZ>(a[c][l], b[c][l]); }); break; }
      case Opcode::Mad: { V a = S(0), b = S(1), e = S(2); each([&](int c, int l) { return Mul<kZ>(a[c][l], b[c][l]) + e[c][l]; }); break; }
      case Opcode::Min: { V a = S(0), b = S(1); each([&](int c, int l) { return Min(a[c][l], b[c][l]); }); break; }
      case Opcode::Max: { V a = S(0), b = S(1); each([&](int c, int l) { return Max(a[c][l], b[c][l]); }); break; }
      case Opcode::Slt: { V a = S(0), b = S(1); each([&](int c, int l) { return a[c][l] < b[c][l] ? T(1) : T(0); }); break; }
      case Opcode::Sge: { V a = S(0), b = S(1); each([&](int c, int l) { return a[c][l] >= b[c][l] ? T(1) : T(0); }); break; }
      case Opcode::Cmp: { V a = S(0), b = S(1), e = S(2); each([&](int c, int l) { return a[c][l] >= 0 ? b[c][l] : e[c][l]; }); break; }
      case Opcode::Cnd: { V a = S(0), b = S(1), e = S(2); each([&](int c, int l) { return a[c][l] > T(0.5) ? b[c][l] : e[c][l]; }); break; }
      case Opcode::Lrp: { V a = S(0), b = S(1), e = S(2); each([&](int c, int l) { return Mul<kZ>(a[c][l], b[c][l] - e[c][l]) + e[c][l]; }); break; }
      case Opcode::Frc: {
        V a = S(0);
        each([&](int c, int l) { return Fraction(a[c][l]); });
        // The result stays below 1 in the format it is written in too: under fp24/fp16 (and pp for a _pp frc)
        // a fraction just below 1 would round up to 1.0, so it becomes the format's largest value below 1
        // (1 - 2^-17 in s16e7, 1 - 2^-11 in s10e5).
        if constexpr (kRound) {
          if (rounding_ != Rounding::Pp || in.dst.pp) {
            const T below1 = rounding_ == Rounding::Fp24 ? T(1) - T(0x1p-17) : T(1) - T(0x1p-11);
            each([&](int c, int l) { return d[c][l] > below1 ? below1 : d[c][l]; });
          }
        }
        break;
      }
      case Opcode::Abs: { V a = S(0); each([&](int c, int l) { return std::fabs(a[c][l]); }); break; }
      case Opcode::Sgn: { V a = S(0); each([&](int c, int l) { T x = a[c][l]; return x > 0 ? T(1) : (x < 0 ? T(-1) : T(0)); }); break; }
      case Opcode::Rcp: case Opcode::Rsq: case Opcode::Exp: case Opcode::Log: case Opcode::Expp: case Opcode::Logp: {
        const XSrc& s = in.src[0];
        bool replicate = s.swz[0] == s.swz[1] && s.swz[1] == s.swz[2] && s.swz[2] == s.swz[3];
        V a = S(0);
        int comp = replicate ? 0 : 3;
        bool vs1 = !p_.version.IsPixel() && p_.version.major == 1;
        for (int l = 0; l < kLanes; ++l) {
          T x = a[size_t(comp)][size_t(l)], r = 0;
          switch (in.op) {
            case Opcode::Rcp: r = Rcp(x); break;
            case Opcode::Rsq: r = Rsq(x); break;
            case Opcode::Exp: case Opcode::Expp: r = std::exp2(x); break;
            default: r = Log2(x); break;
          }
          // d3d9: the result (in double) cut to the documented bits; the specified results (0 -> +-FLT_MAX) stay
          if (d3d9 && x != 0) r = T(TruncateBits(Transcendental(in.op, double(x)), GuaranteedBits(in.op)));
          for (int c = 0; c < 4; ++c) d[size_t(c)][size_t(l)] = r;
          if (in.op == Opcode::Expp && vs1) {
            T fl = std::floor(x);
            d[0][size_t(l)] = std::exp2(fl);
            d[1][size_t(l)] = x - fl;
            d[2][size_t(l)] = d3d9 ? T(TruncateBits(std::exp2(double(x)), 10)) : std::exp2(x);
            d[3][size_t(l)] = 1;
          }
        }
        break;
      }
      case Opcode::Pow: {
        V a = S(0), b = S(1);
        for (int l = 0; l < kLanes; ++l) {
          T r = std::pow(std::fabs(a[0][size_t(l)]), b[0][size_t(l)]);
          if (d3d9) r = T(TruncateBits(std::pow(std::fabs(double(a[0][size_t(l)])), double(b[0][size_t(l)])), 15));
          for (int c = 0; c < 4; ++c) d[size_t(c)][size_t(l)] = r;
        }
        break;
      }
      case Opcode::Dp3: case Opcode::Dp4: {
        V a = S(0), b = S(1);
        int n = in.op == Opcode::Dp3 ? 3 : 4;
        for (int l = 0; l < kLanes; ++l) {
          T s = 0;
          for (int c = 0; c < n; ++c) s += Mul<kZ>(a[size_t(c)][size_t(l)], b[size_t(c)][size_t(l)]);
          for (int c = 0; c < 4; ++c) d[size_t(c)][size_t(l)] = s;
        }
        break;
      }
      case Opcode::Dp2add: {
        V a = S(0), b = S(1), e = S(2);
        for (int l = 0; l < kLanes; ++l) {
          T s = Mul<kZ>(a[0][size_t(l)], b[0][size_t(l)]) + Mul<kZ>(a[1][size_t(l)], b[1][size_t(l)]) + e[0][size_t(l)];
          for (int c = 0; c < 4; ++c) d[size_t(c)][size_t(l)] = s;
        }
        break;
      }
      case Opcode::M4x4: case Opcode::M4x3: case Opcode::M3x4: case Opcode::M3x3: case Opcode::M3x2: {
        int n = (in.op == Opcode::M4x4 || in.op == Opcode::M4x3) ? 4 : 3;
        int rows = (in.op == Opcode::M4x4 || in.op == Opcode::M3x4) ? 4 : (in.op == Opcode::M3x2 ? 2 : 3);
        V a = S(0);
        for (int r = 0; r < rows; ++r) {
          XSrc row = in.src[1];
          row.index = uint16_t(row.index + r);
          V b = Fetch<T>(row);
          for (int l = 0; l < kLanes; ++l) {
            T s = 0;
            for (int c = 0; c < n; ++c) s += Mul<kZ>(a[size_t(c)][size_t(l)], b[size_t(c)][size_t(l)]);
            d[size_t(r)][size_t(l)] = s;
          }
        }
        break;
      }
      case Opcode::Nrm: {
        V a = S(0);
        for (int l = 0; l < kLanes; ++l) {
          Normalize(a[0][size_t(l)], a[1][size_t(l)], a[2][size_t(l)], a[3][size_t(l)], d[0][size_t(l)], d[1][size_t(l)],
                    d[2][size_t(l)], d[3][size_t(l)]);
        }
        break;
      }
      case Opcode::Crs: {
        V a = S(0), b = S(1);
        for (int l = 0; l < kLanes; ++l) {
          size_t L = size_t(l);
          d[0][L] = a[1][L] * b[2][L] - a[2][L] * b[1][L];
          d[1][L] = a[2][L] * b[0][L] - a[0][L] * b[2][L];
          d[2][L] = a[0][L] * b[1][L] - a[1][L] * b[0][L];
          d[3][L] = 0;
        }
        break;
      }
      case Opcode::Lit: {
        V a = S(0);
        for (int l = 0; l < kLanes; ++l) {
          size_t L = size_t(l);
          T nl = a[0][L], nh = a[1][L], pw = std::fmax(T(-127.9961f), std::fmin(T(127.9961f), a[3][L]));
          d[0][L] = 1;
          d[1][L] = nl > 0 ? nl : 0;
          d[2][L] = (nl > 0 && nh > 0) ? std::pow(nh, pw) : 0;
          d[3][L] = 1;
        }
        break;
      }
      case Opcode::Dst: {
        V a = S(0), b = S(1);
        each([&](int c, int l) { return c == 0 ? T(1) : c == 1 ? Mul<kZ>(a[1][l], b[1][l]) : c == 2 ? a[2][l] : b[3][l]; });
        break;
      }
      case Opcode::Sincos: {
        V a = S(0);
        each([&](int c, int l) { return c == 0 ? std::cos(a[0][l]) : c == 1 ? std::sin(a[0][l]) : T(0); });
        break;
      }
      case Opcode::Mova: {
        V a = S(0);
        each([&](int c, int l) { return std::nearbyint(a[c][l]); });
        break;
      }
      case Opcode::Dsx: case Opcode::Dsy: {
        V a = S(0);
        bool x = in.op == Opcode::Dsx;
        each([&](int c, int l) {
          int q = l & ~3;
          return x ? a[c][q + 1] - a[c][q] : a[c][q + 2] - a[c][q];
        });
        break;
      }
      case Opcode::Texkill: {
        V& r = R<T>(in.dst.file, in.dst.index);
        int n = p_.version.major == 1 ? 3 : 4;
        for (int l = 0; l < kLanes; ++l) {
          if (!(m & (1u << l))) continue;
          for (int c = 0; c < n; ++c)
            if ((in.dst.mask & (1 << c)) && r[size_t(c)][size_t(l)] < 0) killed |= 1u << l;
        }
        break;
      }
      case Opcode::Texcoord: {
        if (in.nsrc == 0) {  // ps_1_1-1_3 texcoord t#: the interpolated coordinate, clamped to 0..1, w = 1
          const V& t = R<T>(in.dst.file, in.dst.index);
          each([&](int c, int l) { return c == 3 ? T(1) : std::clamp(t[c][l], T(0), T(1)); });
        } else {  // ps_1_4 texcrd r#, t#
          d = S(0);
        }
        break;
      }
      case Opcode::Tex: case Opcode::Texldl: case Opcode::Texldd: {
        if (p_.version.IsPixel() && p_.version.major == 1) {
          // tex t<n> (coordinate t<n>) / ps_1_4 texld r<n>, t#|r#: sample stage n
          V coord = in.nsrc == 0 ? R<T>(in.dst.file, in.dst.index) : S(0);
          Sample<T>(in, coord, in.dst.index, d, 0, nullptr, nullptr);
          break;
        }
        V coord = S(0);
        int sampler = in.src[1].index;
        int mode = in.op == Opcode::Texldl ? 3 : in.control;  // 0 plain, 1 projected, 2 biased, 3 explicit lod
        if (in.op == Opcode::Texldd) {
          V dx = S(2), dy = S(3);
          Sample<T>(in, coord, sampler, d, 4, &dx, &dy);
        } else {
          Sample<T>(in, coord, sampler, d, mode, nullptr, nullptr);
        }
        break;
      }
      case Opcode::Setp: {
        V a = S(0), b = S(1);
        each([&](int c, int l) { return Compare(in.control, a[c][l], b[c][l]) ? T(1) : T(0); });
        break;
      }
      // ---- flow control ----
      case Opcode::If: case Opcode::Ifc: {
        write = false;
        uint32_t cond = 0;
        if (in.op == Opcode::If) {
          V b = S(0);
          for (int l = 0; l < kLanes; ++l) cond |= (b[0][size_t(l)] != 0 ? 1u : 0u) << l;
        } else {
          V a = S(0), b = S(1);
          for (int l = 0; l < kLanes; ++l) cond |= (Compare(in.control, a[0][size_t(l)], b[0][size_t(l)]) ? 1u : 0u) << l;
        }
        frames.push_back({Opcode::If, m, cond, pc, 0, 0, 0, 0});
        m &= cond;
        if (!m) pc = in.target - 1;  // land on the else (which enables the other lanes) or the endif
        break;
      }
      case Opcode::Else: {
        write = false;
        if (frames.empty()) return ExecStatus::BadProgram;
        Frame& f = frames.back();
        m = f.saved & ~f.cond & ~brokenMask();
        if (!m) pc = in.target - 1;
        break;
      }
      case Opcode::Endif: {
        write = false;
        if (frames.empty()) return ExecStatus::BadProgram;
        uint32_t saved = frames.back().saved;
        frames.pop_back();
        m = saved & ~brokenMask();
        break;
      }
      case Opcode::Rep: case Opcode::Loop: {
        write = false;
        const auto* ic = constants_ && in.src[in.op == Opcode::Loop ? 1 : 0].index < constants_->i.size()
                             ? &constants_->i[in.src[in.op == Opcode::Loop ? 1 : 0].index]
                             : nullptr;
        int count = ic ? std::clamp((*ic)[0], 0, 255) : 0;
        Frame f{in.op, m, 0, pc, count, ic ? (*ic)[2] : 0, 0, 0};
        if (in.op == Opcode::Loop) {
          V& aL = R<T>(File::Loop, 0);
          f.savedLoop = double(aL[0][0]);
          for (auto& c : aL) c.fill(T(ic ? (*ic)[1] : 0));
        }
        frames.push_back(f);
        if (count == 0 || !m) {
          pc = in.target;
          m = frames.back().saved;
          frames.pop_back();
        }
        break;
      }
      case Opcode::Endrep: case Opcode::Endloop: {
        write = false;
        if (frames.empty()) return ExecStatus::BadProgram;
        Frame& f = frames.back();
        if (--f.count > 0 && (m & ~f.broken)) {
          if (f.kind == Opcode::Loop)
            for (auto& c : R<T>(File::Loop, 0))
              for (T& x : c) x += T(f.step);
          m = f.saved & ~f.broken;
          pc = f.start;
        } else {
          if (f.kind == Opcode::Loop)
            for (auto& c : R<T>(File::Loop, 0)) c.fill(T(f.savedLoop));
          m = f.saved;
          frames.pop_back();
          m &= ~brokenMask();
        }
        break;
      }
      case Opcode::Break: case Opcode::Breakc: case Opcode::Breakp: {
        write = false;
        uint32_t cond = 0;
        if (in.op == Opcode::Break) cond = kAll;
        else if (in.op == Opcode::Breakc) {
          V a = S(0), b = S(1);
          for (int l = 0; l < kLanes; ++l) cond |= (Compare(in.control, a[0][size_t(l)], b[0][size_t(l)]) ? 1u : 0u) << l;
        } else {
          V a = S(0);
          for (int l = 0; l < kLanes; ++l) cond |= (a[0][size_t(l)] != 0 ? 1u : 0u) << l;
        }
        for (auto it = frames.rbegin(); it != frames.rend(); ++it)
          if (it->kind == Opcode::Loop || it->kind == Opcode::Rep) {
            it->broken |= m & cond;
            break;
          }
        m &= ~cond;
        break;
      }
      case Opcode::Call: case Opcode::Callnz: {
        write = false;
        bool go = true;
        if (in.op == Opcode::Callnz) {
          V b = S(1);
          go = b[0][0] != 0;
        }
        if (go) {
          if (calls.size() >= 16) return ExecStatus::CallDepth;
          calls.push_back(pc);
          pc = in.target;
        }
        break;
      }
      case Opcode::Ret: {
        write = false;
        if (calls.empty()) return ExecStatus::Ok;  // ret ends the main program
        pc = calls.back();
        calls.pop_back();
        break;
      }
      case Opcode::Label: write = false; break;
      default: return ExecStatus::BadProgram;  // ps_1_x texture-address ops: not executed yet
    }
    if (!write || !m) continue;
    if (in.predicated) {
      V pv = Fetch<T>(in.pred);
      for (int c = 0; c < 4; ++c) {
        uint32_t pm = 0;
        for (int l = 0; l < kLanes; ++l) pm |= (pv[size_t(c)][size_t(l)] != 0 ? 1u : 0u) << l;
        XDst one = in.dst;
        one.mask = uint8_t(in.dst.mask & (1 << c));
        if (one.mask) Write<T, kRound>(one, d, wm & pm);
      }
    } else {
      Write<T, kRound>(in.dst, d, wm);
    }
  }
  return ExecStatus::Ok;
}

// fp32 has its own instantiations without the rounding step (the default path stays as fast as before).
template ExecStatus Machine::RunT<float, false, false>();
template ExecStatus Machine::RunT<float, true, false>();
template ExecStatus Machine::RunT<float, false, true>();
template ExecStatus Machine::RunT<float, true, true>();
template ExecStatus Machine::RunT<double, false, true>();
template ExecStatus Machine::RunT<double, true, true>();

}  // namespace hlslc::vm
