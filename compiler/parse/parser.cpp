// Grammar (informal):
//   unit       := { struct | typedef | technique | cbuffer | declaration | function | ';' }
//   cbuffer    := cbuffer ID [ ':' register '(' REG ')' ] '{' { declaration } '}' [ ';' ]   (members are globals)
//   declaration:= modifiers type declarator { ',' declarator } ';'
//   declarator := ID { '[' constant-expr ']' } [ ':' SEMANTIC | ':' register '(' REG ')' ] [ annotations ]
//                 [ '=' init ]
//   switch     := switch '(' expr ')' '{' { case expr ':' | default ':' | statement } '}'  (desugared, see Switch)
//   function   := modifiers type ID '(' params ')' [ ':' SEMANTIC ] ( block | ';' )
//   technique  := technique [ID] [annotations] '{' { pass } '}'
//   pass       := pass [ID] [annotations] '{' { state-assignment } '}'
#include "compiler/parse/parser.h"

#include "compiler/parse/switch_lower.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <climits>
#include <cstdlib>
#include <iterator>
#include <map>
#include <optional>
#include <set>
#include <string_view>

namespace hlslc {

using namespace ast;

bool IsBuiltinTypeName(const std::string& n) {
  // Asked of nearly every identifier the parser sees: a first-character filter, then a few compares of
  // string_views (size first), with no allocation.
  static constexpr std::string_view kObjects[] = {
      "void", "texture", "texture1D", "texture2D", "texture3D", "textureCUBE", "Texture", "Texture2D",
      "sampler", "sampler1D", "sampler2D", "sampler3D", "samplerCUBE", "sampler_state", "SamplerState", "string",
      "vector", "matrix", "dword", "uint", "double", "min16float", "min10float", "min16int", "min12int", "min16uint"};
  static constexpr std::string_view kBases[] = {"float", "half", "int", "bool", "uint", "double", "dword"};
  if (n.empty()) return false;
  switch (n[0]) {
    case 'v': case 't': case 'T': case 's': case 'S': case 'm': case 'd': case 'u': case 'f': case 'h': case 'i':
    case 'b': break;
    default: return false;
  }
  std::string_view v(n);
  for (std::string_view base : kBases) {  // the common case first: float, float4, half3x3, int2, bool, ...
    if (v[0] != base[0] || v.substr(0, base.size()) != base) continue;
    std::string_view rest = v.substr(base.size());
    if (rest.empty()) return true;
    if (rest.size() == 1 && rest[0] >= '1' && rest[0] <= '4') return true;
    if (rest.size() == 3 && rest[0] >= '1' && rest[0] <= '4' && rest[1] == 'x' && rest[2] >= '1' && rest[2] <= '4')
      return true;
  }
  for (std::string_view o : kObjects)
    if (v[0] == o[0] && v == o) return true;
  return false;
}

namespace {

bool IEquals(const std::string& a, const char* b) {
  size_t n = std::char_traits<char>::length(b);
  if (a.size() != n) return false;
  for (size_t i = 0; i < n; ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) != b[i]) return false;
  return true;
}

struct ParseError {};

// Limits that keep every later stage's recursion bounded (and the stack safe): fxc has limits of its own; these
// are hlslc's, reported as X3095 at the construct that crosses them.
constexpr int kMaxNesting = 256;          // parentheses, unary operators, calls, casts, initializer lists
constexpr int kMaxStmtNesting = 1024;     // blocks and if/for/while/do bodies, else-if chains
constexpr uint32_t kMaxExprHeight = 1024;  // levels of one expression tree (a chain a+b+c+... of N terms is N)

class Parser {
 public:
  Parser(const std::vector<Token>& toks, DiagEngine& diags) : t_(toks), diags_(diags) {}

  TranslationUnit Run() {
    while (!AtEnd()) {
      if (diags_.TooMany()) break;
      size_t before = pos_;
      if (!TopLevelItem()) Sync(true);
      if (pos_ == before) ++pos_;  // always progress
    }
    return std::move(unit_);
  }

 private:
  // ---- limits ----
  // Past a limit the parser reports X3095 once and stops: the rest of the input is skipped (pos_ = end), so
  // every caller unwinds at once and nothing deeper is ever built.
  void TooDeep(const SourceLoc& loc, const char* what, int limit) {
    if (!stopped_) diags_.Error(loc, 3095, fmt::format("{} nested too deeply (more than {} levels)", what, limit));
    stopped_ = true;
    pos_ = t_.size() - 1;
  }
  struct Nest {
    Parser& p;
    int& depth;
    bool ok;
    Nest(Parser& parser, int& d, int limit, const char* what) : p(parser), depth(d), ok(++d <= limit) {
      if (!ok) p.TooDeep(p.Peek().loc, what, limit);
    }
    ~Nest() { --depth; }
  };
  void Add(Expr& parent, ExprPtr child) {
    if (child->height + 1 > parent.height) parent.height = child->height + 1;
    if (parent.height > kMaxExprHeight) TooDeep(parent.loc, "expression", int(kMaxExprHeight));
    // Room for a binary or ternary node's operands at once (growing 1 -> 2 was a second allocation per node).
    if (parent.args.capacity() == 0) parent.args.reserve(parent.kind == ExprKind::Ternary ? 3 : 2);
    parent.args.push_back(std::move(child));
  }

  // ---- token helpers ----
  // Inlined at every call (GCC kept them out of line): the parser asks them about 2,000 times per article shader,
  // and inlined, Token::Is compares against the literal it is given.
  [[gnu::always_inline]] const Token& Peek(size_t k = 0) const { return t_[std::min(pos_ + k, t_.size() - 1)]; }
  bool AtEnd() const { return Peek().kind == TokenKind::End; }
  [[gnu::always_inline]] bool Is(const char* p, size_t k = 0) const { return Peek(k).Is(p); }
  [[gnu::always_inline]] bool Accept(const char* p) {
    if (Is(p)) {
      ++pos_;
      return true;
    }
    return false;
  }
  const Token& Advance() {
    const Token& tok = Peek();
    if (!AtEnd()) ++pos_;
    return tok;
  }
  bool Unexpected() {
    const Token& tok = Peek();
    if (!reported_ && !stopped_) {
      if (tok.kind == TokenKind::End)
        diags_.Error(tok.loc, 3000, "syntax error: unexpected end of file");
      else
        diags_.Error(tok.loc, 3000, fmt::format("syntax error: unexpected token '{}'", tok.text));
    }
    reported_ = true;
    return false;
  }
  [[gnu::always_inline]] bool Expect(const char* p) {
    if (Accept(p)) return true;
    return Unexpected();
  }
  // Skip to the end of the broken statement or block.
  void Sync(bool topLevel) {
    int depth = 0;
    while (!AtEnd()) {
      if (Is("{")) ++depth;
      if (Is("}")) {
        if (depth == 0) {
          if (topLevel) ++pos_;
          break;
        }
        if (--depth == 0 && topLevel) {
          ++pos_;
          Accept(";");
          break;
        }
      }
      if (Is(";") && depth == 0) {
        ++pos_;
        break;
      }
      ++pos_;
    }
    reported_ = false;
  }
  void HandlePragmas() {
    while (Peek().kind == TokenKind::Pragma) {
      rowMajor_ = Peek().text == "row_major";
      ++pos_;
    }
  }

  // ---- types ----
  bool IsTypeName(const Token& tok) const {
    return tok.kind == TokenKind::Identifier &&
           (IsBuiltinTypeName(tok.text) || structs_.count(tok.text) || typedefs_.count(tok.text));
  }
  bool IsModifier(const Token& tok) const {
    static constexpr std::string_view kMods[] = {"static", "const", "uniform", "extern", "shared", "volatile",
                                                 "row_major", "column_major", "in", "out", "inout", "inline",
                                                 "precise", "nointerpolation", "linear", "centroid"};
    if (tok.kind != TokenKind::Identifier || tok.text.empty()) return false;
    switch (tok.text[0]) {
      case 's': case 'c': case 'u': case 'e': case 'v': case 'r': case 'i': case 'o': case 'p': case 'n': case 'l':
        break;
      default: return false;
    }
    std::string_view v(tok.text);
    for (std::string_view m : kMods)
      if (v == m) return true;
    return false;
  }
  uint32_t Modifiers() {
    uint32_t m = 0;
    while (IsModifier(Peek())) {
      const std::string_view s = Advance().text;
      if (s == "static") m |= kStatic;
      else if (s == "const") m |= kConst;
      else if (s == "uniform") m |= kUniform;
      else if (s == "extern") m |= kExtern;
      else if (s == "shared") m |= kShared;
      else if (s == "volatile") m |= kVolatile;
      else if (s == "row_major") m |= kRowMajor;
      else if (s == "column_major") m |= kColumnMajor;
      else if (s == "in") m |= kIn;
      else if (s == "out") m |= kOut;
      else if (s == "inout") m |= kIn | kOut;
      else if (s == "inline") m |= kInline;
      else if (s == "precise") m |= kPrecise;
    }
    return m;
  }
  // type := builtin | struct-name | 'struct' ID | vector '<' T ',' N '>' | matrix '<' T ',' R ',' C '>'
  bool Type(std::string& name, SourceLoc& loc) {
    if (Is("struct")) Advance();
    const Token& tok = Peek();
    loc = tok.loc;
    if (!IsTypeName(tok)) return Unexpected();
    Advance();
    name = tok.text;
    typeDims_.clear();
    // Compares as string_views: the size first, no strlen (std::string == const char* runs compare in full).
    auto is = [&name](std::string_view w) { return std::string_view(name) == w; };
    if (auto it = typedefs_.find(name); it != typedefs_.end()) {
      if (auto d = typedefDims_.find(name); d != typedefDims_.end()) typeDims_ = d->second;
      name = it->second;
    }
    if ((is("vector") || is("matrix")) && Accept("<")) {
      std::string base = Peek().text;
      if (!IsBuiltinTypeName(base)) return Unexpected();
      Advance();
      std::vector<std::string> dims;
      while (Accept(",")) {
        if (Peek().kind != TokenKind::IntLit) return Unexpected();
        dims.push_back(Advance().text);
      }
      if (!Expect(">")) return false;
      if (is("vector") && dims.size() == 1) name = base + dims[0];
      else if (is("matrix") && dims.size() == 2) name = base + dims[0] + "x" + dims[1];
      else return Unexpected();
    } else if (is("vector")) {
      name = "float4";
    } else if (is("matrix")) {
      name = "float4x4";
    }
    if ((is("texture") || is("sampler") || std::string_view(name).starts_with("sampler")) && Is("<")) {
      // texture<float4> / sampler<...>: template argument ignored
      while (!AtEnd() && !Accept(">")) Advance();
    }
    return true;
  }

  // ---- annotations, semantics ----
  bool Annotations(std::vector<Annotation>& out) {
    if (!Accept("<")) return true;
    while (!Is(">") && !AtEnd()) {
      Annotation a;
      std::string t;
      SourceLoc tl;
      Modifiers();
      if (!Type(t, tl)) return false;
      a.type = t;
      if (Peek().kind != TokenKind::Identifier) return Unexpected();
      a.loc = Peek().loc;
      a.name = Advance().text;
      if (!Expect("=")) return false;
      if (Is("{")) a.value = InitList();
      else a.value = Conditional();
      if (!a.value) return false;
      if (!Expect(";")) return false;
      out.push_back(std::move(a));
    }
    return Expect(">");
  }
  bool ColonSuffix(std::string& semantic, SourceLoc& semLoc, std::string* reg, SourceLoc* regLoc) {
    while (Accept(":")) {
      if (Is("register")) {
        Advance();
        if (!Expect("(")) return false;
        if (Peek().kind != TokenKind::Identifier) return Unexpected();
        if (regLoc) *regLoc = Peek().loc;
        std::string r = Advance().text;
        if (Accept(",")) r = Advance().text;  // register(ps, c0)
        if (reg) *reg = r;
        if (!Expect(")")) return false;
        continue;
      }
      if (Peek().kind != TokenKind::Identifier) return Unexpected();
      semLoc = Peek().loc;
      semantic = Advance().text;
    }
    return true;
  }

  // ---- top level ----
  bool TopLevelItem() {
    HandlePragmas();
    if (AtEnd()) return true;
    if (Accept(";")) return true;
    const Token& tok = Peek();
    if (tok.kind == TokenKind::Identifier &&
        (IEquals(tok.text, "technique") || std::string_view(tok.text) == "technique9" ||
         std::string_view(tok.text) == "technique10" || std::string_view(tok.text) == "technique11"))
      return TechniqueDecl();
    if (tok.Is("struct") && Peek(1).kind == TokenKind::Identifier && (Peek(2).Is("{"))) return StructDef();
    if (tok.Is("typedef")) return TypedefDecl();
    if (tok.Is("cbuffer") && Peek(1).kind == TokenKind::Identifier) return CBuffer();
    return DeclOrFunction();
  }

  // cbuffer Name [: register(b0)] { float4 a; float b; };  On SM1-3 (no constant buffers) fxc compiles the members
  // as globals of the constant table; the buffer's name and register are dropped.
  bool CBuffer() {
    Advance();
    Advance();
    std::string sem, reg;
    SourceLoc semLoc, regLoc;
    if (!ColonSuffix(sem, semLoc, &reg, &regLoc)) return false;
    if (!Expect("{")) return false;
    while (!Is("}") && !AtEnd()) {
      HandlePragmas();
      if (Accept(";")) continue;
      VarDecl base;
      base.mods = Modifiers();
      if (!Type(base.typeName, base.typeLoc)) return false;
      std::vector<VarDecl> decls;
      if (!Declarators(base, decls, true)) return false;
      for (auto& d : decls) {
        unit_.vars.push_back(std::move(d));
        unit_.order.push_back({TopKind::Var, unit_.vars.size() - 1});
      }
    }
    if (!Expect("}")) return false;
    Accept(";");
    return true;
  }

  // typedef [const] TYPE Name {, Name};  typedef struct [Tag] { ... } Name;  typedef float4 Quad[4];  An array
  // typedef keeps the token positions of its dimensions (its own, then those of the typedef it names); a
  // declaration of that type parses them again after its own (TypedefDims): `Quad q[2]` is float4 q[2][4].
  bool TypedefDecl() {
    Advance();
    Modifiers();
    Typedef td;
    if (Is("struct") && (Is("{", 1) || (Peek(1).kind == TokenKind::Identifier && Is("{", 2)))) {
      td.loc = Advance().loc;
      std::string tag = Is("{") ? fmt::format("$anon{}", anonCount_++) : Advance().text;
      if (!StructBody(tag, td.loc)) return false;
      td.typeName = tag;
    } else if (!Type(td.typeName, td.loc)) {
      return false;
    }
    std::vector<size_t> baseDims = typeDims_;
    do {
      if (Peek().kind != TokenKind::Identifier) return Unexpected();
      Typedef one = td;
      one.name = Advance().text;
      std::vector<size_t> dims;
      if (Is("[")) {
        dims.push_back(pos_);
        int first = -1;
        ExprPtr firstExpr;
        std::vector<ExprPtr> inner;
        if (!Dims(first, firstExpr, inner, false)) return false;
      }
      dims.insert(dims.end(), baseDims.begin(), baseDims.end());
      if (dims.empty()) typedefDims_.erase(one.name);
      else typedefDims_[one.name] = std::move(dims);
      typedefs_[one.name] = one.typeName;
      unit_.typedefs.push_back(one);
      unit_.order.push_back({TopKind::Typedef, unit_.typedefs.size() - 1});
    } while (Accept(","));
    return Expect(";");
  }

  bool StructDef() {
    Advance();
    SourceLoc loc = Peek().loc;
    std::string name = Advance().text;
    if (!StructBody(name, loc)) return false;
    Accept(";");
    return true;
  }
  // '{' fields '}' of struct `name`
  bool StructBody(const std::string& name, const SourceLoc& loc) {
    StructDecl s;
    s.loc = loc;
    s.name = name;
    structs_.insert(s.name);
    if (!Expect("{")) return false;
    while (!Is("}") && !AtEnd()) {
      VarDecl base;
      base.mods = Modifiers();
      if (!Type(base.typeName, base.typeLoc)) {
        Sync(false);
        continue;
      }
      const std::vector<size_t> fieldDims = typeDims_;
      do {
        VarDecl f;
        f.mods = base.mods;
        f.typeName = base.typeName;
        f.typeLoc = base.typeLoc;
        f.packRowMajor = rowMajor_;
        if (Peek().kind != TokenKind::Identifier) {
          Unexpected();
          break;
        }
        f.loc = Peek().loc;
        f.name = Advance().text;
        if (!Dims(f.arraySize, f.arraySizeExpr, f.innerDims, false)) break;
        if (!TypedefDims(fieldDims, f.arraySize, f.arraySizeExpr, f.innerDims)) break;
        if (!ColonSuffix(f.semantic, f.semLoc, nullptr, nullptr)) break;
        s.fields.push_back(std::move(f));
      } while (Accept(","));
      if (!Expect(";")) Sync(false);
    }
    if (!Expect("}")) return false;
    unit_.structs.push_back(std::move(s));
    unit_.order.push_back({TopKind::Struct, unit_.structs.size() - 1});
    return true;
  }

  bool StateAssignment(StateAssign& s) {
    if (Peek().kind != TokenKind::Identifier) return Unexpected();
    s.loc = Peek().loc;
    s.name = Advance().text;
    if (Accept("[")) {
      if (Peek().kind != TokenKind::IntLit) return Unexpected();
      s.index = int(std::strtol(Advance().text.c_str(), nullptr, 0));
      if (!Expect("]")) return false;
    }
    if (!Expect("=")) return false;
    if (Is("asm") && Peek(1).Is("{")) {  // an assembly shader: its tokens as text for the assembler
      Advance();
      Advance();
      s.isAsm = true;
      int depth = 1;
      while (!AtEnd()) {
        if (Is("{")) ++depth;
        if (Is("}") && --depth == 0) break;
        const Token& t = Advance();
        if (t.startOfLine && !s.asmText.empty()) s.asmText += '\n';
        else if (t.spaceBefore && !s.asmText.empty()) s.asmText += ' ';
        s.asmText += t.text;
      }
      if (!Expect("}")) return false;
      return Expect(";");
    }
    if (Is("compile")) {
      Advance();
      s.isCompile = true;
      if (Peek().kind != TokenKind::Identifier) return Unexpected();
      s.profileLoc = Peek().loc;
      s.profile = Advance().text;
      if (Peek().kind != TokenKind::Identifier) return Unexpected();
      s.funcLoc = Peek().loc;
      s.func = Advance().text;
      if (!Expect("(")) return false;
      if (!Is(")")) {
        do {
          auto e = Assignment();
          if (!e) return false;
          s.compileArgs.push_back(std::move(e));
        } while (Accept(","));
      }
      if (!Expect(")")) return false;
    } else if (Is("<") && Peek(1).kind == TokenKind::Identifier && Peek(2).Is(">")) {
      Advance();
      s.isRef = true;
      s.refName = Advance().text;
      Advance();
    } else if (Is("(") && Peek(1).kind == TokenKind::Identifier && Peek(2).Is(")")) {
      Advance();
      s.isRef = true;
      s.refName = Advance().text;
      Advance();
    } else if (Peek().kind == TokenKind::Identifier && Peek(1).Is(";") && IsTypeName(Peek())) {
      // A value name, also one spelled like a type (ColorArg1 = Texture: D3DTA_TEXTURE).
      s.value = Make(ExprKind::Ident, Peek().loc, Peek().text);
      Advance();
    } else {
      s.value = Is("{") ? InitList() : Assignment();
      if (!s.value) return false;
    }
    return Expect(";");
  }

  bool TechniqueDecl() {
    Technique tech;
    tech.loc = Advance().loc;
    if (Peek().kind == TokenKind::Identifier) tech.name = Advance().text;
    if (!Annotations(tech.annotations)) return false;
    if (!Expect("{")) return false;
    while (!Is("}") && !AtEnd()) {
      if (!(Peek().kind == TokenKind::Identifier && IEquals(Peek().text, "pass"))) {
        Unexpected();
        Sync(false);
        continue;
      }
      Pass p;
      p.loc = Advance().loc;
      if (Peek().kind == TokenKind::Identifier) p.name = Advance().text;
      if (!Annotations(p.annotations) || !Expect("{")) {
        Sync(false);
        continue;
      }
      while (!Is("}") && !AtEnd()) {
        StateAssign s;
        if (!StateAssignment(s)) {
          Sync(false);
          continue;
        }
        // "Passes ignore all but the last assignment" to one state.
        bool replaced = false;
        for (auto& old : p.states)
          if (old.index == s.index && old.name.size() == s.name.size() &&
              std::equal(old.name.begin(), old.name.end(), s.name.begin(),
                         [](char a, char b) { return std::tolower(a) == std::tolower(b); })) {
            old = std::move(s);
            replaced = true;
            break;
          }
        if (!replaced) p.states.push_back(std::move(s));
      }
      Expect("}");
      tech.passes.push_back(std::move(p));
    }
    if (!Expect("}")) return false;
    Accept(";");
    unit_.techniques.push_back(std::move(tech));
    unit_.order.push_back({TopKind::Technique, unit_.techniques.size() - 1});
    return true;
  }

  bool DeclOrFunction() {
    uint32_t mods = Modifiers();
    std::string typeName;
    SourceLoc typeLoc;
    if (!Type(typeName, typeLoc)) return false;
    if (Peek().kind != TokenKind::Identifier) return Unexpected();
    if (Is("(", 1)) return Function(mods, typeName, typeLoc);
    VarDecl base;
    base.mods = mods;
    base.typeName = typeName;
    base.typeLoc = typeLoc;
    std::vector<VarDecl> decls;
    if (!Declarators(base, decls, true)) return false;
    for (auto& d : decls) {
      unit_.vars.push_back(std::move(d));
      unit_.order.push_back({TopKind::Var, unit_.vars.size() - 1});
    }
    return true;
  }

  // Array dimensions: `[4]`, `[N * 2]` (a constant expression: sema evaluates it, X3058 there), `[2][3]` (the
  // first is `first`/`firstExpr`, the rest `inner`), `[]` (first = 0, when `allowEmpty`: sized by the initializer).
  bool Dims(int& first, ExprPtr& firstExpr, std::vector<ExprPtr>& inner, bool allowEmpty) {
    bool any = false;
    while (Accept("[")) {
      if (!any && allowEmpty && Is("]")) {
        first = 0;
      } else {
        auto size = Conditional();
        if (!size) return false;
        if (any) {
          inner.push_back(std::move(size));
        } else if (size->kind != ExprKind::IntLit) {
          first = 1;
          firstExpr = std::move(size);
        } else {
          first = int(std::clamp<long long>(size->ival, -1, INT_MAX));
          if (first < 0) first = 1, firstExpr = std::move(size);  // negative: X3058 from sema
        }
      }
      any = true;
      if (!Expect("]")) return false;
    }
    return true;
  }

  // The dimensions an array typedef adds after a declarator's own (`dims`: Type's typeDims_ for that declaration),
  // parsed again from their tokens.
  bool TypedefDims(const std::vector<size_t>& dims, int& first, ExprPtr& firstExpr, std::vector<ExprPtr>& inner) {
    for (size_t at : dims) {
      size_t save = pos_;
      pos_ = at;
      int f = -1;
      ExprPtr fe;
      std::vector<ExprPtr> in;
      bool ok = Dims(f, fe, in, false);
      pos_ = save;
      if (!ok) return false;
      if (first < 0) {
        first = f;
        firstExpr = std::move(fe);
      } else {
        if (!fe) {
          fe = Make(ExprKind::IntLit, t_[at].loc);
          fe->ival = f;
        }
        inner.push_back(std::move(fe));
      }
      for (auto& e : in) inner.push_back(std::move(e));
    }
    return true;
  }

  bool Declarators(const VarDecl& base, std::vector<VarDecl>& out, bool global) {
    const std::vector<size_t> tdDims = typeDims_;
    do {
      VarDecl d;
      d.mods = base.mods;
      d.typeName = base.typeName;
      d.typeLoc = base.typeLoc;
      d.packRowMajor = rowMajor_;
      if (Peek().kind != TokenKind::Identifier) return Unexpected();
      d.loc = Peek().loc;
      d.name = Advance().text;
      if (!Dims(d.arraySize, d.arraySizeExpr, d.innerDims, true)) return false;
      if (!TypedefDims(tdDims, d.arraySize, d.arraySizeExpr, d.innerDims)) return false;
      if (!ColonSuffix(d.semantic, d.semLoc, &d.reg, &d.regLoc)) return false;
      if (global && !Annotations(d.annotations)) return false;
      if (Accept("=")) {
        if (Is("sampler_state") && Is("{", 1)) {
          Advance();
          Advance();
          d.samplerState = true;
          while (!Is("}") && !AtEnd()) {
            StateAssign s;
            if (!StateAssignment(s)) {
              Sync(false);
              continue;
            }
            d.states.push_back(std::move(s));
          }
          if (!Expect("}")) return false;
        } else if (Is("{")) {
          d.init = InitList();
          if (!d.init) return false;
        } else {
          d.init = Assignment();
          if (!d.init) return false;
        }
      }
      out.push_back(std::move(d));
    } while (Accept(","));
    return Expect(";");
  }

  bool Function(uint32_t mods, const std::string& retType, SourceLoc retLoc) {
    (void)mods;
    FuncDecl f;
    f.retType = retType;
    f.retLoc = retLoc;
    f.loc = Peek().loc;
    f.name = Advance().text;
    Expect("(");
    if (!Is(")") && !(Is("void") && Is(")", 1))) {
      do {
        Param p;
        p.mods = Modifiers();
        p.packRowMajor = rowMajor_;
        if (!Type(p.typeName, p.typeLoc)) return false;
        const std::vector<size_t> paramDims = typeDims_;
        if (Peek().kind != TokenKind::Identifier) return Unexpected();
        p.loc = Peek().loc;
        p.name = Advance().text;
        auto literalDims = [&]() {
          while (Accept("[")) {
            if (Peek().kind != TokenKind::IntLit) return Unexpected();
            auto dim = Make(ExprKind::IntLit, Peek().loc);
            dim->ival = std::clamp<long long>(std::strtoll(Advance().text.c_str(), nullptr, 0), 1, 1 << 20);
            if (p.arraySize < 0) p.arraySize = int(dim->ival);
            else p.innerDims.push_back(std::move(dim));
            if (!Expect("]")) return false;
          }
          return true;
        };
        if (!literalDims()) return false;
        for (size_t at : paramDims) {  // a parameter of an array typedef's type: its literal dimensions
          size_t save = pos_;
          pos_ = at;
          bool ok = literalDims();
          pos_ = save;
          if (!ok) return false;
        }
        if (!ColonSuffix(p.semantic, p.semLoc, nullptr, nullptr)) return false;
        if (Accept("=")) {
          p.defaultValue = Conditional();
          if (!p.defaultValue) return false;
        }
        f.params.push_back(std::move(p));
      } while (Accept(","));
    } else if (Is("void")) {
      Advance();
    }
    if (!Expect(")")) return false;
    if (!ColonSuffix(f.semantic, f.semLoc, nullptr, nullptr)) return false;
    if (Accept(";")) {
      unit_.funcs.push_back(std::move(f));
      unit_.order.push_back({TopKind::Func, unit_.funcs.size() - 1});
      return true;
    }
    if (!Is("{")) return Unexpected();
    f.body = Block();
    unit_.funcs.push_back(std::move(f));
    unit_.order.push_back({TopKind::Func, unit_.funcs.size() - 1});
    return true;
  }

  // ---- statements ----
  StmtPtr Block() {
    auto s = std::make_unique<Stmt>();
    s->kind = StmtKind::Block;
    s->loc = Peek().loc;
    Expect("{");
    while (!Is("}") && !AtEnd()) {
      if (diags_.TooMany()) break;
      size_t before = pos_;
      auto st = Statement();
      if (st) s->body.push_back(std::move(st));
      else Sync(false);
      if (pos_ == before) ++pos_;
    }
    Expect("}");
    reported_ = false;
    return s;
  }

  bool StartsDecl() const {
    size_t k = 0;
    while (IsModifier(Peek(k))) ++k;
    if (Peek(k).Is("struct")) return true;
    if (!IsTypeName(Peek(k))) return false;
    // `float4(1,2,3,4);` is an expression; `float4 x` and `vector<float,3> x` are declarations
    return Peek(k + 1).kind == TokenKind::Identifier || Peek(k + 1).Is("<");
  }

  StmtPtr Statement() {
    Nest nest(*this, stmtDepth_, kMaxStmtNesting, "statements");
    if (!nest.ok) return nullptr;
    HandlePragmas();
    if (Is("{")) return Block();
    auto s = std::make_unique<Stmt>();  // reused by DeclStatement / ExprStatement: one node per statement
    s->loc = Peek().loc;
    if (Accept(";")) return s;
    if (Is("return")) {
      Advance();
      s->kind = StmtKind::Return;
      if (!Is(";")) {
        s->expr = Expression();
        if (!s->expr) return nullptr;
      }
      if (!Expect(";")) return nullptr;
      return s;
    }
    if (Is("if")) {
      Advance();
      s->kind = StmtKind::If;
      if (!Expect("(")) return nullptr;
      s->expr = Expression();
      if (!s->expr || !Expect(")")) return nullptr;
      auto then = Statement();
      if (!then) return nullptr;
      s->body.push_back(std::move(then));
      if (Accept("else")) {
        auto els = Statement();
        if (!els) return nullptr;
        s->body.push_back(std::move(els));
      }
      return s;
    }
    if (Is("switch")) return Switch(std::move(s));
    if (Is("while")) {
      Advance();
      s->kind = StmtKind::While;
      if (!Expect("(")) return nullptr;
      s->expr = Expression();
      if (!s->expr || !Expect(")")) return nullptr;
      Breakable loop(*this, false);
      auto body = Statement();
      if (!body) return nullptr;
      s->body.push_back(std::move(body));
      return s;
    }
    if (Is("do")) {
      Advance();
      s->kind = StmtKind::Do;
      Breakable loop(*this, false);
      auto body = Statement();
      if (!body) return nullptr;
      s->body.push_back(std::move(body));
      if (!Expect("while") || !Expect("(")) return nullptr;
      s->expr = Expression();
      if (!s->expr || !Expect(")") || !Expect(";")) return nullptr;
      return s;
    }
    if (Is("for")) {
      Advance();
      s->kind = StmtKind::For;
      if (!Expect("(")) return nullptr;
      if (!Is(";")) {
        s->init = StartsDecl() ? DeclStatement() : ExprStatement();
        if (!s->init) return nullptr;
      } else {
        Advance();
      }
      if (!Is(";")) {
        s->expr = Expression();
        if (!s->expr) return nullptr;
      }
      if (!Expect(";")) return nullptr;
      if (!Is(")")) {
        s->step = Expression();
        if (!s->step) return nullptr;
      }
      if (!Expect(")")) return nullptr;
      Breakable loop(*this, false);
      auto body = Statement();
      if (!body) return nullptr;
      s->body.push_back(std::move(body));
      return s;
    }
    if (Is("break") || Is("continue") || Is("discard")) {
      s->kind = Is("break") ? StmtKind::Break : Is("continue") ? StmtKind::Continue : StmtKind::Discard;
      // fxc checks this where it reads the statement, so a break or continue in code that never runs (`if (false)
      // continue;`) is an error too: break needs an enclosing loop or switch, continue an enclosing loop
      const bool inLoop = std::find(breakables_.begin(), breakables_.end(), false) != breakables_.end();
      if ((s->kind == StmtKind::Break && breakables_.empty()) || (s->kind == StmtKind::Continue && !inLoop))
        diags_.Error(s->loc, 3518, fmt::format("{} must be inside a loop", s->kind == StmtKind::Break ? "break" : "continue"));
      Advance();
      if (!Expect(";")) return nullptr;
      return s;
    }
    if (Peek().Is("[")) {  // attributes like [unroll], [unroll(4)], [loop], [branch], [flatten]
      SourceLoc attrLoc = Peek().loc;
      Advance();
      std::string attr;
      int arg = -1;
      if (!AtEnd() && Peek().kind == TokenKind::Identifier) {
        for (char c : Peek().text) attr += char(std::tolower(static_cast<unsigned char>(c)));
        Advance();
        if (Accept("(")) {
          if (!AtEnd() && Peek().kind == TokenKind::IntLit) arg = int(std::min(std::strtol(Peek().text.c_str(), nullptr, 0), 1L << 20));
          while (!AtEnd() && !Accept(")")) Advance();
        }
      }
      while (!AtEnd() && !Accept("]")) Advance();
      auto inner = Statement();
      // fxc's X3524 for attributes that exclude each other (the text DXC's tests and ReShade FX quote)
      auto excludes = [](const std::string& x, const std::string& y) {
        return (x == "unroll" && (y == "loop" || y == "fastopt")) || (x == "branch" && y == "flatten");
      };
      if (inner && !inner->attr.empty() && (excludes(attr, inner->attr) || excludes(inner->attr, attr)))
        diags_.Error(attrLoc, 3524, fmt::format("can't use {} and {} attributes together",
                                                attr == "unroll" || attr == "flatten" ? inner->attr : attr,
                                                attr == "unroll" || attr == "flatten" ? attr : inner->attr));
      if (inner && inner->attr.empty()) {
        inner->attr = attr;
        inner->attrArg = arg;
        inner->attrLoc = attrLoc;
      }
      return inner;
    }
    if (StartsDecl()) return DeclStatement(std::move(s));
    return ExprStatement(std::move(s));
  }

  // The statements a break leaves, innermost last: true for a switch, false for a loop.
  struct Breakable {
    Parser& p;
    Breakable(Parser& parser, bool isSwitch) : p(parser) { p.breakables_.push_back(isSwitch); }
    ~Breakable() { p.breakables_.pop_back(); }
  };
  // switch (sel) { case 1: case 2: A; break; default: B; }: the sections are read here and lowered to ifs (or a
  // loop that runs once) by parse_detail::LowerSwitch (switch_lower.cpp, where the forms are described). An
  // attribute on the switch ([branch], [flatten], [forcecase], [call]) is dropped.
  StmtPtr Switch(StmtPtr s) {
    SourceLoc loc = Advance().loc;
    if (!Expect("(")) return nullptr;
    auto sel = Expression();
    if (!sel || !Expect(")")) return nullptr;
    if (!Expect("{")) return nullptr;
    std::vector<parse_detail::SwitchSection> sections;
    bool haveDefault = false;
    {
      Breakable sw(*this, true);
      while (!Is("}") && !AtEnd()) {
        if (Is("case") || Is("default")) {
          if (sections.empty() || !sections.back().body.empty()) sections.emplace_back().loc = Peek().loc;
          if (Is("default")) {
            if (haveDefault) {
              diags_.Error(Peek().loc, 3000, "syntax error: more than one default label in a switch");
              return nullptr;
            }
            Advance();
            haveDefault = sections.back().isDefault = true;
          } else {
            Advance();
            auto v = Conditional();
            if (!v) return nullptr;
            sections.back().values.push_back(std::move(v));
          }
          if (!Expect(":")) return nullptr;
          continue;
        }
        if (sections.empty()) return Unexpected(), nullptr;
        auto st = Statement();
        if (!st) return nullptr;
        sections.back().body.push_back(std::move(st));
      }
    }
    if (!Expect("}")) return nullptr;
    parse_detail::SwitchParts parts;
    parts.selector = std::move(sel);
    parts.sections = std::move(sections);
    parts.haveDefault = haveDefault;
    parts.loc = loc;
    parts.id = switchCount_++;
    return parse_detail::LowerSwitch(std::move(parts), std::move(s));
  }

  // `s`: a fresh node at the statement's first token (Statement's), or null to make one here.
  StmtPtr DeclStatement(StmtPtr s = nullptr) {
    if (!s) s = std::make_unique<Stmt>();
    s->kind = StmtKind::Decl;
    s->loc = Peek().loc;
    VarDecl base;
    base.mods = Modifiers();
    if (!Type(base.typeName, base.typeLoc)) return nullptr;
    if (!Declarators(base, s->decls, false)) return nullptr;
    return s;
  }

  StmtPtr ExprStatement(StmtPtr s = nullptr) {
    if (!s) s = std::make_unique<Stmt>();
    s->kind = StmtKind::Expr;
    s->loc = Peek().loc;
    s->expr = Expression();
    if (!s->expr || !Expect(";")) return nullptr;
    return s;
  }

  // ---- expressions ----
  ExprPtr Make(ExprKind k, SourceLoc loc, std::string op = {}) { return ast::MakeExpr(k, std::move(loc), std::move(op)); }
  static SourceLoc Span(SourceLoc a, const SourceLoc& b) {
    if (a.line == b.line && a.file == b.file && b.endCol > a.endCol) a.endCol = b.endCol;
    return a;
  }
  ExprPtr InitList() {
    Nest nest(*this, exprDepth_, kMaxNesting, "initializer list");
    if (!nest.ok) return nullptr;
    auto e = Make(ExprKind::InitList, Peek().loc);
    Expect("{");
    while (!Is("}") && !AtEnd()) {
      auto el = Is("{") ? InitList() : Assignment();
      if (!el) return nullptr;
      Add(*e, std::move(el));
      if (!Accept(",")) break;
    }
    e->loc = Span(e->loc, Peek().loc);
    if (!Expect("}")) return nullptr;
    return e;
  }
  ExprPtr Expression() {
    auto e = Assignment();
    while (e && Is(",")) {
      auto loc = Advance().loc;
      auto rhs = Assignment();
      if (!rhs) return nullptr;
      auto c = Make(ExprKind::Binary, loc, ",");
      Add(*c, std::move(e));
      Add(*c, std::move(rhs));
      e = std::move(c);
    }
    return e;
  }
  ExprPtr Assignment() {
    Nest nest(*this, exprDepth_, kMaxNesting, "expression");
    if (!nest.ok) return nullptr;
    auto lhs = Conditional();
    if (!lhs) return nullptr;
    static const char* kOps[] = {"=", "+=", "-=", "*=", "/=", "%=", "&=", "|=", "^=", "<<=", ">>="};
    // Every assignment operator is a punctuator ending in '=': anything else is no assignment.
    const Token& next = Peek();
    if (next.kind != TokenKind::Punct || next.text.empty() || next.text.back() != '=') return lhs;
    for (const char* op : kOps) {
      if (Is(op)) {
        SourceLoc loc = Advance().loc;
        auto rhs = Assignment();
        if (!rhs) return nullptr;
        auto e = Make(ExprKind::Assign, Span(lhs->loc, rhs->loc), op);
        (void)loc;
        Add(*e, std::move(lhs));
        Add(*e, std::move(rhs));
        return e;
      }
    }
    return lhs;
  }
  ExprPtr Conditional() {
    auto c = Binary(0);
    if (!c || !Is("?")) return c;
    SourceLoc loc = Advance().loc;
    auto a = Assignment();
    if (!a || !Expect(":")) return nullptr;
    auto b = Conditional();
    if (!b) return nullptr;
    auto e = Make(ExprKind::Ternary, Span(c->loc, b->loc));
    (void)loc;
    Add(*e, std::move(c));
    Add(*e, std::move(a));
    Add(*e, std::move(b));
    return e;
  }
  static int Prec(const Token& tok) {
    if (tok.kind != TokenKind::Punct || tok.text.empty() || tok.text.size() > 2) return -1;
    switch (tok.text[0]) {  // the first characters of the table's operators
      case '|': case '&': case '^': case '=': case '!': case '<': case '>': case '+': case '-': case '*': case '/':
      case '%': break;
      default: return -1;
    }
    static const std::pair<const char*, int> kTable[] = {{"||", 1}, {"&&", 2}, {"|", 3},  {"^", 4},  {"&", 5},
                                                         {"==", 6}, {"!=", 6}, {"<", 7},  {">", 7},  {"<=", 7},
                                                         {">=", 7}, {"<<", 8}, {">>", 8}, {"+", 9},  {"-", 9},
                                                         {"*", 10}, {"/", 10}, {"%", 10}};
    for (auto& [o, p] : kTable)
      if (tok.Is(o)) return p;
    return -1;
  }
  ExprPtr Binary(int minPrec) {
    auto lhs = Unary();
    while (lhs) {
      int p = Prec(Peek());
      if (p < 0 || p < minPrec) break;
      const Token& op = Advance();  // the token list outlives the parse: no copy
      auto rhs = Binary(p + 1);
      if (!rhs) return nullptr;
      auto e = Make(ExprKind::Binary, Span(lhs->loc, rhs->loc), op.text);
      Add(*e, std::move(lhs));
      Add(*e, std::move(rhs));
      lhs = std::move(e);
    }
    return lhs;
  }
  ExprPtr Unary() {
    const Token& tok = Peek();
    // Prefix operators and casts recurse here (parentheses are counted in Assignment).
    std::optional<Nest> nest;
    if (tok.Is("-") || tok.Is("+") || tok.Is("!") || tok.Is("~") || tok.Is("++") || tok.Is("--")) {
      nest.emplace(*this, exprDepth_, kMaxNesting, "expression");
      if (!nest->ok) return nullptr;
    }
    if (tok.Is("-") || tok.Is("+") || tok.Is("!") || tok.Is("~")) {
      SourceLoc loc = Advance().loc;
      auto operand = Unary();
      if (!operand) return nullptr;
      auto e = Make(ExprKind::Unary, Span(loc, operand->loc), tok.text);
      Add(*e, std::move(operand));
      return e;
    }
    if (tok.Is("++") || tok.Is("--")) {
      std::string op = tok.text;
      SourceLoc loc = Advance().loc;
      auto operand = Unary();
      if (!operand) return nullptr;
      auto e = Make(ExprKind::PreIncDec, Span(loc, operand->loc), op);
      Add(*e, std::move(operand));
      return e;
    }
    // cast: '(' type ')' unary
    if (tok.Is("(")) {
      size_t k = 1;
      while (IsModifier(Peek(k))) ++k;
      if (IsTypeName(Peek(k)) && (Peek(k + 1).Is(")") || Peek(k + 1).Is("<") || Peek(k + 1).Is("["))) {
        nest.emplace(*this, exprDepth_, kMaxNesting, "expression");
        if (!nest->ok) return nullptr;
        SourceLoc loc = Advance().loc;
        Modifiers();
        std::string typeName;
        SourceLoc typeLoc;
        if (!Type(typeName, typeLoc)) return nullptr;
        long long arrayLen = 0;
        if (Accept("[")) {  // (float[3]) v: an array cast
          if (Peek().kind != TokenKind::IntLit) return Unexpected(), nullptr;
          arrayLen = std::strtoll(Advance().text.c_str(), nullptr, 0);
          if (arrayLen < 1 || arrayLen > (1 << 20)) arrayLen = -1;  // X3058 from sema
          if (!Expect("]")) return nullptr;
        }
        if (!Expect(")")) return nullptr;
        auto operand = Unary();
        if (!operand) return nullptr;
        auto e = Make(ExprKind::Cast, Span(loc, operand->loc), typeName);
        e->ival = arrayLen;
        Add(*e, std::move(operand));
        return e;
      }
    }
    return Postfix();
  }
  ExprPtr Postfix() {
    auto e = Primary();
    while (e) {
      if (Is(".")) {
        Advance();
        if (Peek().kind != TokenKind::Identifier) return Unexpected(), nullptr;
        const Token& m = Advance();
        auto x = Make(ExprKind::Member, Span(e->loc, m.loc), m.text);
        Add(*x, std::move(e));
        e = std::move(x);
      } else if (Is("[")) {
        Advance();
        auto idx = Expression();
        if (!idx) return nullptr;
        SourceLoc close = Peek().loc;
        if (!Expect("]")) return nullptr;
        auto x = Make(ExprKind::Index, Span(e->loc, close));
        Add(*x, std::move(e));
        Add(*x, std::move(idx));
        e = std::move(x);
      } else if (Is("++") || Is("--")) {
        const Token& op = Advance();
        auto x = Make(ExprKind::PostIncDec, Span(e->loc, op.loc), op.text);
        Add(*x, std::move(e));
        e = std::move(x);
      } else {
        break;
      }
    }
    return e;
  }
  bool Args(Expr& call) {
    Expect("(");
    if (!Is(")")) {
      do {
        auto a = Assignment();
        if (!a) return false;
        Add(call, std::move(a));
      } while (Accept(","));
    }
    call.loc = Span(call.loc, Peek().loc);
    return Expect(")");
  }
  ExprPtr Primary() {
    const Token& tok = Peek();
    switch (tok.kind) {
      case TokenKind::IntLit: {
        Advance();
        auto e = Make(ExprKind::IntLit, tok.loc);
        e->ival = std::strtoll(tok.text.c_str(), nullptr, 0);
        return e;
      }
      case TokenKind::FloatLit: {
        Advance();
        auto e = Make(ExprKind::FloatLit, tok.loc);
        e->fval = std::strtod(tok.text.c_str(), nullptr);
        e->halfLit = !tok.text.empty() && (tok.text.back() == 'h' || tok.text.back() == 'H');
        return e;
      }
      case TokenKind::String: {
        Advance();
        auto e = Make(ExprKind::StringLit, tok.loc, tok.text);
        return e;
      }
      case TokenKind::Identifier: {
        if (const std::string_view t = tok.text; t == "true" || t == "false") {
          Advance();
          auto e = Make(ExprKind::BoolLit, tok.loc);
          e->ival = t == "true";
          return e;
        }
        if (IsTypeName(tok)) {
          std::string typeName;
          SourceLoc loc;
          if (!Type(typeName, loc)) return nullptr;
          if (!Is("(")) return Unexpected(), nullptr;
          auto e = Make(ExprKind::Construct, tok.loc, typeName);
          if (!Args(*e)) return nullptr;
          return e;
        }
        Advance();
        if (Is("(")) {
          auto e = Make(ExprKind::Call, tok.loc, tok.text);
          if (!Args(*e)) return nullptr;
          return e;
        }
        return Make(ExprKind::Ident, tok.loc, tok.text);
      }
      case TokenKind::Punct:
        if (tok.Is("(")) {
          Advance();
          auto e = Expression();
          if (!e || !Expect(")")) return nullptr;
          return e;
        }
        break;
      default: break;
    }
    Unexpected();
    return nullptr;
  }

  const std::vector<Token>& t_;
  DiagEngine& diags_;
  size_t pos_ = 0;
  bool reported_ = false;
  bool stopped_ = false;  // a limit was crossed: no more diagnostics, no more parsing
  int exprDepth_ = 0, stmtDepth_ = 0;
  bool rowMajor_ = false;
  std::vector<bool> breakables_;
  int switchCount_ = 0, anonCount_ = 0;
  std::set<std::string> structs_;
  std::map<std::string, std::string> typedefs_;
  std::map<std::string, std::vector<size_t>> typedefDims_;  // array typedefs: where their dimensions' tokens start
  std::vector<size_t> typeDims_;  // the last Type()'s typedef dimensions (empty: not an array typedef)
  TranslationUnit unit_;
};

}  // namespace

TranslationUnit Parse(const std::vector<Token>& tokens, DiagEngine& diags) {
  Parser p(tokens, diags);
  return p.Run();
}

}  // namespace hlslc
