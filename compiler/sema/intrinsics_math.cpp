// The math intrinsics beyond the core set (intrinsics.cpp): trigonometry, hyperbolic functions, rounding,
// classification, lighting helpers and matrix functions, as rows of data (intrinsics_table.h) with one lowering
// each. Every lowering builds IR from core operations with fxc's expansions where the ISA has no instruction:
//   sin/cos   range reduction frc(x / 2pi + 0.5) * 2pi - pi, then `sincos` (vs_2_0/ps_2_0 pass the two
//             D3DSINCOSCONST registers; SM3 takes one source); vs_1_1 has no sincos: the macro's own expansion
//             (sin and cos of x/2 as polynomials in x^2 with the D3DSINCOSCONST coefficients, then the double-angle
//             formulas). ps_1_x lacks frc: X4532.
//   asin/acos Abramowitz-Stegun 4.4.45 (|error| <= 6.7e-5): sqrt(1 - |x|) * (1.5707288 - 0.2121144|x| + ...).
//   atan/atan2 the odd polynomial t * p(t^2) on t = min(|x|,|y|) / max(|x|,|y|) (fxc's coefficients 0.0208351,
//             -0.085133, 0.180141, -0.3302995, 0.999866; |error| ~1e-5), then the octant fix-ups with cmp.
//   fmod      d = x / y; frc(|d|) with the sign of d (HLSL fmod has the sign of x), times y.
//   round     floor(x + 0.5) via frc: halves round up (toward +inf), as fxc's SM2/SM3 code does; the HLSL docs
//             describe round-half-to-even, which is SM4's round_ne (docs/architecture.md, "Intrinsics").
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <map>

#include "compiler/sema/intrinsics_table.h"
#include "compiler/sema/lowerer.h"

namespace hlslc::sema {

namespace {
using ir::Op;

constexpr float kPi = 3.14159274f, kHalfPi = 1.57079637f, kTwoPi = 6.28318548f;
constexpr float kInvTwoPi = 0.159154937f, kLog2e = 1.44269502f;

// Short names for building IR on values (each component-wise; a scalar operand broadcasts).
struct B {
  Lowerer& L;
  const SourceLoc& loc;
  Val K(float f) { return L.ConstVal(f, loc); }
  Val Neg(const Val& a) { return L.Map(Op::Neg, a, loc); }
  Val Abs(const Val& a) { return L.Map(Op::Abs, a, loc); }
  Val Frc(const Val& a) { return L.Map(Op::Frc, a, loc); }
  Val Sat(const Val& a) { return L.Map(Op::Sat, a, loc); }
  Val Add(const Val& a, const Val& b) { return L.Map2(Op::Add, a, b, loc); }
  Val Sub(const Val& a, const Val& b) { return Add(a, Neg(b)); }
  Val Mul(const Val& a, const Val& b) { return L.Map2(Op::Mul, a, b, loc); }
  Val Min(const Val& a, const Val& b) { return L.Map2(Op::Min, a, b, loc); }
  Val Max(const Val& a, const Val& b) { return L.Map2(Op::Max, a, b, loc); }
  Val Slt(const Val& a, const Val& b) { return L.Map2(Op::Slt, a, b, loc); }
  Val Mad(const Val& a, const Val& b, const Val& c) { return L.Map3(Op::Mad, a, b, c, loc); }
  Val Cmp(const Val& a, const Val& b, const Val& c) { return L.Map3(Op::Cmp, a, b, c, loc); }  // a >= 0 ? b : c
  Val Rcp(const Val& a) { return L.PerScalar(Op::Rcp, a, loc); }
  Val Rsq(const Val& a) { return L.PerScalar(Op::Rsq, a, loc); }
  Val Exp2(const Val& a) { return L.PerScalar(Op::Exp2, a, loc); }
  Val Log2(const Val& a) { return L.PerScalar(Op::Log2, a, loc); }
  Val Sqrt(const Val& a) { return Rcp(Rsq(a)); }
  Val Dot(const Val& a, const Val& b) {
    if (a.comps.size() == 1) return Mul(a, b);
    return L.FromValue(L.b_.Binary(Op::Dot, L.Materialize(a, loc), L.Materialize(b, loc), 1, loc), Type::Scalar(Base::Float));
  }
  Val Poly(const Val& x, std::initializer_list<float> c) {  // c0 x^n + ... (Horner, one mad a step)
    auto it = c.begin();
    Val r = K(*it++);
    bool first = true;
    for (; it != c.end(); ++it) {
      r = first ? Mad(x, r, K(*it)) : Mad(r, x, K(*it));
      first = false;
    }
    return r;
  }
};

Val Typed(Val v, const Type& t) {
  v.type = t;
  v.type.isConst = false;
  return v;
}

Type FloatOf(Type t) {
  if (t.base != Base::Half && t.base != Base::Double) t.base = Base::Float;
  t.isConst = false;
  return t;
}

// Brings the arguments to one float type (the larger, truncating with X3206 like an operator would).
bool Unify(Lowerer& L, std::vector<Val>& vs, const SourceLoc& loc) {
  Type t = vs[0].type;
  for (size_t i = 1; i < vs.size(); ++i) {
    bool ok;
    t = L.CommonType(t, vs[i].type, loc, ok);
    if (!ok) return false;
  }
  t = FloatOf(t);
  for (Val& v : vs) v = L.Convert(v, t, loc, true);
  return true;
}

Val AsFloat(Lowerer& L, const Val& v, const SourceLoc& loc) { return L.Convert(v, FloatOf(v.type), loc, true); }

// sin and cos of every component (see the file comment).
std::pair<Val, Val> SinCos(Lowerer& L, const Val& x0, const SourceLoc& loc) {
  B b{L, loc};
  Val x = AsFloat(L, x0, loc);
  // The range reduction runs on the components of each source value in their register order (so sin(a) and
  // cos(a.wzyx) share it and, after CSE, their sincos instructions).
  std::map<ir::ValueId, std::vector<uint8_t>> used;  // source value -> its components x reads, ascending
  for (const Comp& comp : x.comps) {
    auto& u = used[comp.id];
    if (std::find(u.begin(), u.end(), comp.c) == u.end()) u.insert(std::upper_bound(u.begin(), u.end(), comp.c), comp.c);
  }
  std::map<std::pair<ir::ValueId, uint8_t>, Comp> reduced;
  for (auto& [id, comps] : used) {
    Val src = Typed({}, Type::Vector(x.type.base, int(comps.size())));
    for (uint8_t k : comps) src.comps.push_back({id, k});
    Val r = b.Mad(b.Frc(b.Mad(src, b.K(kInvTwoPi), b.K(0.5f))), b.K(kTwoPi), b.K(-kPi));
    for (size_t k = 0; k < comps.size(); ++k) reduced[{id, comps[k]}] = r.comps[k];
  }
  Val t = Typed({}, x.type);
  for (const Comp& comp : x.comps) t.comps.push_back(reduced[{comp.id, comp.c}]);
  if (L.req_.shaderMajor >= 2) {
    Val s = Typed({}, x.type), c = Typed({}, x.type);
    ir::ValueId k1 = 0, k2 = 0;
    bool macro = L.req_.shaderMajor == 2;  // SM2's sincos takes the D3DSINCOSCONST1/2 registers
    if (macro) {
      k1 = L.b_.Const({-1.55009923e-06f, -2.17013894e-05f, 0.00260416674f, 0.000260416680f}, 4, loc);
      k2 = L.b_.Const({-0.0208333340f, -0.125f, 1.f, 0.5f}, 4, loc);
    }
    for (const Comp& comp : t.comps) {
      ir::Inst in;
      in.op = Op::Sincos;
      in.width = 2;
      in.args = {L.MaterializeComps({comp}, loc)};
      if (macro) {
        in.args.push_back(k1);
        in.args.push_back(k2);
      }
      in.loc = loc;
      ir::ValueId r = L.b_.Add(in);
      c.comps.push_back({r, 0});
      s.comps.push_back({r, 1});
    }
    return {s, c};
  }
  // vs_1_1: sin(t/2) = t * (1/2 - t^2/48 + t^4/3840 - t^6/645120), cos(t/2) = 1 - t^2/8 + t^4/384 - t^6/46080
  // (the D3DSINCOSCONST coefficients); sin t = 2 sin(t/2) cos(t/2), cos t = 1 - 2 sin^2(t/2).
  Val t2 = b.Mul(t, t);
  Val sh = b.Mul(t, b.Poly(t2, {-1.55009923e-06f, 0.000260416680f, -0.0208333340f, 0.5f}));
  Val ch = b.Poly(t2, {-2.17013894e-05f, 0.00260416674f, -0.125f, 1.f});
  Val sh2 = b.Add(sh, sh);
  Val s = b.Mul(sh2, ch);
  Val c = b.Mad(b.Neg(sh2), sh, b.K(1));
  return {Typed(s, x.type), Typed(c, x.type)};
}

// Writes an out argument of the call (sincos, frexp, modf): X3025 when it is not an l-value.
bool StoreOut(IntrinsicCall& c, size_t i, const Val& v) {
  auto lv = c.L.LExpr(*c.call.args[i]);
  if (!lv) {
    c.L.diags_.Error(c.call.args[i]->loc, 3025, "out parameters require l-value arguments");
    return false;
  }
  Val h = c.L.HalfResult(v);
  c.L.Store(*lv, c.L.Convert(h, lv->type, c.call.args[i]->loc, false), c.call.args[i]->loc);
  return true;
}

Val Void() {
  Val v;
  v.type = Type::Void();
  return v;
}

Val Sin(IntrinsicCall& c) { return SinCos(c.L, c.args[0], c.call.loc).first; }
Val Cos(IntrinsicCall& c) { return SinCos(c.L, c.args[0], c.call.loc).second; }
Val SinCosOut(IntrinsicCall& c) {
  auto [s, co] = SinCos(c.L, c.args[0], c.call.loc);
  if (!StoreOut(c, 1, s) || !StoreOut(c, 2, co)) return Val{};
  return Void();
}
Val Tan(IntrinsicCall& c) {
  B b{c.L, c.call.loc};
  auto [s, co] = SinCos(c.L, c.args[0], c.call.loc);
  return Typed(b.Mul(s, b.Rcp(co)), s.type);
}

// acos(|x|) by Abramowitz-Stegun 4.4.45.
Val AcosAbs(B& b, const Val& a) {
  Val p = b.Poly(a, {-0.0187293f, 0.0742610f, -0.2121144f, 1.5707288f});
  return b.Mul(p, b.Sqrt(b.Sub(b.K(1), a)));
}
Val Acos(IntrinsicCall& c) {
  B b{c.L, c.call.loc};
  Val x = AsFloat(c.L, c.args[0], b.loc);
  Val r = AcosAbs(b, b.Abs(x));
  return Typed(b.Cmp(x, r, b.Sub(b.K(kPi), r)), x.type);
}
Val Asin(IntrinsicCall& c) {
  B b{c.L, c.call.loc};
  Val x = AsFloat(c.L, c.args[0], b.loc);
  Val r = b.Sub(b.K(kHalfPi), AcosAbs(b, b.Abs(x)));
  return Typed(b.Cmp(x, r, b.Neg(r)), x.type);
}

// atan of t = lo / hi in [0, 1]
Val AtanRatio(B& b, const Val& lo, const Val& hi) {
  Val t = b.Mul(lo, b.Rcp(hi));
  Val p = b.Poly(b.Mul(t, t), {0.0208350997f, -0.0851330012f, 0.180141002f, -0.330299497f, 0.999866009f});
  return b.Mul(p, t);
}
Val Atan2(IntrinsicCall& c) {
  B b{c.L, c.call.loc};
  if (!Unify(c.L, c.args, b.loc)) return Val{};
  const Val &y = c.args[0], &x = c.args[1];
  Val ax = b.Abs(x), ay = b.Abs(y);
  Val r = AtanRatio(b, b.Min(ax, ay), b.Max(ax, ay));
  r = b.Cmp(b.Sub(ax, ay), r, b.Sub(b.K(kHalfPi), r));  // |y| > |x|: pi/2 - r
  r = b.Cmp(x, r, b.Sub(b.K(kPi), r));                  // x < 0: pi - r
  return Typed(b.Cmp(y, r, b.Neg(r)), x.type);          // y < 0: -r
}
Val Atan(IntrinsicCall& c) {
  B b{c.L, c.call.loc};
  Val x = AsFloat(c.L, c.args[0], b.loc);
  Val a = b.Abs(x), one = b.K(1);
  Val r = AtanRatio(b, b.Min(a, one), b.Max(a, one));
  r = b.Cmp(b.Sub(one, a), r, b.Sub(b.K(kHalfPi), r));  // |x| > 1: pi/2 - atan(1/|x|)
  return Typed(b.Cmp(x, r, b.Neg(r)), x.type);
}

Val Hyperbolic(IntrinsicCall& c) {
  B b{c.L, c.call.loc};
  Val x = AsFloat(c.L, c.args[0], b.loc);
  if (c.name == "tanh") {  // 1 - 2 / (e^2x + 1): exact limits -1 and 1 where e^2x overflows or underflows
    Val e2 = b.Exp2(b.Mul(x, b.K(2 * kLog2e)));
    return Typed(b.Mad(b.Rcp(b.Add(e2, b.K(1))), b.K(-2), b.K(1)), x.type);
  }
  Val e = b.Exp2(b.Mul(x, b.K(kLog2e))), ei = b.Exp2(b.Mul(x, b.K(-kLog2e)));
  Val r = c.name == "sinh" ? b.Sub(e, ei) : b.Add(e, ei);
  return Typed(b.Mul(r, b.K(0.5f)), x.type);
}

Val Scale(IntrinsicCall& c) {  // degrees, radians
  B b{c.L, c.call.loc};
  Val x = AsFloat(c.L, c.args[0], b.loc);
  if (c.name == "degrees" && c.L.req_.stage == isa::ShaderType::Pixel && c.L.req_.shaderMajor < 2) {
    // ps_1_x constants hold -1..1: 180/pi = 0.895246... * 64, through result modifiers (codegen folds the
    // shifts): mul_x4 r, x, c(0.8952); add_x4 r, r, r; add r, r, r
    Val t = b.Mul(b.Mul(x, b.K(0.895246565f)), b.K(4.f));
    t = b.Mul(b.Add(t, t), b.K(4.f));
    return Typed(b.Add(t, t), x.type);
  }
  return Typed(b.Mul(x, b.K(c.name == "degrees" ? 57.2957802f : 0.0174532924f)), x.type);
}

Val Fmod(IntrinsicCall& c) {
  B b{c.L, c.call.loc};
  if (!Unify(c.L, c.args, b.loc)) return Val{};
  const Val &x = c.args[0], &y = c.args[1];
  Val d = b.Mul(x, b.Rcp(y));
  Val f = b.Frc(b.Abs(d));
  return Typed(b.Mul(b.Cmp(d, f, b.Neg(f)), y), x.type);
}

// frexp(x, out e): x = m * 2^e with |m| in [0.5, 1); e = floor(log2 |x|) + 1, and m = e = 0 for x = 0.
Val Frexp(IntrinsicCall& c) {
  B b{c.L, c.call.loc};
  Val x = AsFloat(c.L, c.args[0], b.loc);
  Val a = b.Abs(x);
  Val l = b.Log2(a);
  Val e = b.Add(b.Sub(l, b.Frc(l)), b.K(1));
  e = Typed(b.Cmp(b.Neg(a), c.L.Splat(b.K(0), x.type), e), x.type);
  Val m = Typed(b.Mul(x, b.Exp2(b.Neg(e))), x.type);
  if (!StoreOut(c, 1, e)) return Val{};
  return m;
}

// modf(x, out i): i = trunc(x), the result x - i (both with the sign of x).
Val Modf(IntrinsicCall& c) {
  B b{c.L, c.call.loc};
  Val x = AsFloat(c.L, c.args[0], b.loc);
  Val i = c.L.Trunc(x, b.loc);
  if (!StoreOut(c, 1, i)) return Val{};
  return Typed(b.Sub(x, i), x.type);
}

Val Ldexp(IntrinsicCall& c) {
  B b{c.L, c.call.loc};
  if (!Unify(c.L, c.args, b.loc)) return Val{};
  return Typed(b.Mul(c.args[0], b.Exp2(c.args[1])), c.args[0].type);
}

Val Round(IntrinsicCall& c) {
  B b{c.L, c.call.loc};
  Val x = AsFloat(c.L, c.args[0], b.loc);
  Val t = b.Add(x, b.K(0.5f));
  return Typed(b.Sub(t, b.Frc(t)), x.type);
}

Val Truncate(IntrinsicCall& c) {
  Val x = AsFloat(c.L, c.args[0], c.call.loc);
  return Typed(c.L.Trunc(x, c.call.loc), x.type);
}

// sign(x): (0 < x) - (x < 0), an int of x's shape
Val Sign(IntrinsicCall& c) {
  B b{c.L, c.call.loc};
  Val x = AsFloat(c.L, c.args[0], b.loc);
  Val zero = c.L.Splat(b.K(0), x.type);
  Type t = x.type;
  t.base = Base::Int;
  return Typed(b.Sub(b.Slt(zero, x), b.Slt(x, zero)), t);
}

Val Smoothstep(IntrinsicCall& c) {
  B b{c.L, c.call.loc};
  if (!Unify(c.L, c.args, b.loc)) return Val{};
  const Val &lo = c.args[0], &hi = c.args[1], &x = c.args[2];
  Val t = b.Sat(b.Mul(b.Sub(x, lo), b.Rcp(b.Sub(hi, lo))));
  return Typed(b.Mul(b.Mul(t, t), b.Mad(t, b.K(-2), b.K(3))), x.type);
}

Val Log10(IntrinsicCall& c) {
  B b{c.L, c.call.loc};
  Val x = AsFloat(c.L, c.args[0], b.loc);
  return Typed(b.Mul(b.Log2(x), b.K(0.301029980f)), x.type);
}

Val MadFn(IntrinsicCall& c) {
  B b{c.L, c.call.loc};
  if (!Unify(c.L, c.args, b.loc)) return Val{};
  return Typed(b.Mad(c.args[0], c.args[1], c.args[2]), c.args[0].type);
}

// isfinite / isinf / isnan with cmp only (every comparison with NaN is false, so cmp picks its third operand):
// finite <=> FLT_MAX - |x| >= 0; NaN <=> neither x >= 0 nor -x >= 0.
Val Classify(IntrinsicCall& c) {
  B b{c.L, c.call.loc};
  Val x = AsFloat(c.L, c.args[0], b.loc);
  Type t = x.type;
  t.base = Base::Bool;
  Val one = b.K(1), zero = b.K(0);
  Val a = b.Abs(x);
  Val room = b.Sub(b.K(std::numeric_limits<float>::max()), a);
  if (c.name == "isfinite") return Typed(b.Cmp(room, c.L.Splat(one, x.type), zero), t);
  if (c.name == "isinf") return Typed(b.Cmp(room, c.L.Splat(zero, x.type), b.Cmp(a, one, zero)), t);
  Val ordered = b.Max(b.Cmp(x, c.L.Splat(one, x.type), zero), b.Cmp(b.Neg(x), one, zero));
  return Typed(b.Sub(one, ordered), t);
}

bool Scalars(IntrinsicCall& c) {
  for (Val& a : c.args)
    if (a.comps.size() != 1) {
      c.L.diags_.Error(c.call.loc, 3013, fmt::format("'{}': no matching {} parameter intrinsic function (scalar "
                                                    "arguments expected)", c.name, c.args.size()));
      return false;
    }
  return true;
}

// lit(n.l, n.h, m) = (1, max(n.l, 0), n.l < 0 || n.h < 0 ? 0 : n.h^m, 1)
Val Lit(IntrinsicCall& c) {
  B b{c.L, c.call.loc};
  if (!Scalars(c) || !Unify(c.L, c.args, b.loc)) return Val{};
  const Val &nl = c.args[0], &nh = c.args[1], &m = c.args[2];
  Val pw = c.L.FromValue(c.L.b_.Binary(Op::Pow, c.L.Materialize(nh, b.loc), c.L.Materialize(m, b.loc), 1, b.loc),
                         Type::Scalar(Base::Float));
  Val spec = b.Cmp(b.Min(nl, nh), pw, b.K(0));
  Val r;
  r.type = Type::Vector(nl.type.base, 4);
  Val one = b.K(1);
  r.comps = {one.comps[0], b.Max(nl, b.K(0)).comps[0], spec.comps[0], one.comps[0]};
  return r;
}

// dst(a, b) = (1, a.y * b.y, a.z, b.w)
Val Dst(IntrinsicCall& c) {
  B b{c.L, c.call.loc};
  Type t4 = Type::Vector(Base::Float, 4);
  Val x = c.L.Convert(c.args[0], t4, b.loc, false), y = c.L.Convert(c.args[1], t4, b.loc, false);
  if (x.IsError() || y.IsError()) return Val{};
  Val p = b.Mul(Typed({{}, {x.comps[1]}}, Type::Scalar(Base::Float)), Typed({{}, {y.comps[1]}}, Type::Scalar(Base::Float)));
  Val r;
  r.type = t4;
  r.comps = {b.K(1).comps[0], p.comps[0], x.comps[2], y.comps[3]};
  return r;
}

bool Vectors(IntrinsicCall& c, size_t n) {
  for (size_t i = 0; i < n; ++i)
    if (c.args[i].type.cls == Class::Matrix) {
      c.L.diags_.Error(c.call.loc, 3013, fmt::format("'{}': no matching {} parameter intrinsic function (matrix "
                                                    "arguments)", c.name, c.args.size()));
      return false;
    }
  return true;
}

// faceforward(n, i, ng) = dot(i, ng) < 0 ? n : -n
Val Faceforward(IntrinsicCall& c) {
  B b{c.L, c.call.loc};
  if (!Vectors(c, 3) || !Unify(c.L, c.args, b.loc)) return Val{};
  const Val& n = c.args[0];
  return Typed(b.Cmp(b.Dot(c.args[1], c.args[2]), b.Neg(n), n), n.type);
}

// refract(i, n, eta): k = 1 - eta^2 (1 - (n.i)^2); k < 0 ? 0 : eta i - (eta (n.i) + sqrt(k)) n
Val Refract(IntrinsicCall& c) {
  B b{c.L, c.call.loc};
  if (!Vectors(c, 2)) return Val{};
  std::vector<Val> v = {c.args[0], c.args[1]};
  if (!Unify(c.L, v, b.loc)) return Val{};
  Val eta = c.L.Convert(c.args[2], Type::Scalar(v[0].type.base), b.loc, false);
  if (eta.IsError()) return Val{};
  const Val &i = v[0], &n = v[1];
  Val d = b.Dot(n, i);
  Val k = b.Mad(b.Neg(b.Mul(eta, eta)), b.Mad(b.Neg(d), d, b.K(1)), b.K(1));
  Val r = b.Mad(b.Neg(b.Add(b.Mul(eta, d), b.Sqrt(k))), n, b.Mul(eta, i));
  return Typed(b.Cmp(k, r, c.L.Splat(b.K(0), i.type)), i.type);
}

// determinant by cofactor expansion along the first of `rows` over the columns `cols`.
Val Det(B& b, const Val& m, int n, const std::vector<int>& rows, const std::vector<int>& cols) {
  auto e = [&](int r, int c) { return Typed({{}, {m.comps[size_t(r * n + c)]}}, Type::Scalar(Base::Float)); };
  if (cols.size() == 1) return e(rows[0], cols[0]);
  if (cols.size() == 2)
    return b.Mad(e(rows[0], cols[0]), e(rows[1], cols[1]), b.Neg(b.Mul(e(rows[0], cols[1]), e(rows[1], cols[0]))));
  std::vector<int> sub(rows.begin() + 1, rows.end());
  Val acc;
  for (size_t k = 0; k < cols.size(); ++k) {
    std::vector<int> rest;
    for (size_t j = 0; j < cols.size(); ++j)
      if (j != k) rest.push_back(cols[j]);
    Val term = b.Mul(e(rows[0], cols[k]), Det(b, m, n, sub, rest));
    acc = k == 0 ? term : (k & 1) ? b.Sub(acc, term) : b.Add(acc, term);
  }
  return acc;
}
Val Determinant(IntrinsicCall& c) {
  B b{c.L, c.call.loc};
  Val m = AsFloat(c.L, c.args[0], b.loc);
  int n = m.type.cls == Class::Matrix ? m.type.rows : 1;
  if ((m.type.cls != Class::Matrix && m.type.cls != Class::Scalar) || (m.type.cls == Class::Matrix && m.type.cols != n)) {
    c.L.diags_.Error(c.call.loc, 3013, "'determinant': no matching 1 parameter intrinsic function (a square matrix "
                                       "expected)");
    return Val{};
  }
  std::vector<int> idx;
  for (int k = 0; k < n; ++k) idx.push_back(k);
  return Typed(Det(b, m, n, idx, idx), Type::Scalar(m.type.base));
}

Val Transpose(IntrinsicCall& c) {
  const Val& m = c.args[0];
  if (m.type.cls != Class::Matrix) return m;
  Val r;
  r.type = Type::Matrix(m.type.base, m.type.cols, m.type.rows);
  for (int i = 0; i < m.type.cols; ++i)
    for (int j = 0; j < m.type.rows; ++j) r.comps.push_back(m.comps[size_t(j * m.type.cols + i)]);
  return r;
}

// D3DCOLORtoUBYTE4(c) = c.zyxw * 255.001953 (fxc's one mul: the value is not truncated, the index use rounds)
Val ColorToUbyte4(IntrinsicCall& c) {
  B b{c.L, c.call.loc};
  Val x = c.L.Convert(c.args[0], Type::Vector(Base::Float, 4), b.loc, false);
  if (x.IsError()) return Val{};
  Val s = Typed({{}, {x.comps[2], x.comps[1], x.comps[0], x.comps[3]}}, x.type);
  return Typed(b.Mul(s, b.K(255.001953f)), Type::Vector(Base::Int, 4));
}

using A = IntrinsicArgs;
using P = IntrinsicProfile;
constexpr IntrinsicDef kMath[] = {
    {"sin", 1, 1, A::Numeric, P::NoPs1, Sin},
    {"cos", 1, 1, A::Numeric, P::NoPs1, Cos},
    {"sincos", 3, 3, A::NumericOut, P::NoPs1, SinCosOut, 1},
    {"tan", 1, 1, A::Numeric, P::NoPs1, Tan},
    {"asin", 1, 1, A::Numeric, P::NoPs1, Asin},
    {"acos", 1, 1, A::Numeric, P::NoPs1, Acos},
    {"atan", 1, 1, A::Numeric, P::NoPs1, Atan},
    {"atan2", 2, 2, A::Numeric, P::NoPs1, Atan2},
    {"sinh", 1, 1, A::Numeric, P::NoPs1, Hyperbolic},
    {"cosh", 1, 1, A::Numeric, P::NoPs1, Hyperbolic},
    {"tanh", 1, 1, A::Numeric, P::NoPs1, Hyperbolic},
    {"degrees", 1, 1, A::Numeric, P::Any, Scale},
    {"radians", 1, 1, A::Numeric, P::Any, Scale},
    {"fmod", 2, 2, A::Numeric, P::NoPs1, Fmod},
    {"frexp", 2, 2, A::NumericOut, P::NoPs1, Frexp, 1},
    {"modf", 2, 2, A::NumericOut, P::NoPs1, Modf, 1},
    {"ldexp", 2, 2, A::Numeric, P::NoPs1, Ldexp},
    {"round", 1, 1, A::Numeric, P::NoPs1, Round},
    {"trunc", 1, 1, A::Numeric, P::NoPs1, Truncate},
    {"sign", 1, 1, A::Numeric, P::Any, Sign},
    {"smoothstep", 3, 3, A::Numeric, P::NoPs1, Smoothstep},
    {"log10", 1, 1, A::Numeric, P::NoPs1, Log10},
    {"mad", 3, 3, A::Numeric, P::Any, MadFn},
    {"isfinite", 1, 1, A::Numeric, P::NoPs1, Classify},
    {"isinf", 1, 1, A::Numeric, P::NoPs1, Classify},
    {"isnan", 1, 1, A::Numeric, P::NoPs1, Classify},
    {"lit", 3, 3, A::Numeric, P::NoPs1, Lit},
    {"dst", 2, 2, A::Numeric, P::Any, Dst},
    {"faceforward", 3, 3, A::Numeric, P::Any, Faceforward},
    {"refract", 3, 3, A::Numeric, P::NoPs1, Refract},
    {"determinant", 1, 1, A::Numeric, P::Any, Determinant},
    {"transpose", 1, 1, A::Numeric, P::Any, Transpose},
    {"D3DCOLORtoUBYTE4", 1, 1, A::Numeric, P::Any, ColorToUbyte4},
};
}  // namespace

std::span<const IntrinsicDef> MathIntrinsics() { return kMath; }

}  // namespace hlslc::sema
