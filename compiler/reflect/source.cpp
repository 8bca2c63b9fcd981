// Reflection of HLSL / .fx source: the parameters, samplers and techniques from the syntax tree, the shaders'
// constant tables, inputs and outputs from compiling them.
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <climits>
#include <cstdlib>
#include <map>

#include "compiler/parse/parser.h"
#include "compiler/pp/preprocessor.h"
#include "compiler/reflect/reflect.h"
#include "compiler/sema/types.h"

namespace hlslc::reflect {

namespace {

// float4 a[2][3]: 6 elements, as the constant table counts them (literal dimensions only: a constant-expression
// inner dimension counts as 1 here)
int AllElements(const ast::VarDecl& v) {
  long long n = v.arraySize;
  if (n <= 0) return v.arraySize;
  for (const auto& d : v.innerDims)
    if (d && d->kind == ast::ExprKind::IntLit && d->ival > 0) n = std::min<long long>(n * d->ival, INT_MAX);
  return int(n);
}

bool IEquals(const std::string& a, const char* b) {
  size_t n = std::char_traits<char>::length(b);
  if (a.size() != n) return false;
  for (size_t i = 0; i < n; ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i]))) return false;
  return true;
}

std::string Lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// A float literal in shortest form that still reads as a float (1.0 stays "1.0": "1 / 4" would be integer division).
std::string FloatText(double d) {
  std::string s = fmt::format("{}", d);
  if (s.find_first_of(".eEin") == std::string::npos) s += ".0";
  return s;
}

// An expression as text (normalised: single spaces around binary operators, numbers in shortest form).
std::string ExprText(const ast::Expr& e, int depth = 0) {
  if (depth > 64) return "...";
  auto arg = [&](size_t i) { return i < e.args.size() && e.args[i] ? ExprText(*e.args[i], depth + 1) : std::string(); };
  auto list = [&](size_t from) {
    std::string s;
    for (size_t i = from; i < e.args.size(); ++i) s += (i > from ? ", " : "") + arg(i);
    return s;
  };
  switch (e.kind) {
    case ast::ExprKind::IntLit: return fmt::format("{}", e.ival);
    case ast::ExprKind::FloatLit: return FloatText(e.fval) + (e.halfLit ? "h" : "");
    case ast::ExprKind::BoolLit: return e.ival ? "true" : "false";
    case ast::ExprKind::StringLit: return e.op;
    case ast::ExprKind::Ident: return e.op;
    case ast::ExprKind::Unary: return e.op + arg(0);
    case ast::ExprKind::Binary:
    case ast::ExprKind::Assign: return arg(0) + " " + e.op + " " + arg(1);
    case ast::ExprKind::Ternary: return arg(0) + " ? " + arg(1) + " : " + arg(2);
    case ast::ExprKind::Call:
    case ast::ExprKind::Construct: return e.op + "(" + list(0) + ")";
    case ast::ExprKind::Cast: return "(" + e.op + ")" + arg(0);
    case ast::ExprKind::Member: return arg(0) + "." + e.op;
    case ast::ExprKind::Index: return arg(0) + "[" + arg(1) + "]";
    case ast::ExprKind::InitList: return "{" + list(0) + "}";
    case ast::ExprKind::PreIncDec: return e.op + arg(0);
    case ast::ExprKind::PostIncDec: return arg(0) + e.op;
  }
  return "";
}


struct Context {
  const ast::TranslationUnit& unit;
  bool rowMajorDefault;
  std::map<std::string, std::string> typedefs;
  std::map<std::string, const ast::StructDecl*> structs;
  // Members described so far: a struct that contains itself (struct A { A x, y; };) would otherwise grow
  // exponentially with the depth; past the budget members are left out (and a note says so).
  mutable size_t members = 0;
  static constexpr size_t kMaxMembers = 65536;
  mutable std::vector<std::string> open;  // the structs being described (outermost first)
  mutable bool selfContained = false;

  std::string Resolve(std::string name) const {
    for (int i = 0; i < 16; ++i) {
      auto it = typedefs.find(name);
      if (it == typedefs.end()) break;
      name = it->second;
    }
    if (name.rfind("struct ", 0) == 0) name = name.substr(7);
    return name;
  }

  // The D3DX description of a declared type.
  Type Describe(const std::string& declared, uint32_t mods, bool packRowMajor, int arraySize, int depth) const {
    Type t;
    t.name = declared;
    t.elements = arraySize > 0 ? arraySize : 0;
    std::string name = Resolve(declared);
    auto st = structs.find(name);
    if (st != structs.end()) {
      t.cls = "struct";
      t.type = "void";
      t.columns = 0;
      // A struct inside itself (invalid HLSL the parser accepts) is described without members.
      if (depth >= isa::kMaxTypeDepth || std::find(open.begin(), open.end(), name) != open.end()) {
        selfContained = true;
        return t;
      }
      open.push_back(name);
      for (const ast::VarDecl& f : st->second->fields) {
        if (++members > kMaxMembers) break;
        Member m;
        m.name = f.name;
        m.semantic = f.semantic;
        m.type = Describe(f.typeName, f.mods, f.packRowMajor, AllElements(f), depth + 1);
        // Saturating: float4 a[2000000000] inside a struct must not overflow an int.
        long long n = (long long)t.columns + (long long)m.type.rows * m.type.columns * std::max(1, m.type.elements);
        t.columns = int(std::min<long long>(n, INT_MAX));
        t.members.push_back(std::move(m));
      }
      open.pop_back();
      return t;
    }
    sema::Type s = sema::BuiltinType(name);
    t.rows = s.rows;
    t.columns = s.cols;
    switch (s.base) {
      case sema::Base::Bool: t.type = "bool"; break;
      case sema::Base::Int:
      case sema::Base::Uint: t.type = "int"; break;
      case sema::Base::Half:
      case sema::Base::Float:
      case sema::Base::Double: t.type = "float"; break;
      case sema::Base::String: t.type = "string"; break;
      case sema::Base::Texture:
      case sema::Base::Sampler: {
        std::string l = Lower(name);
        t.type = l == "samplerstate" ? "sampler" : l;  // texture2D -> texture2d, samplerCUBE -> samplercube
        break;
      }
      default: t.type = "unsupported"; break;
    }
    switch (s.cls) {
      case sema::Class::Scalar: t.cls = "scalar"; break;
      case sema::Class::Vector: t.cls = "vector"; break;
      case sema::Class::Matrix: {
        bool rowMajor = (mods & ast::kRowMajor) || (!(mods & ast::kColumnMajor) && (packRowMajor || rowMajorDefault));
        t.cls = rowMajor ? "matrix_rows" : "matrix_columns";
        break;
      }
      case sema::Class::Object: t.cls = "object"; break;
      default: t.cls = "unsupported"; break;
    }
    return t;
  }
};

// An annotation or default value, typed by its declared type and its form.
Value MakeValue(const Type& t, const ast::Expr& e) {
  Value v;
  if (e.kind == ast::ExprKind::StringLit) {
    v.kind = Value::Kind::String;
    v.text = StringValue(e.op);
    return v;
  }
  std::vector<double> nums;
  if (!ast::FlattenLiterals(e, nums, 4096) || nums.empty()) {
    v.kind = Value::Kind::Expression;
    v.text = ExprText(e);
    return v;
  }
  bool single = t.elements == 0 && t.rows * t.columns == 1 && t.cls != "struct";
  if (single && nums.size() == 1) {
    if (t.type == "bool") {
      v.kind = Value::Kind::Bool;
      v.boolean = nums[0] != 0;
    } else {
      v.kind = Value::Kind::Number;
      v.number = nums[0];
    }
    return v;
  }
  v.kind = Value::Kind::Vector;
  v.vector = std::move(nums);
  return v;
}

std::vector<Annotation> Annotations(const Context& cx, const std::vector<ast::Annotation>& in) {
  std::vector<Annotation> out;
  for (const ast::Annotation& a : in) {
    if (!a.value) continue;
    Type t = cx.Describe(a.type, 0, false, -1, 0);
    out.push_back({a.name, a.type, MakeValue(t, *a.value)});
  }
  return out;
}

State MakeState(const ast::StateAssign& s) {
  State st;
  st.name = s.name;
  st.index = s.index;
  if (s.isCompile) {
    std::string args;
    for (size_t i = 0; i < s.compileArgs.size(); ++i)
      args += (i ? ", " : "") + (s.compileArgs[i] ? ExprText(*s.compileArgs[i]) : std::string());
    st.value = fmt::format("compile {} {}({})", s.profile, s.func, args);
  } else if (s.isAsm) {
    st.value = "asm { ... }";
  } else if (s.isRef) {
    st.value = "<" + s.refName + ">";
  } else if (s.value) {
    st.value = ExprText(*s.value);
  }
  return st;
}

std::vector<std::string> ModifierNames(uint32_t mods) {
  static constexpr std::pair<uint32_t, const char*> kNames[] = {
      {ast::kStatic, "static"},   {ast::kConst, "const"},        {ast::kUniform, "uniform"},
      {ast::kExtern, "extern"},   {ast::kShared, "shared"},      {ast::kVolatile, "volatile"},
      {ast::kRowMajor, "row_major"}, {ast::kColumnMajor, "column_major"}};
  std::vector<std::string> out;
  for (auto [bit, name] : kNames)
    if (mods & bit) out.push_back(name);
  return out;
}

// register(c4) / register(s0) as written: the range it starts (the count from the shaders, else 0).
std::optional<RegisterRange> ExplicitRegister(const std::string& reg) {
  if (reg.size() < 2 || !std::isdigit(static_cast<unsigned char>(reg[1]))) return std::nullopt;
  RegisterRange r;
  switch (std::tolower(static_cast<unsigned char>(reg[0]))) {
    case 'c': r.set = "float4"; break;
    case 'i': r.set = "int4"; break;
    case 'b': r.set = "bool"; break;
    case 's': r.set = "sampler"; break;
    default: return std::nullopt;
  }
  r.index = int(std::min(std::strtol(reg.c_str() + 1, nullptr, 10), 65535L));
  return r;
}

Shader FromCompiled(const driver::ShaderResult& sr, std::string& error) {
  isa::DecodeError de;
  auto prog = isa::Decode(sr.tokens, de);
  if (!prog) {
    error = fmt::format("internal error: the compiled {} does not decode: {}", sr.entry, de.message);
    return {};
  }
  std::string tableError;
  auto table = isa::ReadConstantTable(*prog, tableError);
  if (!tableError.empty()) error = "internal error: " + tableError;
  Shader s = DescribeProgram(*prog, table);
  s.entry = sr.entry;
  s.tokens = sr.tokens;
  return s;
}

}  // namespace

// A string literal token's text without its quotes, with \" \\ \n \t unescaped.
std::string StringValue(const std::string& tok) {
  std::string s = tok;
  if (s.size() >= 2 && s.front() == '"' && s.back() == '"') s = s.substr(1, s.size() - 2);
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '\\' && i + 1 < s.size()) {
      char n = s[++i];
      out += n == 'n' ? '\n' : n == 't' ? '\t' : n;
    } else {
      out += s[i];
    }
  }
  return out;
}


std::optional<Reflection> FromSource(const std::string& source, const Options& options, SourceManager& sm,
                                     DiagEngine& diags) {
  driver::CompileOptions co = options.compile;
  // The syntax tree, parsed on the side: its diagnostics are reported once, by the compilation below.
  SourceManager psm;
  DiagEngine pdiags(psm);
  PreprocessOptions ppo;
  ppo.includeDirs = co.includeDirs;
  ppo.defines = co.defines;
  ppo.readFile = co.readFile;
  Preprocessor pp(psm, pdiags, ppo);
  std::vector<Token> tokens = pp.Run(co.file, source);
  ast::TranslationUnit unit;
  if (!pdiags.HasErrors()) unit = Parse(tokens, pdiags);
  bool parsed = !pdiags.HasErrors();

  Reflection r;
  r.file = co.file;
  co.entry = options.entry;
  if (!options.target.empty()) {
    co.target = options.target;
    r.kind = options.target.rfind("fx_", 0) == 0 ? "effect" : "shader";
  } else if (!parsed || !unit.techniques.empty()) {
    co.target = "fx_2_0";
    r.kind = "effect";
  } else {
    r.kind = "source";
  }
  driver::CompileResult compiled;
  if (r.kind != "source" || !parsed) {
    compiled = driver::Compile(source, co, sm, diags);
    if (!compiled.ok) return std::nullopt;
  } else {
    // Parameters only: the warnings of the preprocessor and parser are still the user's (reported once, here).
    Preprocessor upp(sm, diags, ppo);
    std::vector<Token> utokens = upp.Run(co.file, source);
    if (!diags.HasErrors()) Parse(utokens, diags);
    r.notes.push_back("no technique and no /T: only the parameters are reflected (give /E entry /T profile for a shader)");
  }
  if (!parsed) return std::nullopt;

  Context cx{unit, co.rowMajor, {}, {}};
  for (const ast::Typedef& td : unit.typedefs) cx.typedefs[td.name] = td.typeName;
  for (const ast::StructDecl& sd : unit.structs) cx.structs[sd.name] = &sd;

  // Shaders first: parameters take the register the shaders agree on.
  std::string error;
  size_t next = 0;
  for (const ast::Technique& t : unit.techniques) {
    Technique tech;
    tech.name = t.name;
    tech.annotations = Annotations(cx, t.annotations);
    for (const ast::Pass& p : t.passes) {
      Pass pass;
      pass.name = p.name;
      pass.annotations = Annotations(cx, p.annotations);
      for (const ast::StateAssign& s : p.states) {
        State st = MakeState(s);
        if (s.isCompile && r.kind == "effect" && next < compiled.shaders.size() &&
            compiled.shaders[next].technique == t.name && compiled.shaders[next].pass == p.name &&
            compiled.shaders[next].state == s.name) {
          Shader sh = FromCompiled(compiled.shaders[next++], error);
          for (const auto& a : s.compileArgs) sh.arguments.push_back(a ? ExprText(*a) : "");
          st.shader = int(pass.shaders.size());
          pass.shaders.push_back(std::move(sh));
        }
        pass.states.push_back(std::move(st));
      }
      tech.passes.push_back(std::move(pass));
    }
    r.techniques.push_back(std::move(tech));
  }
  if (r.kind == "shader")
    for (const driver::ShaderResult& sr : compiled.shaders) r.shaders.push_back(FromCompiled(sr, error));
  if (!error.empty()) {
    diags.Error(SourceLoc{}, 8000, error);
    return std::nullopt;
  }

  std::vector<const Shader*> all;
  for (const Technique& t : r.techniques)
    for (const Pass& p : t.passes)
      for (const Shader& s : p.shaders) all.push_back(&s);
  for (const Shader& s : r.shaders) all.push_back(&s);

  bool truncatedNote = false, selfNote = false;
  for (const ast::VarDecl& v : unit.vars) {
    if (v.mods & ast::kStatic) continue;  // not a parameter: the application cannot set it
    Parameter prm;
    prm.name = v.name;
    prm.type = cx.Describe(v.typeName, v.mods, v.packRowMajor, AllElements(v), 0);
    prm.semantic = v.semantic;
    prm.modifiers = ModifierNames(v.mods);
    prm.annotations = Annotations(cx, v.annotations);
    if (v.init) prm.defaultValue = MakeValue(prm.type, *v.init);
    // The binding: every shader that uses the parameter gives it the same registers, or there is none.
    std::optional<RegisterRange> agreed;
    bool differ = false;
    for (const Shader* s : all)
      for (const Constant& c : s->constants) {
        if (c.name != v.name) continue;
        if (!agreed) agreed = c.reg;
        else if (agreed->set != c.reg.set || agreed->index != c.reg.index || agreed->count != c.reg.count) differ = true;
      }
    if (auto expl = ExplicitRegister(v.reg)) {
      if (agreed && agreed->set == expl->set && agreed->index == expl->index) expl->count = agreed->count;
      prm.reg = expl;
    } else if (agreed && !differ) {
      prm.reg = agreed;
    }
    bool isSampler = v.samplerState || prm.type.type.rfind("sampler", 0) == 0;
    std::string samplerType = prm.type.type;
    r.parameters.push_back(std::move(prm));
    if (cx.members > Context::kMaxMembers && !truncatedNote) {
      r.notes.push_back(fmt::format("struct members beyond the first {} are left out", Context::kMaxMembers));
      truncatedNote = true;
    }
    if (cx.selfContained && !selfNote) {
      r.notes.push_back("a struct contains itself (or structs nest deeper than 16 levels): the inner one is "
                        "described without members");
      selfNote = true;
    }
    if (isSampler) {
      Sampler smp;
      smp.name = v.name;
      smp.type = samplerType;
      for (const ast::StateAssign& s : v.states) {
        State st = MakeState(s);
        if (s.isRef && IEquals(s.name, "texture")) smp.texture = s.refName;
        smp.states.push_back(std::move(st));
      }
      r.samplers.push_back(std::move(smp));
    }
  }
  return r;
}

}  // namespace hlslc::reflect
