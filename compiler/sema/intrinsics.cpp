// Intrinsic functions, table-driven: name, parameter count, lowering. Each lowering builds IR from core
// operations (vkd3d-style): lerp -> lrp, normalize(float3) -> nrm (expanded later where the profile lacks it).
#include <fmt/format.h>

#include <cmath>

#include "compiler/sema/lowerer.h"

namespace hlslc::sema {

namespace {
struct IntrinsicInfo {
  const char* name;
  int params;
};
constexpr IntrinsicInfo kIntrinsics[] = {
    {"abs", 1},      {"all", 1},   {"any", 1},    {"clip", 1},    {"tex2Dlod", 2},
    {"ceil", 1},  {"clamp", 3},  {"cross", 2},   {"distance", 2}, {"dot", 2},
    {"exp", 1},      {"exp2", 1},  {"floor", 1},  {"frac", 1},    {"length", 1},   {"lerp", 3},
    {"log", 1},      {"log2", 1},  {"max", 2},    {"min", 2},     {"mul", 2},      {"normalize", 1},
    {"pow", 2},      {"rcp", 1},   {"reflect", 2}, {"rsqrt", 1},  {"saturate", 1}, {"sqrt", 1},
    {"step", 2},     {"tex2D", 2}, {"texCUBE", 2},
};
}  // namespace

bool Lowerer::IsIntrinsic(const std::string& name) const {
  if (IsTexIntrinsic(name)) return true;
  for (const auto& i : kIntrinsics)
    if (name == i.name) return true;
  return false;
}

// `half` follows through every intrinsic: when the arguments' common type is half (no float argument), the
// result is half and every instruction computing it is partial precision (_pp).
Val Lowerer::Intrinsic(const std::string& name, std::vector<Val>& args, const ast::Expr& call) {
  bool anyHalf = false, anyFloat = false;
  bool isTex = name.rfind("tex", 0) == 0;
  for (const Val& a : args) {
    if (!a.type.IsNumeric()) continue;
    bool literal = !a.comps.empty();  // a constant (lerp(h, g, 0.25)) takes the other arguments' precision
    for (const Comp& c : a.comps) literal = literal && func_.insts[c.id].op == ir::Op::Const;
    anyHalf = anyHalf || a.type.base == Base::Half;
    anyFloat = anyFloat || (!literal && (a.type.base == Base::Float || a.type.base == Base::Double));
  }
  Val r = IntrinsicImpl(name, args, call);
  if (r.IsError() || isTex || !anyHalf || anyFloat || !r.type.IsNumeric()) return r;
  if (r.type.base == Base::Float) r.type.base = Base::Half;
  if (r.type.base != Base::Half) return r;
  // mark the instructions of the result and those feeding it that this call created
  size_t first = callFirstInst_;
  std::vector<ir::ValueId> work;
  for (const Comp& c : r.comps) work.push_back(c.id);
  while (!work.empty()) {
    ir::ValueId v = work.back();
    work.pop_back();
    if (v < first) continue;
    ir::Inst& in = func_.insts[v];
    if (in.partial || in.op == ir::Op::Const || in.op == ir::Op::Input || in.op == ir::Op::Uniform || in.op == ir::Op::Tex) continue;
    in.partial = true;
    for (ir::ValueId a : in.args) work.push_back(a);
  }
  return r;
}

Val Lowerer::IntrinsicImpl(const std::string& name, std::vector<Val>& args, const ast::Expr& call) {
  callFirstInst_ = func_.insts.size();
  if (IsTexIntrinsic(name)) return TexIntrinsic(name, args, call);
  using ir::Op;
  const SourceLoc& loc = call.loc;
  int params = 0;
  for (const auto& i : kIntrinsics)
    if (name == i.name) params = i.params;
  if (int(args.size()) != params) {
    diags_.Error(loc, 3013, fmt::format("'{}': no matching {} parameter intrinsic function", name, args.size()));
    return Error();
  }
  bool isTex = name == "tex2D" || name == "texCUBE" || name == "tex2Dlod";
  for (size_t i = isTex ? 1 : 0; i < args.size(); ++i)
    if (!args[i].type.IsNumeric()) {
      diags_.Error(call.args[i]->loc, 3013,
                   fmt::format("'{}': no matching {} parameter intrinsic function ('{}' argument)", name, args.size(),
                               args[i].type.Name()));
      return Error();
    }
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
  if (name == "any" || name == "all") {
    if (args[0].comps.empty()) return Error();
    if (args[0].comps.size() == 1) {
      Val r = Bool(args[0], loc);
      r.type = Type::Scalar(Base::Bool);
      return r;
    }
    Val n = countTrue(args[0]);
    // any: sat(count); all: sat(count - (N - 1)), both exactly 0 or 1
    if (name == "all") n = Map2(Op::Add, n, ConstVal(1.f - float(args[0].comps.size()), loc), loc);
    Val r = Map(Op::Sat, n, loc);
    r.type = Type::Scalar(Base::Bool);
    return r;
  }
  if (name == "clip") {
    if (req_.stage != isa::ShaderType::Pixel) {
      diags_.Error(loc, 4532, "cannot map expression to vertex shader instruction set");
      return Error();
    }
    Val x = args[0];
    x.type = floatType(x.type);
    if (x.comps.empty()) return Error();
    // in a flattened branch only where the branch runs: x * cond is 0 (not < 0) elsewhere
    if (!conditions_.empty()) {
      Val c;
      c.type = Type::Scalar(Base::Float);
      c.comps = {{conditions_.back(), 0}};
      x = Map2(Op::Mul, x, c, loc);
    }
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
  if (name == "saturate") return Map(Op::Sat, args[0], loc);
  if (name == "abs") return Map(Op::Abs, args[0], loc);
  if (name == "frac") return Map(Op::Frc, args[0], loc);
  if (name == "floor") return Map2(Op::Add, args[0], Map(Op::Neg, Map(Op::Frc, args[0], loc), loc), loc);
  if (name == "ceil") return Map2(Op::Add, args[0], Map(Op::Frc, Map(Op::Neg, args[0], loc), loc), loc);
  if (name == "rcp") return PerScalar(Op::Rcp, args[0], loc);
  if (name == "rsqrt") return PerScalar(Op::Rsq, args[0], loc);
  if (name == "sqrt") return sqrtOf(args[0]);
  if (name == "exp2") return PerScalar(Op::Exp2, args[0], loc);
  if (name == "log2") return PerScalar(Op::Log2, args[0], loc);
  if (name == "exp") {
    Val s = Map2(Op::Mul, args[0], ConstVal(1.44269504f, loc), loc);
    return PerScalar(Op::Exp2, s, loc);
  }
  if (name == "log") return Map2(Op::Mul, PerScalar(Op::Log2, args[0], loc), ConstVal(0.693147182f, loc), loc);
  if (name == "min" || name == "max") {
    if (!unify(args)) return Error();
    return Map2(name == "min" ? Op::Min : Op::Max, args[0], args[1], loc);
  }
  if (name == "step") {
    if (!unify(args)) return Error();
    return Map2(Op::Sge, args[1], args[0], loc);
  }
  if (name == "clamp") {
    if (!unify(args)) return Error();
    return Map2(Op::Min, Map2(Op::Max, args[0], args[1], loc), args[2], loc);
  }
  if (name == "lerp") {
    if (!unify(args)) return Error();
    return Map3(Op::Lrp, args[2], args[1], args[0], loc);
  }
  if (name == "pow") {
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
  if (name == "dot") {
    if (!unify(args)) return Error();
    if (args[0].type.cls == Class::Matrix) {
      diags_.Error(loc, 3013, "'dot': no matching 2 parameter intrinsic function (matrix arguments)");
      return Error();
    }
    return dot(args[0], args[1]);
  }
  if (name == "length" || name == "distance") {
    Val v = args[0];
    if (name == "distance") {
      if (!unify(args)) return Error();
      v = Map2(Op::Add, args[0], Map(Op::Neg, args[1], loc), loc);
    }
    if (v.comps.size() == 1) return Map(Op::Abs, v, loc);
    return sqrtOf(dot(v, v));
  }
  if (name == "normalize") {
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
  if (name == "reflect") {
    if (!unify(args)) return Error();
    Val d = dot(args[0], args[1]);
    Val twoD = Map(Op::Neg, Map2(Op::Add, d, d, loc), loc);
    return Map3(Op::Mad, twoD, args[1], args[0], loc);
  }
  if (name == "cross") {
    Type t3 = Type::Vector(Base::Float, 3);
    if (args[0].comps.size() != 3 || args[1].comps.size() != 3) {
      diags_.Error(loc, 3013, "'cross': no matching 2 parameter intrinsic function (float3 arguments expected)");
      return Error();
    }
    Val a = Convert(args[0], t3, loc, true), b = Convert(args[1], t3, loc, true);
    return FromValue(b_.Binary(Op::Cross, Materialize(a, loc), Materialize(b, loc), 3, loc), t3);
  }
  if (isTex) {
    if (args[0].object < 0 || args[0].type.base != Base::Sampler) {
      diags_.Error(call.args[0]->loc, 3013, fmt::format("'{}': no matching 2 parameter intrinsic function (first argument must be a sampler)", name));
      return Error();
    }
    bool lod = name == "tex2Dlod";  // float4(u, v, -, level): texldl
    // vs_3_0 samples only with texldl (there is no texld in a vertex shader): tex2D/texCUBE there is fxc's
    // X4532, as below vs_3_0 (where code generation reports it)
    if (!lod && req_.stage == isa::ShaderType::Vertex && req_.shaderMajor >= 3) {
      diags_.Error(loc, 4532, "cannot map expression to vertex shader instruction set");
      return Error();
    }
    int n = name == "texCUBE" ? 3 : 2;
    Val coord = Convert(args[1], Type::Vector(Base::Float, lod ? 4 : n), call.args[1]->loc, false);
    if (coord.IsError()) return Error();
    ir::Inst t;
    t.op = Op::Tex;
    t.width = 4;
    t.args = {Materialize(coord, loc)};
    t.param = args[0].object;
    t.param2 = n + (lod ? ir::kTexLod : 0);
    t.loc = loc;
    return FromValue(b_.Add(t), Type::Vector(Base::Float, 4));
  }
  if (name == "mul") {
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
