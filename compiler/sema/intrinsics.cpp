// Intrinsic functions as data (intrinsics_table.h): the core rows here, the rest of the math set in
// intrinsics_math.cpp, the sampling and derivative rows in intrinsics_tex.cpp. Intrinsic() looks a call up, checks the argument counts, the argument rule and the profile
// (X3013, X4532), runs the row's lowering and makes a half call's result _pp. Each lowering builds IR from core
// operations (vkd3d-style): lerp -> lrp, normalize(float3) -> nrm (expanded later where the profile lacks it).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string_view>

#include "compiler/sema/intrinsics_table.h"
#include "compiler/sema/lowerer.h"

namespace hlslc::sema {

namespace {
// The core rows lower through Lowerer::IntrinsicImpl (one function for the set that predates the table).
Val Core(IntrinsicCall& c) { return c.L.IntrinsicImpl(c.name, c.args, c.call); }
using A = IntrinsicArgs;
using P = IntrinsicProfile;
constexpr IntrinsicDef kCore[] = {
    {"abs", 1, 1, A::Numeric, P::Any, Core},       {"all", 1, 1, A::Numeric, P::Any, Core},
    {"any", 1, 1, A::Numeric, P::Any, Core},       {"clip", 1, 1, A::Numeric, P::Any, Core},
    {"ceil", 1, 1, A::Numeric, P::Any, Core},      {"clamp", 3, 3, A::Numeric, P::Any, Core},
    {"cross", 2, 2, A::Numeric, P::Any, Core},     {"distance", 2, 2, A::Numeric, P::Any, Core},
    {"dot", 2, 2, A::Numeric, P::Any, Core},       {"exp", 1, 1, A::Numeric, P::Any, Core},
    {"exp2", 1, 1, A::Numeric, P::Any, Core},      {"floor", 1, 1, A::Numeric, P::Any, Core},
    {"frac", 1, 1, A::Numeric, P::Any, Core},      {"length", 1, 1, A::Numeric, P::Any, Core},
    {"lerp", 3, 3, A::Numeric, P::Any, Core},      {"log", 1, 1, A::Numeric, P::Any, Core},
    {"log2", 1, 1, A::Numeric, P::Any, Core},      {"max", 2, 2, A::Numeric, P::Any, Core},
    {"min", 2, 2, A::Numeric, P::Any, Core},       {"mul", 2, 2, A::Numeric, P::Any, Core},
    {"normalize", 1, 1, A::Numeric, P::Any, Core}, {"pow", 2, 2, A::Numeric, P::Any, Core},
    {"rcp", 1, 1, A::Numeric, P::Any, Core},       {"reflect", 2, 2, A::Numeric, P::Any, Core},
    {"rsqrt", 1, 1, A::Numeric, P::Any, Core},     {"saturate", 1, 1, A::Numeric, P::Any, Core},
    {"sqrt", 1, 1, A::Numeric, P::Any, Core},      {"step", 2, 2, A::Numeric, P::Any, Core},
};
}  // namespace

std::span<const IntrinsicDef> CoreIntrinsics() { return kCore; }

const IntrinsicDef* FindIntrinsic(std::string_view name) {
  for (auto table : {CoreIntrinsics(), MathIntrinsics(), TexIntrinsics()})
    for (const IntrinsicDef& d : table)
      if (!name.empty() && name[0] == d.name[0] && name == d.name) return &d;  // no strlen per row
  return nullptr;
}

bool Lowerer::IsIntrinsic(const std::string& name) const { return FindIntrinsic(name) != nullptr; }

// `half` follows through every intrinsic: when the arguments' common type is half (no float argument), the
// result is half and every instruction computing it is partial precision (_pp).
Val Lowerer::Intrinsic(const std::string& name, std::vector<Val>& args, const ast::Expr& call) {
  const IntrinsicDef* def = FindIntrinsic(name);
  const SourceLoc& loc = call.loc;
  if (!def) {
    diags_.Error(loc, 3004, fmt::format("undeclared identifier '{}'", name));
    return Error();
  }
  if (args.size() < size_t(def->minArgs) || args.size() > size_t(def->maxArgs)) {
    diags_.Error(loc, 3013, fmt::format("'{}': no matching {} parameter intrinsic function", name, args.size()));
    return Error();
  }
  for (size_t i = def->args == IntrinsicArgs::SamplerFirst ? 1 : 0; i < args.size(); ++i)
    if (!args[i].type.IsNumeric()) {
      diags_.Error(call.args[i]->loc, 3013,
                   fmt::format("'{}': no matching {} parameter intrinsic function ('{}' argument)", name, args.size(),
                               args[i].type.Name()));
      return Error();
    }
  if (def->profile == IntrinsicProfile::NoPs1 && req_.stage == isa::ShaderType::Pixel && req_.shaderMajor < 2) {
    diags_.Error(loc, 4532, fmt::format("cannot map expression to pixel shader instruction set: {} needs ps_2_0 "
                                        "or later", name));
    return Error();
  }
  bool anyHalf = false, anyFloat = false;
  size_t inputs = def->args == IntrinsicArgs::NumericOut ? def->inArgs : args.size();
  for (size_t i = 0; i < inputs; ++i) {
    const Val& a = args[i];
    if (!a.type.IsNumeric()) continue;
    bool literal = !a.comps.empty();  // a constant (lerp(h, g, 0.25)) takes the other arguments' precision
    for (const Comp& c : a.comps) literal = literal && func_.insts[c.id].op == ir::Op::Const;
    anyHalf = anyHalf || a.type.base == Base::Half;
    anyFloat = anyFloat || (!literal && (a.type.base == Base::Float || a.type.base == Base::Double));
  }
  intrinsicHalf_ = def->args != IntrinsicArgs::SamplerFirst && anyHalf && !anyFloat;
  callFirstInst_ = func_.insts.size();
  IntrinsicCall c{*this, name, args, call};
  return HalfResult(def->lower(c));
}

// A result of a half call (intrinsicHalf_) is half, and so is every instruction the call created for it.
Val Lowerer::HalfResult(Val r) {
  if (r.IsError() || !intrinsicHalf_ || !r.type.IsNumeric()) return r;
  if (r.type.base == Base::Float) r.type.base = Base::Half;
  if (r.type.base != Base::Half) return r;
  // mark the instructions of the result and those feeding it that this call created
  // (through instructions already partial: a half-typed step is marked when it is built, the scalar ops under it
  // are not)
  size_t first = callFirstInst_;
  std::vector<ir::ValueId> work;
  std::vector<bool> seen(func_.insts.size() - std::min(first, func_.insts.size()), false);
  for (const Comp& c : r.comps) work.push_back(c.id);
  while (!work.empty()) {
    ir::ValueId v = work.back();
    work.pop_back();
    if (v < first || seen[v - first]) continue;
    seen[v - first] = true;
    ir::Inst& in = func_.insts[v];
    if (in.op == ir::Op::Const || in.op == ir::Op::Input || in.op == ir::Op::Uniform || in.op == ir::Op::Tex) continue;
    in.partial = true;
    for (ir::ValueId a : in.args) work.push_back(a);
  }
  return r;
}

Val Lowerer::IntrinsicImpl(const std::string& name, std::vector<Val>& args, const ast::Expr& call) {
  // Compared as a string_view: the size first, no strlen per test (std::string == "..." compares in full).
  const std::string_view fn = name;
  using ir::Op;
  const SourceLoc& loc = call.loc;
  auto floatType = [](Type t) {
    if (t.base != Base::Half && t.base != Base::Double) t.base = Base::Float;
    t.isConst = false;
    return t;
  };
  // Bring all arguments to one type (the larger, truncating with X3206 like an operator would).
  auto unify = [&](std::vector<Val>& vs) -> bool {
    Type t = vs[0].type;
    for (size_t i = 1; i < vs.size(); ++i) {
      bool ok;
      t = CommonType(t, vs[i].type, loc, ok);
      if (!ok) return false;
    }
    t = floatType(t);
    for (Val& v : vs) v = Convert(v, t, loc, true);
    return true;
  };
  auto dot = [&](const Val& a, const Val& b) -> Val {
    if (a.comps.size() == 1) return Map2(Op::Mul, a, b, loc);
    Val r = FromValue(b_.Binary(Op::Dot, Materialize(a, loc), Materialize(b, loc), 1, loc), Type::Scalar(Base::Float));
    return r;
  };
  auto sqrtOf = [&](const Val& s) { return PerScalar(Op::Rcp, PerScalar(Op::Rsq, s, loc), loc); };

  // The number of non-zero components of v (bools are 0/1: dot products with 1 over groups of four).
  auto countTrue = [&](const Val& v) {
    Val b = Bool(v, loc);
    Val sum;
    for (size_t k = 0; k < b.comps.size(); k += 4) {
      std::vector<Comp> part(b.comps.begin() + long(k), b.comps.begin() + long(std::min(k + 4, b.comps.size())));
      Val g;
      g.type = Type::Scalar(Base::Float);
      if (part.size() == 1) {
        g.comps = part;
      } else {
        ir::ValueId ones = b_.Const({1, 1, 1, 1}, int(part.size()), loc);
        g.comps = {{b_.Binary(Op::Dot, MaterializeComps(part, loc), ones, 1, loc), 0}};
      }
      sum = k == 0 ? g : Map2(Op::Add, sum, g, loc);
    }
    sum.type = Type::Scalar(Base::Float);
    return sum;
  };
  if (fn == "any" || fn == "all") {
    if (args[0].comps.empty()) return Error();
    if (args[0].comps.size() == 1) {
      Val r = Bool(args[0], loc);
      r.type = Type::Scalar(Base::Bool);
      return r;
    }
    Val n = countTrue(args[0]);
    // any: sat(count); all: sat(count - (N - 1)), both exactly 0 or 1
    if (fn == "all") n = Map2(Op::Add, n, ConstVal(1.f - float(args[0].comps.size()), loc), loc);
    Val r = Map(Op::Sat, n, loc);
    r.type = Type::Scalar(Base::Bool);
    return r;
  }
  if (fn == "clip") {
    if (req_.stage != isa::ShaderType::Pixel) {
      diags_.Error(loc, 4532, "cannot map expression to vertex shader instruction set");
      return Error();
    }
    // ps_1_1-1_3 texkill tests a texture register (t#) only, and the kill is emitted on a temporary: X4532 there
    // (fxc's texkill of a texture coordinate read as it is, `clip(t)` -> `texkill t0`, is not reproduced)
    if (req_.shaderMajor < 2 && req_.profile < "ps_1_4") {
      diags_.Error(loc, 4532, fmt::format("cannot map expression to pixel shader instruction set: clip needs "
                                          "ps_1_4 or later here ({} texkill tests only a t# register)",
                                          req_.profile));
      return Error();
    }
    Val x = args[0];
    x.type = floatType(x.type);
    if (x.comps.empty()) return Error();
    // in an If [Flatten], opt::Flatten multiplies x by the branch's condition (0, not < 0, where it does not run)
    // texkill tests the four components of a register: a shorter value repeats its last component
    for (size_t k = 0; k < x.comps.size(); k += 4) {
      std::vector<Comp> part(x.comps.begin() + long(k), x.comps.begin() + long(std::min(k + 4, x.comps.size())));
      while (part.size() < 4) part.push_back(part.back());
      ir::Inst kill;
      kill.op = Op::Kill;
      kill.width = 4;
      kill.args = {MaterializeComps(part, loc)};
      kill.loc = loc;
      func_.insts.push_back(kill);
    }
    Val v;
    v.type = Type::Void();
    return v;
  }
  if (fn == "saturate") return Map(Op::Sat, args[0], loc);
  if (fn == "abs") return Map(Op::Abs, args[0], loc);
  if (fn == "frac") return Map(Op::Frc, args[0], loc);
  if (fn == "floor") return Map2(Op::Add, args[0], Map(Op::Neg, Map(Op::Frc, args[0], loc), loc), loc);
  if (fn == "ceil") return Map2(Op::Add, args[0], Map(Op::Frc, Map(Op::Neg, args[0], loc), loc), loc);
  if (fn == "rcp") return PerScalar(Op::Rcp, args[0], loc);
  if (fn == "rsqrt") return PerScalar(Op::Rsq, args[0], loc);
  if (fn == "sqrt") return sqrtOf(args[0]);
  if (fn == "exp2") return PerScalar(Op::Exp2, args[0], loc);
  if (fn == "log2") return PerScalar(Op::Log2, args[0], loc);
  if (fn == "exp") {
    Val s = Map2(Op::Mul, args[0], ConstVal(1.44269504f, loc), loc);
    return PerScalar(Op::Exp2, s, loc);
  }
  if (fn == "log") return Map2(Op::Mul, PerScalar(Op::Log2, args[0], loc), ConstVal(0.693147182f, loc), loc);
  if (fn == "min" || fn == "max") {
    if (!unify(args)) return Error();
    return Map2(fn == "min" ? Op::Min : Op::Max, args[0], args[1], loc);
  }
  if (fn == "step") {
    if (!unify(args)) return Error();
    return Map2(Op::Sge, args[1], args[0], loc);
  }
  if (fn == "clamp") {
    if (!unify(args)) return Error();
    return Map2(Op::Min, Map2(Op::Max, args[0], args[1], loc), args[2], loc);
  }
  if (fn == "lerp") {
    if (!unify(args)) return Error();
    return Map3(Op::Lrp, args[2], args[1], args[0], loc);
  }
  if (fn == "pow") {
    if (!unify(args)) return Error();
    Val r;
    r.type = args[0].type;
    for (size_t k = 0; k < args[0].comps.size(); ++k) {
      ir::ValueId x = MaterializeComps({args[0].comps[k]}, loc);
      ir::ValueId y = MaterializeComps({args[1].comps[k]}, loc);
      r.comps.push_back({b_.Binary(Op::Pow, x, y, 1, loc), 0});
    }
    return r;
  }
  if (fn == "dot") {
    if (!unify(args)) return Error();
    if (args[0].type.cls == Class::Matrix) {
      diags_.Error(loc, 3013, "'dot': no matching 2 parameter intrinsic function (matrix arguments)");
      return Error();
    }
    return dot(args[0], args[1]);
  }
  if (fn == "length" || fn == "distance") {
    Val v = args[0];
    if (fn == "distance") {
      if (!unify(args)) return Error();
      v = Map2(Op::Add, args[0], Map(Op::Neg, args[1], loc), loc);
    }
    if (v.comps.size() == 1) return Map(Op::Abs, v, loc);
    return sqrtOf(dot(v, v));
  }
  if (fn == "normalize") {
    Val v = args[0];
    v.type = floatType(v.type);
    if (v.type.cls == Class::Matrix) {
      diags_.Error(loc, 3013, "'normalize': no matching 1 parameter intrinsic function");
      return Error();
    }
    if (v.comps.size() == 3) {
      Val r = FromValue(b_.Unary(Op::Nrm, Materialize(v, loc), 3, loc), v.type);
      return r;
    }
    Val inv = PerScalar(Op::Rsq, dot(v, v), loc);
    return Map2(Op::Mul, v, inv, loc);
  }
  if (fn == "reflect") {
    if (!unify(args)) return Error();
    Val d = dot(args[0], args[1]);
    Val twoD = Map(Op::Neg, Map2(Op::Add, d, d, loc), loc);
    return Map3(Op::Mad, twoD, args[1], args[0], loc);
  }
  if (fn == "cross") {
    Type t3 = Type::Vector(Base::Float, 3);
    if (args[0].comps.size() != 3 || args[1].comps.size() != 3) {
      diags_.Error(loc, 3013, "'cross': no matching 2 parameter intrinsic function (float3 arguments expected)");
      return Error();
    }
    Val a = Convert(args[0], t3, loc, true), b = Convert(args[1], t3, loc, true);
    return FromValue(b_.Binary(Op::Cross, Materialize(a, loc), Materialize(b, loc), 3, loc), t3);
  }
  if (fn == "mul") {
    Val a = args[0], b = args[1];
    const Type& ta = a.type;
    const Type& tb = b.type;
    auto elem = [](const Val& m, int r, int c) { return m.comps[size_t(r * m.type.cols + c)]; };
    auto singleSource = [&](const std::vector<Comp>& cs) {
      for (const Comp& c : cs)
        if (c.id != cs[0].id) return false;
      return true;
    };
    if (ta.cls == Class::Scalar || tb.cls == Class::Scalar) return Binary("*", a, b, loc);
    if (ta.cls == Class::Vector && tb.cls == Class::Vector) {
      if (!unify(args)) return Error();
      return dot(args[0], args[1]);
    }
    // Row vector x matrix, matrix x column vector and matrix x matrix; the inner dimension is the smaller of
    // the two (mul(float3, float4x4) uses the first three rows), as vkd3d and fxc do.
    int ar = ta.cls == Class::Vector ? 1 : ta.rows, ac = ta.cls == Class::Vector ? ta.cols : ta.cols;
    int br = tb.cls == Class::Vector ? tb.cols : tb.rows, bc = tb.cls == Class::Vector ? 1 : tb.cols;
    int inner = std::min(ac, br);
    auto aElem = [&](int r, int c) { return ta.cls == Class::Vector ? a.comps[size_t(c)] : elem(a, r, c); };
    auto bElem = [&](int r, int c) { return tb.cls == Class::Vector ? b.comps[size_t(r)] : elem(b, r, c); };
    std::vector<Comp> result;
    for (int i = 0; i < ar; ++i) {
      std::vector<Comp> row;
      for (int k = 0; k < inner; ++k) row.push_back(aElem(i, k));
      // Prefer dot products when each column of b lives in one register (column-major uniforms); otherwise
      // accumulate scaled rows of b (row-major uniforms): mul + mad chain.
      bool colsContiguous = true;
      for (int j = 0; j < bc; ++j) {
        std::vector<Comp> col;
        for (int k = 0; k < inner; ++k) col.push_back(bElem(k, j));
        colsContiguous = colsContiguous && singleSource(col);
      }
      bool rowsContiguous = true;
      for (int k = 0; k < inner; ++k) {
        std::vector<Comp> brow;
        for (int j = 0; j < bc; ++j) brow.push_back(bElem(k, j));
        rowsContiguous = rowsContiguous && singleSource(brow);
      }
      if (colsContiguous || !rowsContiguous || inner == 1 || bc == 1) {
        ir::ValueId rv = inner > 1 ? MaterializeComps(row, loc) : 0;
        for (int j = 0; j < bc; ++j) {
          std::vector<Comp> col;
          for (int k = 0; k < inner; ++k) col.push_back(bElem(k, j));
          if (inner == 1) {
            ir::ValueId m = b_.Binary(Op::Mul, MaterializeComps(row, loc), MaterializeComps(col, loc), 1, loc);
            result.push_back({m, 0});
          } else {
            result.push_back({b_.Binary(Op::Dot, rv, MaterializeComps(col, loc), 1, loc), 0});
          }
        }
      } else {
        ir::ValueId acc = 0;
        for (int k = 0; k < inner; ++k) {
          std::vector<Comp> brow;
          for (int j = 0; j < bc; ++j) brow.push_back(bElem(k, j));
          ir::ValueId s = MaterializeComps({row[size_t(k)]}, loc);
          ir::ValueId br2 = MaterializeComps(brow, loc);
          acc = k == 0 ? b_.Binary(Op::Mul, s, br2, bc, loc) : b_.Ternary(Op::Mad, s, br2, acc, bc, loc);
        }
        for (int j = 0; j < bc; ++j) result.push_back({acc, uint8_t(j)});
      }
    }
    Val r;
    r.comps = result;
    if (ta.cls == Class::Vector) r.type = Type::Vector(Base::Float, bc);
    else if (tb.cls == Class::Vector) r.type = Type::Vector(Base::Float, ar);
    else r.type = Type::Matrix(Base::Float, ar, bc);
    return r;
  }
  diags_.Error(loc, 3004, fmt::format("undeclared identifier '{}'", name));
  return Error();
}

}  // namespace hlslc::sema
