// FXLC expressions (fxlc.h): a state value expression over parameters to the expression blob d3dx9 evaluates,
// and its disassembly. The layout is docs/effects.md "Expressions".
#include "compiler/effect/fxlc.h"

#include <fmt/format.h>

#include <cctype>
#include <cstring>

namespace hlslc::effect {

namespace {

// Register tables of an operand (Wine's parse_pres_reg numbering).
enum : uint32_t { kTabImmediate = 1, kTabConst = 2, kTabOutput = 4, kTabOutBool = 5, kTabOutInt = 6, kTabTemp = 7 };
// Opcodes (bits 20-30 of an instruction's first dword).
enum : uint32_t {
  kOpMov = 0x100, kOpNeg = 0x101, kOpRcp = 0x103, kOpFrc = 0x104, kOpExp = 0x105, kOpLog = 0x106, kOpRsq = 0x107,
  kOpSin = 0x108, kOpCos = 0x109, kOpMin = 0x200, kOpMax = 0x201, kOpLt = 0x202, kOpGe = 0x203, kOpAdd = 0x204,
  kOpMul = 0x205, kOpCmp = 0x300,
};
constexpr uint32_t kFourCCCtab = 0x42415443u, kFourCCClit = 0x54494C43u, kFourCCFxlc = 0x434C5846u;
constexpr uint32_t kEndToken = 0x0000FFFFu;
constexpr uint32_t kMaxCommentDwords = 0x7FFFu;

struct Operand {
  uint32_t table, offset;  // offset: a component index (c3.y is 13)
};
using Comps = std::vector<Operand>;

struct Input {
  std::string name;
  TypeDesc type;
  uint32_t reg = 0, regs = 1;
};

// The component count of a numeric type name (float, int2, half4, float4x4, bool3x1), 0 for anything else.
uint32_t TypeComponents(const std::string& name) {
  size_t i = 0;
  for (const char* base : {"float", "half", "double", "int", "uint", "bool", "dword"}) {
    size_t n = std::strlen(base);
    if (name.compare(0, n, base) == 0) {
      i = n;
      break;
    }
  }
  if (i == 0) return 0;
  if (i == name.size()) return 1;
  auto digit = [&](size_t at) { return at < name.size() && name[at] >= '1' && name[at] <= '4' ? uint32_t(name[at] - '0') : 0u; };
  uint32_t a = digit(i);
  if (!a) return 0;
  if (i + 1 == name.size()) return a;
  if (name[i + 1] != 'x') return 0;
  uint32_t b = digit(i + 2);
  return b && i + 3 == name.size() ? a * b : 0;
}

class Compiler {
 public:
  Compiler(const ParameterLookup& params, const ValueNameLookup& names, ExpressionError& error)
      : params_(params), names_(names), error_(error) {}

  std::optional<std::vector<uint32_t>> Run(const ast::Expr& e, uint32_t& components) {
    auto v = Eval(e, 0);
    if (!v) return std::nullopt;
    if (components == 0) components = uint32_t(v->size());
    if (v->size() == 1 && components > 1) v->assign(components, (*v)[0]);
    if (v->size() != components)
      return Fail(e.loc, fmt::format("a value of {} components for a state of {}", v->size(), components));
    for (uint32_t i = 0; i < components; ++i) Emit(kOpMov, {(*v)[i]}, {kTabOutput, i});
    return Blob();
  }

 private:
  std::nullopt_t Fail(const SourceLoc& loc, std::string what) {
    error_.loc = loc;
    error_.what = std::move(what);
    return std::nullopt;
  }

  void Emit(uint32_t op, const Comps& in, Operand out) {
    code_.push_back((op << 20) | 1u);  // one component: every instruction is scalar
    code_.push_back(uint32_t(in.size()));
    for (const Operand& o : in) code_.insert(code_.end(), {0u, o.table, o.offset});
    code_.insert(code_.end(), {0u, out.table, out.offset});
    ++count_;
  }
  Operand Op(uint32_t op, const Comps& in) {
    Operand t{kTabTemp, nextTemp_++};
    Emit(op, in, t);
    return t;
  }
  Operand Literal(double d) {
    for (size_t i = 0; i < lits_.size(); ++i)
      if (std::memcmp(&lits_[i], &d, sizeof d) == 0) return {kTabImmediate, uint32_t(i)};
    lits_.push_back(d);
    return {kTabImmediate, uint32_t(lits_.size() - 1)};
  }

  // A parameter, an element of one or a struct member (Colors[1], Fog.start): d3dx9 finds the input by this name.
  std::optional<Comps> Param(const std::string& name, const SourceLoc& loc) {
    for (const Input& in : inputs_)
      if (in.name == name) return Components(in);
    const TypeDesc* t = params_(name);
    if (!t) return Fail(loc, fmt::format("the name '{}' (a numeric parameter or value name is read)", name));
    Input in;
    in.name = name;
    in.type = *t;
    in.reg = nextReg_;
    in.regs = t->cls == kClassMatrixRows ? t->rows : 1;
    nextReg_ += in.regs;
    inputs_.push_back(in);
    return Components(in);
  }
  // The name of a parameter, element or member access (a, a[2], a.b, a[1].b), or nullopt.
  static std::optional<std::string> Path(const ast::Expr& e, int depth) {
    if (depth > 16) return std::nullopt;
    if (e.kind == ast::ExprKind::Ident) return e.op;
    if (e.kind == ast::ExprKind::Index && e.args.size() == 2 && e.args[0] && e.args[1] &&
        e.args[1]->kind == ast::ExprKind::IntLit && e.args[1]->ival >= 0)
      if (auto base = Path(*e.args[0], depth + 1)) return fmt::format("{}[{}]", *base, e.args[1]->ival);
    if (e.kind == ast::ExprKind::Member && e.args.size() == 1 && e.args[0])
      if (auto base = Path(*e.args[0], depth + 1)) return *base + "." + e.op;
    return std::nullopt;
  }
  static Comps Components(const Input& in) {
    Comps c;
    for (uint32_t r = 0; r < in.type.rows; ++r)
      for (uint32_t k = 0; k < in.type.columns; ++k) c.push_back({kTabConst, (in.reg + r) * 4 + k});
    return c;
  }

  // Component-wise `op` over operands of equal size or size 1 (repeated).
  std::optional<Comps> Map(uint32_t op, const std::vector<Comps>& args, const SourceLoc& loc) {
    size_t n = 1;
    for (const Comps& a : args) n = std::max(n, a.size());
    for (const Comps& a : args)
      if (a.size() != 1 && a.size() != n) return Fail(loc, fmt::format("operands of {} and {} components", a.size(), n));
    Comps out;
    for (size_t i = 0; i < n; ++i) {
      Comps in;
      for (const Comps& a : args) in.push_back(a.size() == 1 ? a[0] : a[i]);
      out.push_back(Op(op, in));
    }
    return out;
  }
  std::optional<Comps> Map1(uint32_t op, const std::optional<Comps>& a, const SourceLoc& loc) {
    if (!a) return std::nullopt;
    return Map(op, {*a}, loc);
  }
  std::optional<Comps> Map2(uint32_t op, const std::optional<Comps>& a, const std::optional<Comps>& b,
                            const SourceLoc& loc) {
    if (!a || !b) return std::nullopt;
    return Map(op, {*a, *b}, loc);
  }

  std::optional<Comps> Abs(const Comps& a, const SourceLoc& loc) { return Map2(kOpMax, a, Map(kOpNeg, {a}, loc), loc); }
  std::optional<Comps> Truth(const Comps& a, const SourceLoc& loc) { return Map2(kOpLt, Comps{Literal(0)}, Abs(a, loc), loc); }

  std::optional<Comps> Args(const ast::Expr& e, size_t n, int depth, std::vector<Comps>& out) {
    if (e.args.size() != n) return Fail(e.loc, fmt::format("'{}' with {} arguments", e.op, e.args.size()));
    for (const auto& a : e.args) {
      if (!a) return Fail(e.loc, "an empty operand");
      auto v = Eval(*a, depth + 1);
      if (!v) return std::nullopt;
      out.push_back(std::move(*v));
    }
    return Comps{};
  }

  std::optional<Comps> Call(const ast::Expr& e, int depth) {
    std::string f = e.op;
    static constexpr std::pair<const char*, uint32_t> kUnary[] = {
        {"frac", kOpFrc}, {"sin", kOpSin}, {"cos", kOpCos}, {"rsqrt", kOpRsq}, {"rcp", kOpRcp}, {"exp2", kOpExp},
        {"log2", kOpLog}};
    std::vector<Comps> a;
    for (auto [name, op] : kUnary)
      if (f == name) return Args(e, 1, depth, a) ? Map(op, a, e.loc) : std::nullopt;
    if (f == "min" || f == "max") return Args(e, 2, depth, a) ? Map(f == "min" ? kOpMin : kOpMax, a, e.loc) : std::nullopt;
    if (f == "abs") {
      if (!Args(e, 1, depth, a)) return std::nullopt;
      return Abs(a[0], e.loc);
    }
    if (f == "saturate") {
      if (!Args(e, 1, depth, a)) return std::nullopt;
      return Map2(kOpMin, Map2(kOpMax, a[0], Comps{Literal(0)}, e.loc), Comps{Literal(1)}, e.loc);
    }
    if (f == "lerp") {  // a + (b - a) * t
      if (!Args(e, 3, depth, a)) return std::nullopt;
      auto d = Map2(kOpAdd, a[1], Map1(kOpNeg, a[0], e.loc), e.loc);
      return Map2(kOpAdd, a[0], Map2(kOpMul, d, a[2], e.loc), e.loc);
    }
    return Fail(e.loc, fmt::format("the function '{}'", f));
  }

  std::optional<Comps> Eval(const ast::Expr& e, int depth) {
    if (depth > 64) return Fail(e.loc, "an expression nested more than 64 levels");
    std::vector<Comps> a;
    switch (e.kind) {
      case ast::ExprKind::IntLit:
      case ast::ExprKind::BoolLit: return Comps{Literal(double(e.ival))};
      case ast::ExprKind::FloatLit: return Comps{Literal(e.fval)};
      case ast::ExprKind::Ident: {
        if (auto x = names_(e.op)) return Comps{Literal(double(*x))};
        return Param(e.op, e.loc);
      }
      case ast::ExprKind::Unary:
        if (e.op != "-" && e.op != "+" && e.op != "!") return Fail(e.loc, fmt::format("the operator '{}'", e.op));
        if (!Args(e, 1, depth, a)) return std::nullopt;
        if (e.op == "!") return Map2(kOpGe, Comps{Literal(0)}, Abs(a[0], e.loc), e.loc);  // 0 >= |a|
        return e.op == "+" ? std::optional<Comps>(a[0]) : Map(kOpNeg, a, e.loc);
      case ast::ExprKind::Binary: {
        static constexpr const char* kOps2[] = {"+", "-", "*", "/", "<", ">", "<=", ">=", "==", "!=", "&&", "||"};
        bool known = false;
        for (const char* o : kOps2) known = known || e.op == o;
        if (!known) return Fail(e.loc, fmt::format("the operator '{}'", e.op));
        if (!Args(e, 2, depth, a)) return std::nullopt;
        if (e.op == "+") return Map(kOpAdd, a, e.loc);
        if (e.op == "*") return Map(kOpMul, a, e.loc);
        if (e.op == "-") return Map2(kOpAdd, a[0], Map1(kOpNeg, a[1], e.loc), e.loc);
        if (e.op == "/") return Map2(kOpMul, a[0], Map1(kOpRcp, a[1], e.loc), e.loc);
        if (e.op == "==") return Map2(kOpMul, Map(kOpGe, a, e.loc), Map(kOpGe, {a[1], a[0]}, e.loc), e.loc);
        if (e.op == "!=") return Map2(kOpAdd, Map(kOpLt, a, e.loc), Map(kOpLt, {a[1], a[0]}, e.loc), e.loc);
        if (e.op == "&&" || e.op == "||")  // on the truth values 0 < |x|: a product, or the larger
          return Map2(e.op == "&&" ? kOpMul : kOpMax, Truth(a[0], e.loc), Truth(a[1], e.loc), e.loc);
        if (e.op == "<") return Map(kOpLt, a, e.loc);
        if (e.op == ">=") return Map(kOpGe, a, e.loc);
        return Map(e.op == ">" ? kOpLt : kOpGe, {a[1], a[0]}, e.loc);  // a > b is b < a; a <= b is b >= a
      }
      case ast::ExprKind::Ternary: {  // c ? x : y is cmp(-|c|, y, x): -|c| >= 0 exactly when c is 0
        if (e.args.size() != 3) return Fail(e.loc, "a malformed conditional");
        if (!Args(e, 3, depth, a)) return std::nullopt;
        auto negAbs = Map1(kOpNeg, Abs(a[0], e.loc), e.loc);
        if (!negAbs) return std::nullopt;
        return Map(kOpCmp, {*negAbs, a[2], a[1]}, e.loc);
      }
      case ast::ExprKind::Call: return Call(e, depth);
      case ast::ExprKind::Construct:
      case ast::ExprKind::Cast: {
        uint32_t n = TypeComponents(e.op);
        if (!n) return Fail(e.loc, fmt::format("the type '{}'", e.op));
        Comps all;
        for (const auto& x : e.args) {
          if (!x) return Fail(e.loc, "an empty operand");
          auto v = Eval(*x, depth + 1);
          if (!v) return std::nullopt;
          all.insert(all.end(), v->begin(), v->end());
        }
        if (all.size() == 1 && n > 1) all.assign(n, all[0]);
        if (e.kind == ast::ExprKind::Cast && all.size() > n) all.resize(n);
        if (all.size() != n) return Fail(e.loc, fmt::format("'{}' from {} components", e.op, all.size()));
        return all;
      }
      case ast::ExprKind::Index: {
        auto path = Path(e, 0);
        if (!path) return Fail(e.loc, "an index other than a literal into a parameter array");
        return Param(*path, e.loc);
      }
      case ast::ExprKind::Member: {
        if (e.args.size() != 1 || !e.args[0]) return Fail(e.loc, "a malformed member access");
        if (auto path = Path(e, 0); path && params_(*path)) return Param(*path, e.loc);  // a struct member
        auto v = Eval(*e.args[0], depth + 1);
        if (!v) return std::nullopt;
        Comps out;
        for (char c : e.op) {
          const char* xyzw = "xyzw";
          const char* rgba = "rgba";
          const char* at = std::strchr(xyzw, c);
          size_t k = at ? size_t(at - xyzw) : std::strchr(rgba, c) ? size_t(std::strchr(rgba, c) - rgba) : 4;
          if (c == 0 || k >= v->size() || e.op.size() > 4)
            return Fail(e.loc, fmt::format("the member '.{}' of a value of {} components", e.op, v->size()));
          out.push_back((*v)[k]);
        }
        return out;
      }
      default: return Fail(e.loc, "this kind of expression");
    }
  }

  // CTAB: the header (28 bytes), a constant info (20) and type info (16) per input, then the strings.
  std::vector<uint32_t> Ctab() const {
    size_t n = inputs_.size(), infoAt = 28, typeAt = infoAt + 20 * n;
    std::vector<uint8_t> b(typeAt + 16 * n, 0);
    auto put16 = [&](size_t at, uint32_t v) { b[at] = uint8_t(v), b[at + 1] = uint8_t(v >> 8); };
    auto put32 = [&](size_t at, uint32_t v) { put16(at, v & 0xFFFF), put16(at + 2, v >> 16); };
    auto str = [&](const std::string& s) {
      uint32_t at = uint32_t(b.size());
      b.insert(b.end(), s.begin(), s.end());
      b.push_back(0);
      while (b.size() % 4) b.push_back(0);
      return at;
    };
    put32(0, 28);
    put32(8, kExpressionVersion);
    put32(12, uint32_t(n));
    put32(16, uint32_t(infoAt));
    for (size_t i = 0; i < n; ++i) {
      const Input& in = inputs_[i];
      size_t at = infoAt + 20 * i, t = typeAt + 16 * i;
      put16(at + 4, 2);  // D3DXRS_FLOAT4: expression inputs are float registers whatever the parameter's type
      put16(at + 6, in.reg);
      put16(at + 8, in.regs);
      put32(at + 12, uint32_t(t));
      put16(t, in.type.cls);
      put16(t + 2, in.type.type);
      put16(t + 4, in.type.rows);
      put16(t + 6, in.type.columns);
      put16(t + 8, 1);
    }
    for (size_t i = 0; i < n; ++i) put32(infoAt + 20 * i, str(inputs_[i].name));
    put32(4, str("hlslc"));
    put32(24, str("fx_2_0"));
    std::vector<uint32_t> w(1 + b.size() / 4);
    w[0] = kFourCCCtab;
    std::memcpy(w.data() + 1, b.data(), b.size());
    return w;
  }

  std::optional<std::vector<uint32_t>> Blob() {
    while (lits_.size() % 4) lits_.push_back(0.0);  // d3dx9 reads the literals as whole 4-component registers
    std::vector<uint32_t> clit = {kFourCCClit, uint32_t(lits_.size())};
    for (double d : lits_) {
      uint32_t w[2];
      std::memcpy(w, &d, 8);
      clit.insert(clit.end(), {w[0], w[1]});
    }
    std::vector<uint32_t> fxlc = {kFourCCFxlc, count_};
    fxlc.insert(fxlc.end(), code_.begin(), code_.end());
    std::vector<uint32_t> ctab = Ctab();
    std::vector<uint32_t> out = {kExpressionVersion};
    for (const std::vector<uint32_t>* c : {&ctab, &clit, &fxlc}) {
      const std::vector<uint32_t>& body = *c;
      if (body.size() > kMaxCommentDwords) {
        error_.what = fmt::format("an expression of more than {} dwords in one section", kMaxCommentDwords);
        return std::nullopt;
      }
      out.push_back(0xFFFEu | (uint32_t(body.size()) << 16));
      out.insert(out.end(), body.begin(), body.end());
    }
    out.push_back(kEndToken);
    return out;
  }

  const ParameterLookup& params_;
  const ValueNameLookup& names_;
  ExpressionError& error_;
  std::vector<uint32_t> code_;
  uint32_t count_ = 0, nextTemp_ = 0, nextReg_ = 0;
  std::vector<double> lits_;
  std::vector<Input> inputs_;
};

}  // namespace

std::optional<std::vector<uint32_t>> CompileExpression(const ast::Expr& e, uint32_t& components,
                                                       const ParameterLookup& params, const ValueNameLookup& names,
                                                       ExpressionError& error) {
  Compiler c(params, names, error);
  return c.Run(e, components);
}

}  // namespace hlslc::effect
