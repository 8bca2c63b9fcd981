// Lowering, part 2: expressions, l-values and the value helpers.
#include <map>
#include <functional>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <string_view>

#include "compiler/sema/lowerer.h"

namespace hlslc::sema {

using ast::ExprKind;

// ---- value helpers ----

ir::ValueId Lowerer::MaterializeComps(const std::vector<Comp>& comps, const SourceLoc& loc) {
  return b_.Gather(comps, loc);
}

ir::ValueId Lowerer::Materialize(const Val& v, const SourceLoc& loc) { return MaterializeComps(v.comps, loc); }

Val Lowerer::FromValue(ir::ValueId id, const Type& t) {
  Val v;
  v.type = t;
  v.type.isConst = false;
  // A half result may be computed at partial precision (_pp in ps_2_0+); constants and shader inputs are not.
  ir::Inst& in = func_.insts[id];
  if (t.base == Base::Half && in.op != ir::Op::Const && in.op != ir::Op::Input && in.op != ir::Op::Uniform)
    in.partial = true;
  int w = func_.insts[id].width;
  for (int k = 0; k < t.Components(); ++k) v.comps.push_back({id, uint8_t(w == 1 ? 0 : k)});
  return v;
}

Val Lowerer::Splat(const Val& scalar, const Type& t) {
  Val v;
  v.type = t;
  v.type.isConst = false;
  for (int k = 0; k < t.Components(); ++k) v.comps.push_back(scalar.comps.empty() ? Comp{0, 0} : scalar.comps[0]);
  return v;
}

Val Lowerer::ConstVal(float f, const SourceLoc& loc, Base b) {
  return FromValue(b_.Const({f, 0, 0, 0}, 1, loc), Type::Scalar(b));
}

Val Lowerer::ConstVec(const std::vector<float>& v, const SourceLoc& loc) {
  std::array<float, 4> a{};
  for (size_t k = 0; k < v.size() && k < 4; ++k) a[k] = v[k];
  return FromValue(b_.Const(a, int(v.size()), loc), Type::Vector(Base::Float, int(v.size())));
}

std::optional<float> Lowerer::ConstScalar(const Val& v, bool counterOk, bool loadOk) {
  if (v.comps.size() != 1) return std::nullopt;
  const ir::Inst& in = func_.insts[v.comps[0].id];
  if (in.op != ir::Op::Const) {
    if (!unrollStack_.empty()) UnrollDecision(v.comps[0].id, counterOk, loadOk);
    return std::nullopt;
  }
  return in.f[v.comps[0].c];
}

// An IR value holds at most 4 components: wider values (matrices) are mapped 4 components at a time. `one` maps
// operands of at most 4 components; an operand of one component broadcasts.
template <class F>
Val Lowerer::Chunked(std::initializer_list<const Val*> ops, const Type& t, F&& one) {
  size_t w = 0;
  for (const Val* v : ops) w = std::max(w, v->comps.size());
  Val r;
  r.type = t;
  r.type.isConst = false;
  for (size_t k = 0; k < w; k += 4) {
    size_t n = std::min<size_t>(4, w - k);
    std::vector<Val> parts;
    for (const Val* v : ops) {
      Val p;
      if (v->comps.size() == 1) {
        p = *v;
      } else {
        p.type = Type::Vector(t.base, int(n));
        for (size_t i = 0; i < n; ++i) p.comps.push_back(v->comps[(k + i) % v->comps.size()]);
      }
      parts.push_back(std::move(p));
    }
    Val pr = one(parts);
    r.comps.insert(r.comps.end(), pr.comps.begin(), pr.comps.end());
  }
  return r;
}

Val Lowerer::Map(ir::Op op, const Val& a, const SourceLoc& loc) {
  if (a.comps.size() > 4)
    return Chunked({&a}, a.type, [&](const std::vector<Val>& p) { return Map(op, p[0], loc); });
  ir::ValueId x = Materialize(a, loc);
  return FromValue(b_.Unary(op, x, int(a.comps.size()), loc), a.type);
}

Val Lowerer::Map2(ir::Op op, const Val& a, const Val& b, const SourceLoc& loc) {
  int w = int(std::max(a.comps.size(), b.comps.size()));
  Type t = a.comps.size() >= b.comps.size() ? a.type : b.type;
  if (w > 4) return Chunked({&a, &b}, t, [&](const std::vector<Val>& p) { return Map2(op, p[0], p[1], loc); });
  ir::ValueId x = Materialize(a, loc);
  ir::ValueId y = Materialize(b, loc);
  return FromValue(b_.Binary(op, x, y, w, loc), t);
}

Val Lowerer::Map3(ir::Op op, const Val& a, const Val& b, const Val& c, const SourceLoc& loc) {
  size_t w = std::max(a.comps.size(), std::max(b.comps.size(), c.comps.size()));
  const Type& t = a.comps.size() == w ? a.type : b.comps.size() == w ? b.type : c.type;
  if (w > 4)
    return Chunked({&a, &b, &c}, t, [&](const std::vector<Val>& p) { return Map3(op, p[0], p[1], p[2], loc); });
  return FromValue(b_.Ternary(op, Materialize(a, loc), Materialize(b, loc), Materialize(c, loc), int(w), loc), t);
}

Val Lowerer::PerScalar(ir::Op op, const Val& a, const SourceLoc& loc) {
  Val r;
  r.type = a.type;
  r.type.isConst = false;
  for (const Comp& c : a.comps) {
    ir::ValueId s = MaterializeComps({c}, loc);
    r.comps.push_back({b_.Unary(op, s, 1, loc), 0});
  }
  return r;
}

Val Lowerer::Bool(const Val& v, const SourceLoc& loc) {
  if (v.type.base == Base::Bool) return v;
  // x != 0  <=>  0 < |x|
  Val absx = Map(ir::Op::Abs, v, loc);
  Val zero = Splat(ConstVal(0, loc), v.type);
  Val r = Map2(ir::Op::Slt, zero, absx, loc);
  r.type.base = Base::Bool;
  return r;
}

// ---- types of binary operations ----

static int Rank(Base b) {
  switch (b) {
    case Base::Bool: return 0;
    case Base::Int: return 1;
    case Base::Uint: return 2;
    case Base::Half: return 3;
    case Base::Float: return 4;
    case Base::Double: return 5;
    default: return -1;
  }
}

Type Lowerer::CommonType(const Type& a, const Type& b, const SourceLoc& loc, bool& ok) {
  ok = true;
  if (!a.IsNumeric() || !b.IsNumeric()) {
    ok = false;
    diags_.Error(loc, 3020, fmt::format("type mismatch between '{}' and '{}'", a.Name(), b.Name()));
    return Type::Error();
  }
  Base base = Rank(a.base) >= Rank(b.base) ? a.base : b.base;
  if (a.cls == Class::Scalar) return Type::Make(b.cls, base, b.rows, b.cols);
  if (b.cls == Class::Scalar) return Type::Make(a.cls, base, a.rows, a.cols);
  if (a.cls == Class::Vector && b.cls == Class::Vector) {
    if (a.cols != b.cols) diags_.Warning(loc, 3206, "implicit truncation of vector type");
    return Type::Vector(base, std::min(a.cols, b.cols));
  }
  if (a.cls == Class::Matrix && b.cls == Class::Matrix) {
    if (a.rows != b.rows || a.cols != b.cols) diags_.Warning(loc, 3206, "implicit truncation of vector type");
    return Type::Matrix(base, std::min(a.rows, b.rows), std::min(a.cols, b.cols));
  }
  if (a.Components() == b.Components()) return Type::Make(a.cls, base, a.rows, a.cols);
  ok = false;
  diags_.Error(loc, 3020, fmt::format("type mismatch between '{}' and '{}'", a.Name(), b.Name()));
  return Type::Error();
}

Val Lowerer::Binary(const std::string& op, Val a, Val b, const SourceLoc& loc) {
  // Compared as a string_view: the size first, no strlen per test (std::string == "..." compares in full).
  const std::string_view opv = op;
  if (a.IsError() || b.IsError()) return Error();
  bool ok;
  Type t = CommonType(a.type, b.type, loc, ok);
  if (!ok) return Error();
  Type at = t, bt = t;
  a = Convert(a, t, loc, true);
  b = Convert(b, t, loc, true);
  (void)at;
  (void)bt;
  using ir::Op;
  Val r;
  if (opv == "+") r = Map2(Op::Add, a, b, loc);
  else if (opv == "-") r = Map2(Op::Add, a, Map(Op::Neg, b, loc), loc);
  else if (opv == "*") r = Map2(Op::Mul, a, b, loc);
  else if (opv == "/" || opv == "%") {
    bool isInt = t.base == Base::Int || t.base == Base::Uint || t.base == Base::Bool;
    auto allConst = [&](const Val& v) {
      for (const Comp& c : v.comps)
        if (func_.insts[c.id].op != Op::Const) return false;
      return true;
    };
    if (allConst(a) && allConst(b) && (opv == "%" || isInt)) {
      // constants: C semantics (truncating int division, fmod), folded exactly
      std::vector<float> vals;
      for (size_t k = 0; k < std::max(a.comps.size(), b.comps.size()); ++k) {
        const Comp& ca = a.comps[k % a.comps.size()];
        const Comp& cb = b.comps[k % b.comps.size()];
        float fa = func_.insts[ca.id].f[ca.c];
        float fb = func_.insts[cb.id].f[cb.c];
        if (isInt && fb == 0) {
          diags_.Error(loc, 3684, opv == "/" ? "integer divide by zero" : "integer modulus by zero");
          return Error();
        }
        vals.push_back(opv == "%" ? std::fmod(fa, fb) : std::trunc(fa / fb));
      }
      Val c;
      if (vals.size() > 4) {
        for (float v : vals) c.comps.push_back(ConstVal(v, loc).comps[0]);
      } else {
        c = ConstVec(vals, loc);
      }
      c.type = t;
      return c;
    }
    // q = a / b; int: truncated toward zero, computed as a * rcp(b) scaled up by 2^-22 so an exact quotient is not
    // truncated to the integer below it (exact for |a| < 2^21)
    Val q = Map2(Op::Mul, a, PerScalar(Op::Rcp, b, loc), loc);
    if (opv == "/" && !isInt) {
      r = q;
    } else {
      if (isInt) q = Map2(Op::Mul, q, ConstVal(1.0f + 0x1p-22f, loc), loc);
      q.type = t;
      Val tq = Trunc(q, loc);
      if (opv == "/") r = tq;
      else r = Map2(Op::Add, a, Map(Op::Neg, Map2(Op::Mul, b, tq, loc), loc), loc);  // a - b * trunc(a / b)
    }
  } else if (opv == "<") r = Map2(Op::Slt, a, b, loc);
  else if (opv == ">") r = Map2(Op::Slt, b, a, loc);
  else if (opv == "<=") r = Map2(Op::Sge, b, a, loc);
  else if (opv == ">=") r = Map2(Op::Sge, a, b, loc);
  else if ((opv == "==" || opv == "!=") && (t.base == Base::Int || t.base == Base::Uint || t.base == Base::Bool)) {
    // integer-valued operands: a == b exactly when (a - b)^2 <= 0 (the square of a non-zero integer is at least
    // 1, or +inf), one comparison instead of two and a product: add, mul, cmp at ps_2_0 (and select-fold then
    // folds an lrp on it into the cmp) where the two-comparison form takes add, cmp, add, cmp, mul
    Val d = Map2(Op::Add, a, Map(Op::Neg, b, loc), loc);
    Val negSq = Map(Op::Neg, Map2(Op::Mul, d, d, loc), loc);
    r = Map2(opv == "==" ? Op::Sge : Op::Slt, negSq, ConstVal(0.f, loc), loc);
  } else if (opv == "==") r = Map2(Op::Mul, Map2(Op::Sge, a, b, loc), Map2(Op::Sge, b, a, loc), loc);
  else if (opv == "!=") r = Map2(Op::Add, Map2(Op::Slt, a, b, loc), Map2(Op::Slt, b, a, loc), loc);
  else if (opv == "&&") r = Map2(Op::Mul, Bool(a, loc), Bool(b, loc), loc);
  else if (opv == "||") r = Map(Op::Sat, Map2(Op::Add, Bool(a, loc), Bool(b, loc), loc), loc);
  else {
    NotSupported(loc, fmt::format("the '{}' operator (integer bit operations do not exist in shader model 1-3)", op));
    return Error();
  }
  bool compare = opv == "<" || opv == ">" || opv == "<=" || opv == ">=" || opv == "==" || opv == "!=" || opv == "&&" || opv == "||";
  r.type = t;
  if (compare) r.type.base = Base::Bool;
  return r;
}

// ---- member access: struct fields and swizzles ----

int SamplerLeaves(const Type& t) {
  if (t.cls == Class::Object) return t.base == Base::Sampler ? 1 : 0;
  if (t.cls != Class::Struct || !t.st) return 0;
  int n = 0;
  for (const Field& f : t.st->fields) n += SamplerLeaves(f.type);
  return n;
}

Val Lowerer::Member(Val base, const std::string& name, const SourceLoc& loc, std::vector<int>* picked) {
  if (base.IsError()) return Error();
  const Type& t = base.type;
  auto pick = [&](const std::vector<int>& idx, Type rt) {
    Val r;
    r.type = rt;
    for (int i : idx) r.comps.push_back(base.comps[size_t(i)]);
    if (picked) *picked = idx;
    return r;
  };
  if (t.cls == Class::Struct) {
    int samplersBefore = 0;  // the struct uniform's sampler members before this one (Val::object)
    for (const Field& f : t.st->fields) {
      if (f.name != name) {
        samplersBefore += SamplerLeaves(f.type);
        continue;
      }
      std::vector<int> idx;
      for (int k = 0; k < f.type.Components(); ++k) idx.push_back(f.offset + k);
      Val r = pick(idx, f.type);
      if (base.object >= 0 && SamplerLeaves(f.type) > 0) r.object = base.object + (samplersBefore << kObjectMemberShift);
      return r;
    }
    diags_.Error(loc, 3018, fmt::format("invalid subscript '{}'", name));
    return Error();
  }
  if (t.cls == Class::Scalar || t.cls == Class::Vector) {
    int n = t.Components();
    std::vector<int> idx;
    int set = -1;
    bool ok = !name.empty() && name.size() <= 4;
    for (char ch : name) {
      const char* xyzw = "xyzw";
      const char* rgba = "rgba";
      int comp = -1, s = -1;
      for (int k = 0; k < 4; ++k) {
        if (ch == xyzw[k]) comp = k, s = 0;
        if (ch == rgba[k]) comp = k, s = 1;
      }
      if (comp < 0 || comp >= n || (set >= 0 && s != set)) ok = false;
      set = s;
      idx.push_back(comp);
    }
    if (!ok) {
      diags_.Error(loc, 3018, fmt::format("invalid subscript '{}'", name));
      return Error();
    }
    return pick(idx, Type::Vector(t.base, int(idx.size())));
  }
  if (t.cls == Class::Matrix) {
    // _m00_m11 (zero-based) or _11_22 (one-based)
    std::vector<int> idx;
    size_t i = 0;
    bool ok = !name.empty();
    while (ok && i < name.size()) {
      int r = -1, c = -1;
      bool zeroBased = i + 1 < name.size() && name[i + 1] == 'm';
      size_t digits = i + (zeroBased ? 2 : 1);
      if (name[i] != '_' || digits + 1 >= name.size()) {
        ok = false;
        break;
      }
      r = name[digits] - (zeroBased ? '0' : '1');
      c = name[digits + 1] - (zeroBased ? '0' : '1');
      i = digits + 2;
      if (r < 0 || r >= t.rows || c < 0 || c >= t.cols) ok = false;
      else idx.push_back(r * t.cols + c);
    }
    if (!ok || idx.size() > 4) {
      diags_.Error(loc, 3018, fmt::format("invalid subscript '{}'", name));
      return Error();
    }
    return pick(idx, Type::Vector(t.base, int(idx.size())));
  }
  diags_.Error(loc, 3018, fmt::format("invalid subscript '{}'", name));
  return Error();
}

// ---- expressions ----

Val Lowerer::Expr(const ast::Expr& e) {
  using ir::Op;
  switch (e.kind) {
    case ExprKind::IntLit: return ConstVal(float(e.ival), e.loc, Base::Int);
    case ExprKind::FloatLit: return ConstVal(float(e.fval), e.loc, e.halfLit ? Base::Half : Base::Float);
    case ExprKind::BoolLit: return ConstVal(e.ival ? 1.f : 0.f, e.loc, Base::Bool);
    case ExprKind::StringLit: NotSupported(e.loc, "string values in shader code"); return Error();
    case ExprKind::Ident: {
      if (Var* v = Lookup(e.op)) {
        Val r;
        r.type = v->type;
        r.comps = v->comps;
        r.object = v->object;
        return r;
      }
      Val g;
      if (GlobalVal(e.op, e.loc, g)) return g;
      diags_.Error(e.loc, 3004, fmt::format("undeclared identifier '{}'", e.op));
      return Error();
    }
    case ExprKind::Unary: {
      Val a = Expr(*e.args[0]);
      if (a.IsError()) return a;
      if (!a.type.IsNumeric()) {
        diags_.Error(e.loc, 3020, fmt::format("type mismatch: unary '{}' on '{}'", e.op, a.type.Name()));
        return Error();
      }
      if (e.op == "+") return a;
      if (e.op == "-") return Map(Op::Neg, a, e.loc);
      if (e.op == "!") {
        Val absx = Map(Op::Abs, a, e.loc);
        Val r = Map2(Op::Sge, Map(Op::Neg, absx, e.loc), Splat(ConstVal(0, e.loc), a.type), e.loc);
        r.type.base = Base::Bool;
        return r;
      }
      NotSupported(e.loc, "the '~' operator");
      return Error();
    }
    case ExprKind::Binary: {
      if (e.op == ",") {
        Expr(*e.args[0]);
        return Expr(*e.args[1]);
      }
      Val a = Expr(*e.args[0]);
      Val b = Expr(*e.args[1]);
      return Binary(e.op, a, b, e.loc);
    }
    case ExprKind::Assign: {
      auto lv = LExpr(*e.args[0]);
      Val rhs = Expr(*e.args[1]);
      if (!lv || rhs.IsError()) return Error();
      if (e.op != "=") {
        Val cur;
        cur.type = lv->type;
        for (int i : lv->indices) cur.comps.push_back(lv->var->comps[size_t(i)]);
        if (lv->dynCount > 0) cur = Expr(*e.args[0]);  // the element the run-time index names
        rhs = Binary(e.op.substr(0, e.op.size() - 1), cur, rhs, e.loc);
        if (rhs.IsError()) return rhs;
      }
      Val v = Convert(rhs, lv->type, e.loc, false);
      if (v.IsError()) return v;
      Store(*lv, v, e.loc);
      return v;
    }
    case ExprKind::PreIncDec:
    case ExprKind::PostIncDec: {
      auto lv = LExpr(*e.args[0]);
      if (!lv) return Error();
      Val cur;
      cur.type = lv->type;
      for (int i : lv->indices) cur.comps.push_back(lv->var->comps[size_t(i)]);
      if (lv->dynCount > 0) cur = Expr(*e.args[0]);
      Val next = Binary(e.op == "++" ? "+" : "-", cur, ConstVal(1, e.loc), e.loc);
      if (next.IsError()) return next;
      next = Convert(next, lv->type, e.loc, true);
      Store(*lv, next, e.loc);
      return e.kind == ExprKind::PreIncDec ? next : cur;
    }
    case ExprKind::Ternary: {
      Val c = Expr(*e.args[0]);
      Val a = Expr(*e.args[1]);
      Val b = Expr(*e.args[2]);
      if (c.IsError() || a.IsError() || b.IsError()) return Error();
      // A constant condition selects an arm, unless both arms are constants too: then the value folds through
      // the lrp a run-time condition computes (cond * (a - b) + b is not a select for inf, NaN or huge values),
      // so a literal expression folds to the bits the same expression computes at run time.
      auto allConst = [&](const Val& v) {
        for (const Comp& q : v.comps)
          if (func_.insts[q.id].op != Op::Const) return false;
        return true;
      };
      auto k = ConstScalar(c, true);
      if (k && !(allConst(a) && allConst(b) && a.type.IsNumeric() && b.type.IsNumeric())) return *k != 0 ? a : b;
      if (a.type.base == Base::Sampler || b.type.base == Base::Sampler) {  // samplers: no run-time choice
        if (a.object >= 0 && a.object == b.object) return a;
        diags_.Error(e.args[0]->loc, 3512, "a sampler must be chosen by a literal expression: this conditional "
                                           "chooses between samplers on a run-time value");
        return a;  // reported: the first arm, so that its uses do not report again
      }
      size_t selectFrom = func_.insts.size();
      bool ok;
      Type t = CommonType(a.type, b.type, e.loc, ok);
      if (!ok) return Error();
      a = Convert(a, t, e.loc, true);
      b = Convert(b, t, e.loc, true);
      Val cond = Bool(c, e.loc);
      if (cond.comps.size() != 1 && int(cond.comps.size()) != t.Components()) {
        diags_.Error(e.loc, 3020, "dimension of conditional does not match value");
        return Error();
      }
      Val r = Map3(Op::Lrp, cond, a, b, e.loc);
      r.type = t;
      if (!unrollStack_.empty()) MarkSelects(selectFrom, ir::kLrpSelect);  // a counter-only condition
      return r;
    }
    case ExprKind::Call: {
      if (IsIntrinsic(e.op)) {
        if (!funcsByName_.count(e.op)) {  // a user function of the same name wins
          std::vector<Val> args;
          for (const auto& a : e.args) args.push_back(Expr(*a));
          for (const Val& a : args)
            if (a.IsError()) return Error();
          return Intrinsic(e.op, args, e);
        }
      }
      if (!funcsByName_.count(e.op)) {
        diags_.Error(e.loc, 3004, fmt::format("undeclared identifier '{}'", e.op));
        return Error();
      }
      // the arguments are evaluated once, in order; overload resolution looks at their types
      std::vector<Val> args;
      for (const auto& a : e.args) args.push_back(Expr(*a));
      for (const Val& a : args)
        if (a.IsError()) return Error();
      bool found;
      const ast::FuncDecl* f = FindFunction(e.op, args, e.loc, found);
      if (!f) return Error();
      return InlineCall(*f, e, &args);
    }
    case ExprKind::Construct: {
      Type t = ResolveType(e.op, e.loc, false, 0);
      if (t.IsError()) return Error();
      if (!t.IsNumeric()) {
        diags_.Error(e.loc, 3014, fmt::format("'{}' cannot be constructed", t.Name()));
        return Error();
      }
      std::vector<Comp> comps;
      for (const auto& a : e.args) {
        Val v = Expr(*a);
        if (v.IsError()) return Error();
        if (!v.type.IsNumeric()) {
          diags_.Error(a->loc, 3017, fmt::format("cannot convert from '{}' to '{}'", v.type.Name(), t.Name()));
          return Error();
        }
        comps.insert(comps.end(), v.comps.begin(), v.comps.end());
      }
      Val r;
      r.type = t;
      if (comps.size() == 1 && t.Components() > 1) {
        r.comps.assign(size_t(t.Components()), comps[0]);
        return r;
      }
      if (int(comps.size()) != t.Components()) {
        diags_.Error(e.loc, 3014, "incorrect number of arguments to numeric-type constructor");
        return Error();
      }
      r.comps = std::move(comps);
      return r;
    }
    case ExprKind::Cast: {
      Type t = ResolveType(e.op, e.loc, false, 0);
      if (e.ival > 0 && !t.IsError()) t = ArrayOf(t, int(e.ival));  // (float[3]) v
      if (e.ival < 0) {
        diags_.Error(e.loc, 3058, "array dimensions must be literal scalar expressions");
        return Error();
      }
      Val v = Expr(*e.args[0]);
      if (t.IsError() || v.IsError()) return Error();
      return Convert(v, t, e.loc, true);
    }
    case ExprKind::Member: {
      Val base = Expr(*e.args[0]);
      return Member(base, e.op, e.loc, nullptr);
    }
    case ExprKind::Index: {
      Val base = Expr(*e.args[0]);
      Val idx = Expr(*e.args[1]);
      if (base.IsError() || idx.IsError()) return Error();
      auto k = ConstScalar(idx, true);
      if (!k) return DynamicIndex(e, base, idx);
      int i = int(*k);
      const Type& t = base.type;
      Val r;
      if (int(base.comps.size()) != t.Components()) return Error();  // an earlier error left no value
      auto zeros = [&](const Type& et) {
        Val z = Splat(ConstVal(0, e.loc), et);
        z.type = et;
        return z;
      };
      if (t.cls == Class::Array) {
        if ((i < 0 || i >= t.arrayLen) && t.elem && t.elem->Components() > 0 && t.elem->cls != Class::Object && IndexEndsLoop()) return zeros(*t.elem);
        if (i < 0 || i >= t.arrayLen) {
          diags_.Error(e.args[1]->loc, 3504, fmt::format("array index {} out of bounds", i));
          return Error();
        }
        int n = t.elem->Components();
        r.type = *t.elem;
        r.comps.assign(base.comps.begin() + i * n, base.comps.begin() + (i + 1) * n);
        return r;
      }
      if (t.cls == Class::Matrix || t.cls == Class::Vector) {
        int rows = t.cls == Class::Matrix ? t.rows : t.cols;
        if ((i < 0 || i >= rows) && IndexEndsLoop())
          return zeros(t.cls == Class::Vector ? Type::Scalar(t.base) : Type::Vector(t.base, t.cols));
        if (i < 0 || i >= rows) {
          diags_.Error(e.args[1]->loc, 3504, fmt::format("array index {} out of bounds", i));
          return Error();
        }
        if (t.cls == Class::Vector) {
          r.type = Type::Scalar(t.base);
          r.comps = {base.comps[size_t(i)]};
        } else {
          r.type = Type::Vector(t.base, t.cols);
          r.comps.assign(base.comps.begin() + i * t.cols, base.comps.begin() + (i + 1) * t.cols);
        }
        return r;
      }
      diags_.Error(e.loc, 3121, fmt::format("array, matrix, vector, or indexable object type expected in index expression"));
      return Error();
    }
    case ExprKind::InitList: {
      bool error = false;
      std::vector<Comp> comps = Flatten(e, error);
      if (error) return Error();
      Val r;
      r.type = Type::Vector(Base::Float, int(std::min<size_t>(comps.size(), 4)));
      r.comps = comps;
      if (comps.size() > 4) r.type = Type::Error();
      return r;
    }
  }
  return Error();
}

std::optional<LValue> Lowerer::LExpr(const ast::Expr& e) {
  switch (e.kind) {
    case ExprKind::Ident: {
      Var* v = Lookup(e.op);
      if (!v) {
        if (globals_.count(e.op)) {
          diags_.Error(e.loc, 3025, "global variables are implicitly constant, enable compatibility mode to allow modification");
          return std::nullopt;
        }
        diags_.Error(e.loc, 3004, fmt::format("undeclared identifier '{}'", e.op));
        return std::nullopt;
      }
      if (v->isConst) {
        diags_.Error(e.loc, 3025, "l-value specifies const object");
        return std::nullopt;
      }
      LValue lv;
      lv.var = v;
      lv.type = v->type;
      for (int k = 0; k < v->type.Components(); ++k) lv.indices.push_back(k);
      return lv;
    }
    case ExprKind::Member: {
      auto base = LExpr(*e.args[0]);
      if (!base) return std::nullopt;
      Val bv;
      bv.type = base->type;
      for (int i : base->indices) bv.comps.push_back(base->var->comps[size_t(i)]);
      std::vector<int> picked;
      Val m = Member(bv, e.op, e.loc, &picked);
      if (m.IsError()) return std::nullopt;
      for (size_t a = 0; a < picked.size(); ++a)
        for (size_t b = a + 1; b < picked.size(); ++b)
          if (picked[a] == picked[b]) {
            diags_.Error(e.loc, 3018, fmt::format("invalid subscript '{}': a component is written twice", e.op));
            return std::nullopt;
          }
      LValue lv = *base;
      lv.type = m.type;
      lv.indices.clear();
      lv.dynOffsets.clear();
      for (int p : picked) {
        lv.indices.push_back(base->indices[size_t(p)]);
        if (base->dynCount > 0) lv.dynOffsets.push_back(base->dynOffsets[size_t(p)]);
      }
      return lv;
    }
    case ExprKind::Index: {
      auto base = LExpr(*e.args[0]);
      if (!base) return std::nullopt;
      Val idx = Expr(*e.args[1]);
      auto k = idx.IsError() ? std::optional<float>{} : ConstScalar(idx, true);
      if (!k) {
        // a write through a run-time index: every element that index may name is written (select), as fxc
        // lowers temporary arrays; the l-value records the index for Store
        LValue lv;
        lv.var = base->var;
        const Type& t = base->type;
        int n, count;
        if (t.cls == Class::Array) n = t.elem->Components(), count = t.arrayLen, lv.type = *t.elem;
        else if (t.cls == Class::Matrix) n = t.cols, count = t.rows, lv.type = Type::Vector(t.base, t.cols);
        else if (t.cls == Class::Vector) n = 1, count = t.cols, lv.type = Type::Scalar(t.base);
        else {
          diags_.Error(e.loc, 3121, "array, matrix, vector, or indexable object type expected in index expression");
          return std::nullopt;
        }
        if (idx.IsError() || idx.comps.empty() || !idx.type.IsNumeric()) return std::nullopt;
        if (CounterOnly(idx.comps[0].id)) CounterInRange(idx.comps[0], 0, count);  // sema's X3504 otherwise
        if (base->dynCount > 0) {
          // a[i][j] with both indices computed from counters of loops opt::Unroll unrolls (a constant pair in
          // every copy): one index i * count + j over the elements of the whole array
          bool whole = int(base->dynOffsets.size()) == base->dynStride && count * n == base->dynStride;
          for (int c = 0; whole && c < base->dynStride; ++c) whole = base->dynOffsets[size_t(c)] == c;
          if (whole && CounterOnly(base->dynIndex.id) && CounterOnly(idx.comps[0].id)) {
            Val outer;
            outer.type = Type::Scalar(Base::Float);
            outer.comps = {base->dynIndex};
            Val inner = idx;
            inner.comps.resize(1);
            inner.type = Type::Scalar(Base::Float);
            Val flat = Map2(ir::Op::Add, Map2(ir::Op::Mul, outer, ConstVal(float(count), e.loc), e.loc), inner, e.loc);
            for (int c = 0; c < n; ++c) lv.indices.push_back(base->indices[size_t(c)]), lv.dynOffsets.push_back(c);
            lv.dynIndex = flat.comps[0];
            lv.dynCount = base->dynCount * count;
            lv.dynStride = n;
            lv.dynAll = base->dynAll;
            return lv;
          }
          NotSupported(e.loc, "a write through two run-time indices");
          return std::nullopt;
        }
        for (int c = 0; c < n; ++c) lv.indices.push_back(base->indices[size_t(c)]), lv.dynOffsets.push_back(c);
        lv.dynIndex = idx.comps[0];
        lv.dynCount = count;
        lv.dynStride = n;
        lv.dynAll = base->indices;
        return lv;
      }
      int i = int(*k);
      const Type& t = base->type;
      LValue lv;
      lv.var = base->var;
      int n, count;
      if (t.cls == Class::Array) {
        n = t.elem->Components();
        count = t.arrayLen;
        lv.type = *t.elem;
      } else if (t.cls == Class::Matrix) {
        n = t.cols;
        count = t.rows;
        lv.type = Type::Vector(t.base, t.cols);
      } else if (t.cls == Class::Vector) {
        n = 1;
        count = t.cols;
        lv.type = Type::Scalar(t.base);
      } else {
        diags_.Error(e.loc, 3121, "array, matrix, vector, or indexable object type expected in index expression");
        return std::nullopt;
      }
      if (i < 0 || i >= count) {
        if (IndexEndsLoop()) return std::nullopt;  // the iteration is dropped
        diags_.Error(e.args[1]->loc, 3504, fmt::format("array index {} out of bounds", i));
        return std::nullopt;
      }
      for (int c = 0; c < n; ++c) lv.indices.push_back(base->indices[size_t(i * n + c)]);
      if (base->dynCount > 0) {  // a constant index into the element a run-time index names (a[j][1] = v)
        lv.dynIndex = base->dynIndex;
        lv.dynCount = base->dynCount;
        lv.dynStride = base->dynStride;
        lv.dynAll = base->dynAll;
        for (int c = 0; c < n; ++c) lv.dynOffsets.push_back(base->dynOffsets[size_t(i * n + c)]);
      }
      return lv;
    }
    case ExprKind::Cast: {
      // fxc's cast l-values: ((float2)v).x = 1, ((float[4])v)[3] = 2, an out argument (float3)v4: the cast names
      // the first components of the variable (a cast to the same number or fewer components); the value stored is
      // converted to the cast's type (DXC issue #1963 lists the cases fxc accepts)
      auto base = LExpr(*e.args[0]);
      if (!base) return std::nullopt;
      Type t = ResolveType(e.op, e.loc, false, 0);
      if (e.ival > 0 && !t.IsError()) t = ArrayOf(t, int(e.ival));
      if (e.ival < 0) diags_.Error(e.loc, 3058, "array dimensions must be literal scalar expressions");
      if (t.IsError() || e.ival < 0) return std::nullopt;
      bool numeric = (t.IsNumeric() || (t.cls == Class::Array && Innermost(t).IsNumeric())) &&
                     (base->type.IsNumeric() || (base->type.cls == Class::Array && Innermost(base->type).IsNumeric()));
      auto isInt = [](Base b) { return b == Base::Int || b == Base::Uint || b == Base::Bool; };
      // a float value stored through the cast into an int or bool variable would need a second conversion
      bool sameKind = isInt(Innermost(t).base) || !isInt(Innermost(base->type).base);
      if (!numeric || !sameKind || t.Components() > int(base->indices.size()) || base->dynCount > 0) {
        NotSupported(e.loc, fmt::format("a cast from '{}' to '{}' as an l-value", base->type.Name(), t.Name()));
        return std::nullopt;
      }
      LValue lv = *base;
      lv.type = t;
      lv.indices.resize(size_t(t.Components()));
      return lv;
    }
    default:
      Expr(e);
      diags_.Error(e.loc, 3025, "l-value specifies const object");
      return std::nullopt;
  }
}

void Lowerer::Store(const LValue& lv, const Val& v, const SourceLoc& loc) {
  if (v.IsError()) return;
  if (v.comps.size() != lv.indices.size()) {
    diags_.Error(loc, 3017, fmt::format("cannot implicitly convert from '{}' to '{}'", v.type.Name(), lv.type.Name()));
    return;
  }
  // Inside flattened branches: remember the value before the first write (the merge needs both sides).
  for (size_t j = size_t(std::max(lv.var->born, 0)); j < journals_.size(); ++j) {
    Journal& jr = journals_[j];
    if (jr.seen.emplace(lv.var, jr.saved.size()).second) jr.saved.push_back({lv.var, {lv.var->comps, lv.var->object}});
  }
  if (lv.dynCount > 0) {
    // element j = (index names j) ? v : element j, for every element. With s_j = (index >= j - 0.5) (the
    // comparisons a run-time read builds too, so CSE shares them), element j is named when s_j and not s_j+1:
    // eq_0 = 1 - s_1, eq_j = s_j - s_j+1, eq_last = s_last. An index out of range names the nearest element, as
    // a read clamps it (ir.h VARIABLES); one comparison and one subtraction per element instead of two
    // comparisons and a product.
    size_t selectFrom = func_.insts.size();
    Val idx;
    idx.type = Type::Scalar(Base::Float);
    idx.comps = {lv.dynIndex};
    std::vector<Val> ge(size_t(lv.dynCount));
    for (int j = 1; j < lv.dynCount; ++j) ge[size_t(j)] = Map2(ir::Op::Sge, idx, ConstVal(float(j) - 0.5f, loc), loc);
    for (int j = 0; j < lv.dynCount; ++j) {
      Val eq = j == 0 ? ConstVal(1.f, loc) : ge[size_t(j)];
      if (j + 1 < lv.dynCount) eq = Map2(ir::Op::Add, eq, Map(ir::Op::Neg, ge[size_t(j + 1)], loc), loc);
      Val old;
      old.type = lv.type;
      for (int c : lv.dynOffsets) old.comps.push_back(lv.var->comps[size_t(lv.dynAll[size_t(j * lv.dynStride + c)])]);
      Val nv = Map3(ir::Op::Lrp, eq, v, old, loc);
      for (size_t k = 0; k < lv.dynOffsets.size(); ++k)
        lv.var->comps[size_t(lv.dynAll[size_t(j * lv.dynStride + lv.dynOffsets[k])])] = nv.comps[k];
    }
    if (!unrollStack_.empty()) MarkSelects(selectFrom, ir::kLrpPick);  // a counter-only index
    return;
  }
  for (size_t k = 0; k < lv.indices.size(); ++k) lv.var->comps[size_t(lv.indices[k])] = v.comps[k];
  if (v.object >= 0 || v.object == kAmbiguousObject) {
    if (v.object != lv.var->object)  // the regions open around this write end with the variable ambiguous
      for (size_t j = size_t(std::max(lv.var->born, 0)); j < journals_.size(); ++j) journals_[j].objectChanged[lv.var] = true;
    lv.var->object = v.object;
  }
}

Val Lowerer::DynamicIndex(const ast::Expr& e, const Val& base, const Val& idxIn) {
  const SourceLoc& loc = e.args[1]->loc;
  if (idxIn.comps.empty() || !idxIn.type.IsNumeric()) return Error();
  Val idx;
  idx.type = Type::Scalar(idxIn.type.base);
  idx.comps = {idxIn.comps[0]};
  const Type& t = base.type;
  // A uniform array: relative addressing (UniformIndexed, ir.h), one register per row of the element.
  const ast::Expr& be = *e.args[0];
  if (be.kind == ExprKind::Ident && !Lookup(be.op) && t.cls == Class::Array && t.elem) {
    auto it = uniformIndex_.find(be.op);
    auto git = globals_.find(be.op);
    if (it != uniformIndex_.end() && git != globals_.end()) {
      const ast::VarDecl& d = *git->second;
      bool rowMajor = (d.mods & ast::kRowMajor) || (!(d.mods & ast::kColumnMajor) && (d.packRowMajor || req_.rowMajorDefault));
      const Type& et = *t.elem;
      int stride = RegistersFor(et, rowMajor);
      if (CounterOnly(idx.comps[0].id)) CounterInRange(idx.comps[0], 0, t.arrayLen);  // sema's X3504 otherwise
      Val ii = idx.type.base == Base::Int || idx.type.base == Base::Uint || idx.type.base == Base::Bool ? idx : Trunc(idx, loc);
      Val regIdx = stride == 1 ? ii : Map2(ir::Op::Mul, ii, ConstVal(float(stride), loc), loc);
      ir::ValueId ri = Materialize(regIdx, loc);
      auto reg = [&](int r) {
        ir::Inst in;
        in.op = ir::Op::UniformIndexed;
        in.width = 4;
        in.param = it->second;
        in.param2 = r;
        in.args = {ri};
        in.loc = e.loc;
        func_.insts.push_back(in);
        return ir::ValueId(func_.insts.size() - 1);
      };
      Val r;
      r.type = et;
      // the element's components from its registers c[a0.x + base + q], in value order (as UniformValue lays
      // a uniform out): a struct element (Lights[i].color) member by member, each member from its own register
      std::map<int, ir::ValueId> regs;
      auto regAt = [&](int q) {
        auto f = regs.find(q);
        return f != regs.end() ? f->second : regs[q] = reg(q);
      };
      bool ok = true;
      std::function<void(const Type&, int, bool)> put = [&](const Type& ty, int at, bool rows) {
        if (ty.cls == Class::Array && ty.elem) {
          int es = RegistersFor(*ty.elem, rows);
          for (int k = 0; k < ty.arrayLen; ++k) put(*ty.elem, at + k * es, rows);
        } else if (ty.cls == Class::Struct && ty.st) {
          for (const Field& fl : ty.st->fields) {
            bool fr = fl.major < 0 ? rows : fl.major == 1;
            put(fl.type, at, fr);
            at += RegistersFor(fl.type, fr);
          }
        } else if (ty.cls == Class::Matrix) {
          for (int row = 0; row < ty.rows; ++row)
            for (int c = 0; c < ty.cols; ++c)
              r.comps.push_back(rows ? Comp{regAt(at + row), uint8_t(c)} : Comp{regAt(at + c), uint8_t(row)});
        } else if (ty.IsNumeric()) {
          for (int c = 0; c < ty.Components(); ++c) r.comps.push_back({regAt(at), uint8_t(c)});
        } else {
          ok = false;
        }
      };
      put(et, 0, rowMajor);
      if (!ok) {
        NotSupported(e.loc, fmt::format("indexing an array of '{}' with a run-time index", et.Name()));
        return Error();
      }
      return r;
    }
  }
  // Anything else (local arrays, matrices, vectors): a select over the elements, as fxc does for temporaries.
  int n, count;
  Type rt;
  if (t.cls == Class::Array && t.elem) n = t.elem->Components(), count = t.arrayLen, rt = *t.elem;
  else if (t.cls == Class::Matrix) n = t.cols, count = t.rows, rt = Type::Vector(t.base, t.cols);
  else if (t.cls == Class::Vector) n = 1, count = t.cols, rt = Type::Scalar(t.base);
  else {
    diags_.Error(e.loc, 3121, "array, matrix, vector, or indexable object type expected in index expression");
    return Error();
  }
  auto element = [&](int j) {
    Val v;
    v.type = rt;
    v.comps.assign(base.comps.begin() + j * n, base.comps.begin() + (j + 1) * n);
    return v;
  };
  if (int(base.comps.size()) != t.Components() || n <= 0 || !rt.IsNumeric()) {
    NotSupported(e.loc, "indexing this type with a run-time index");
    return Error();
  }
  if (CounterOnly(idx.comps[0].id)) CounterInRange(idx.comps[0], 0, count);  // sema's X3504 otherwise
  size_t selectFrom = func_.insts.size();
  Val r = element(0);
  for (int j = 1; j < count; ++j) {
    Val sel = Map2(ir::Op::Sge, idx, ConstVal(float(j) - 0.5f, loc), loc);  // index >= j (integer-valued index)
    r = Map3(ir::Op::Lrp, sel, element(j), r, loc);
    r.type = rt;
  }
  if (!unrollStack_.empty()) MarkSelects(selectFrom, ir::kLrpPick);  // a counter-only index
  return r;
}

}  // namespace hlslc::sema
