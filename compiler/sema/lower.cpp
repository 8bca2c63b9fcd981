// Lowering, part 1: the entry point's signature, declarations, statements, conversions and inlined calls.
#include <fmt/format.h>
#include <functional>

#include <algorithm>
#include <cctype>
#include <climits>
#include <cmath>
#include <cstring>
#include <tuple>

#include "compiler/sema/lowerer.h"

namespace hlslc::sema {

using ast::ExprKind;
using ast::StmtKind;

static ir::Uniform::Kind SamplerKind(const Type& t) {
  return t.samplerDim == 4   ? ir::Uniform::Kind::SamplerCube
         : t.samplerDim == 3 ? ir::Uniform::Kind::Sampler3D
         : t.samplerDim == 1 ? ir::Uniform::Kind::Sampler1D
                             : ir::Uniform::Kind::Sampler2D;
}

int RegistersFor(const Type& t, bool rowMajor) {
  switch (t.cls) {
    case Class::Scalar:
    case Class::Vector:
    case Class::Object: return 1;
    case Class::Matrix: return rowMajor ? t.rows : t.cols;
    case Class::Array: return t.arrayLen * (t.elem ? RegistersFor(*t.elem, rowMajor) : 1);
    case Class::Struct: {
      int n = 0;
      // a sampler member takes no float register: it is in the sampler part (ir::Uniform::samplerMembers)
      for (const Field& f : t.st->fields)
        if (Innermost(f.type).cls != Class::Object) n += RegistersFor(f.type, f.major < 0 ? rowMajor : f.major == 1);
      return n;
    }
    default: return 0;
  }
}

Lowerer::Lowerer(const ast::TranslationUnit& unit, const EntryRequest& req, DiagEngine& diags)
    : unit_(unit), req_(req), diags_(diags) {
  func_.stage = req.stage;
  func_.name = req.name;
}

void Lowerer::NotSupported(const SourceLoc& loc, const std::string& what) {
  diags_.Error(loc, 9001, fmt::format("not supported by hlslc: {}", what));
}

Type Lowerer::ResolveType(const std::string& name, const SourceLoc& loc, bool rowMajorDefault, uint32_t mods) {
  (void)rowMajorDefault;
  (void)mods;
  Type t = BuiltinType(name);
  if (!t.IsError()) return t;
  auto it = structByName_.find(name);
  if (it != structByName_.end()) {
    Type s = Type::Make(Class::Struct, Base::Struct, 1, 1);
    s.st = it->second;
    return s;
  }
  diags_.Error(loc, 3000, fmt::format("unrecognized identifier '{}'", name));
  return Type::Error();
}

namespace {

std::string Upper(std::string s) {
  for (char& c : s) c = char(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

// "TEXCOORD1" -> ("TEXCOORD", 1)
std::pair<std::string, int> SplitSemantic(const std::string& sem) {
  std::string u = Upper(sem);
  size_t i = u.size();
  while (i > 0 && std::isdigit(static_cast<unsigned char>(u[i - 1]))) --i;
  int index = i < u.size() ? std::atoi(u.c_str() + i) : 0;
  std::string name = u.substr(0, i);
  if (name == "SV_POSITION") name = "POSITION";
  if (name == "SV_TARGET") name = "COLOR";
  if (name == "SV_DEPTH") name = "DEPTH";
  return {name, index};
}

bool ValidSemantic(isa::ShaderType stage, int major, bool input, const std::string& name, int index) {
  static const char* kUsages[] = {"POSITION", "BLENDWEIGHT", "BLENDINDICES", "NORMAL", "PSIZE", "TEXCOORD", "TANGENT",
                                  "BINORMAL", "TESSFACTOR", "POSITIONT", "COLOR", "FOG", "DEPTH", "SAMPLE"};
  bool known = std::find_if(std::begin(kUsages), std::end(kUsages), [&](const char* u) { return name == u; }) !=
               std::end(kUsages);
  if (stage == isa::ShaderType::Vertex) {
    if (input || major >= 3) return known && index < 16;
    if (name == "POSITION" || name == "PSIZE" || name == "FOG") return index == 0;
    if (name == "COLOR") return index < 2;
    if (name == "TEXCOORD") return index < 8;
    return false;
  }
  if (input) {
    if (major >= 3) return (known && index < 16) || name == "VPOS" || name == "VFACE";
    if (name == "COLOR") return index < 2;
    if (name == "TEXCOORD") return index < 8;
    return false;
  }
  if (name == "COLOR") return index < 4;
  if (name == "DEPTH") return index == 0;
  return false;
}

}  // namespace

std::optional<ir::Function> Lowerer::Run() {
  // Structs first: they may be referenced by anything after them.
  for (const ast::StructDecl& sd : unit_.structs) {
    if (structByName_.count(sd.name)) {
      diags_.Error(sd.loc, 3003, fmt::format("redefinition of '{}'", sd.name));
      continue;
    }
    StructInfo& info = structs_.emplace_back();
    info.name = sd.name;
    for (const ast::VarDecl& fd : sd.fields) {
      Field f;
      f.name = fd.name;
      f.type = DeclType(fd);
      f.major = (fd.mods & ast::kRowMajor) ? 1 : (fd.mods & ast::kColumnMajor) ? 0 : fd.packRowMajor ? 1 : -1;
      f.semantic = fd.semantic;
      f.offset = info.components;
      for (const Field& other : info.fields)
        if (other.name == f.name) diags_.Error(fd.loc, 3003, fmt::format("redefinition of '{}'", f.name));
      info.components += f.type.Components();
      info.fields.push_back(f);
    }
    structByName_[sd.name] = &info;
  }
  globals_.reserve(unit_.vars.size());
  for (const ast::VarDecl& v : unit_.vars) {
    auto [it, inserted] = globals_.emplace(v.name, &v);
    if (!inserted) diags_.Error(v.loc, 3003, fmt::format("redefinition of '{}'", v.name));
  }
  for (const ast::FuncDecl& f : unit_.funcs) funcsByName_[f.name].push_back(&f);
  // Entry point: the last definition with a body.
  const ast::FuncDecl* entry = nullptr;
  if (auto it = funcsByName_.find(req_.name); it != funcsByName_.end())
    for (const ast::FuncDecl* f : it->second)
      if (f->body) entry = f;
  if (!entry) {
    diags_.Error(req_.requestLoc, 3501, fmt::format("'{}': entrypoint not found", req_.name));
    return std::nullopt;
  }
  if (diags_.HasErrors()) return std::nullopt;

  scopes_.emplace_back();
  // Static globals are variables of the shader, initialised once at the top.
  for (const ast::VarDecl& v : unit_.vars) {
    if (!(v.mods & ast::kStatic)) continue;
    Type t = DeclType(v);
    if (t.IsError()) continue;
    Var var;
    var.type = t;
    var.isConst = v.mods & ast::kConst;
    if (v.init) {
      Val init = InitializerFor(*v.init, t, v.loc);
      var.comps = init.IsError() ? Splat(ConstVal(0, v.loc), t).comps : init.comps;
    } else {
      Val zero = Splat(ConstVal(0, v.loc), t);
      var.comps = zero.comps;
    }
    Declared(var, v.name, INT_MAX);
    statics_[v.name] = var;
  }

  auto addSignature = [&](bool input, const std::string& semantic, const SourceLoc& semLoc, const Type& t,
                          const SourceLoc& loc, const std::string& owner) -> int {
    if (semantic.empty()) {
      diags_.Error(loc, input ? 3502 : 3503,
                   input ? fmt::format("'{}': input parameter '{}' missing semantics", req_.name, owner)
                         : fmt::format("'{}': function return value missing semantics", req_.name));
      return -1;
    }
    if (!t.IsNumeric() || t.Components() > 4) {
      NotSupported(loc, fmt::format("'{}' of type '{}' as a shader {}", owner, t.Name(), input ? "input" : "output"));
      return -1;
    }
    // TEXCOORD0_centroid, COLOR0_pp (in any case): the suffixes are modifiers of the pixel shader input's dcl
    std::string sem = semantic;
    bool centroid = false, partial = false;
    for (bool more = true; more;) {
      std::string u = Upper(sem);
      more = false;
      if (u.size() > 9 && u.compare(u.size() - 9, 9, "_CENTROID") == 0) sem.resize(sem.size() - 9), centroid = more = true;
      else if (u.size() > 3 && u.compare(u.size() - 3, 3, "_PP") == 0) sem.resize(sem.size() - 3), partial = more = true;
    }
    auto [name, index] = SplitSemantic(sem);
    // fxc ignores a POSITION input of a pixel shader below ps_3_0 that the shader never reads (the vertex
    // shader's output struct reused as the pixel shader's input); reading it is X4502 (driver.cpp). The other
    // vertex-shader-only outputs of such a struct, FOG and PSIZE, are treated the same way (by analogy: the
    // vs_1_1 structs of the time carry a FOG member that their ps_1_x/ps_2_0 shader never reads).
    const bool ignorable = input && req_.stage == isa::ShaderType::Pixel && req_.shaderMajor < 3 &&
                           (name == "POSITION" || name == "FOG" || name == "PSIZE");
    if (!ignorable && !ValidSemantic(req_.stage, req_.shaderMajor, input, name, index)) {
      diags_.Error(semLoc, 4502, fmt::format("invalid {} {} semantic '{}'", req_.profile, input ? "input" : "output", semantic));
      return -1;
    }
    auto& list = input ? func_.inputs : func_.outputs;
    for (const ir::Signature& s : list)
      if (s.semantic == name && s.index == index) {
        diags_.Error(semLoc, 4502, fmt::format("{} semantic '{}' used more than once", input ? "input" : "output", semantic));
        return -1;
      }
    list.push_back({name, index, uint8_t(t.Components()), semLoc, ignorable});
    if (input && req_.stage == isa::ShaderType::Pixel) list.back().centroid = centroid, list.back().partial = partial;
    return int(list.size() - 1);
  };

  struct OutBinding {
    std::string param;
    Type type;
    std::vector<std::pair<int, int>> slices;  // (output index, component offset)
  };
  std::vector<OutBinding> outParams;
  Type entryRet = ResolveType(entry->retType, entry->retLoc, false, 0);
  size_t uniformArg = 0;
  for (const ast::Param& p : entry->params) {
    Type t = ResolveType(p.typeName, p.typeLoc, p.packRowMajor, p.mods);
    if (t.IsError()) continue;
    Var var;
    var.type = t;
    if (p.mods & ast::kUniform) {
      if (req_.uniformArgs && uniformArg < req_.uniformArgs->size()) {
        Val v = Convert(Expr(*(*req_.uniformArgs)[uniformArg++]), t, p.loc, false);
        var.comps = v.comps;
        var.isConst = true;
      } else {
        // a constant of the table named "$name", as fxc names it
        UniformDecl u{"$" + p.name, p.typeName, p.mods, p.packRowMajor, {}, {}, p.loc};
        Type ut = p.arraySize > 0 ? WithDims(t, p.arraySize, p.innerDims) : t;
        if (ut.IsError()) continue;
        Val v = UniformValue(u, ut, p.loc);
        if (v.IsError()) continue;
        var.type = ut;
        var.comps = v.comps;
        var.object = v.object;
        var.isConst = true;
      }
      Declared(var, p.name, 0);
      scopes_.back()[p.name] = var;
      continue;
    }
    bool isOut = p.mods & ast::kOut;
    bool isIn = !isOut || (p.mods & ast::kIn);
    OutBinding ob{p.name, t, {}};
    auto bind = [&](const std::string& sem, const SourceLoc& semLoc, const Type& ft, int offset, const std::string& owner) {
      if (isIn) {
        int idx = addSignature(true, sem, semLoc, ft, p.loc, owner);
        if (idx >= 0) {
          ir::Inst in;
          in.op = ir::Op::Input;
          in.width = 4;
          in.param = idx;
          in.loc = p.loc;
          ir::ValueId id = b_.Add(in);
          for (int k = 0; k < ft.Components(); ++k) var.comps[size_t(offset + k)] = {id, uint8_t(k)};
        }
      }
      if (isOut) {
        int idx = addSignature(false, sem, semLoc, ft, p.loc, owner);
        if (idx >= 0) ob.slices.push_back({idx, offset});
      }
    };
    Val zero = Splat(ConstVal(0, p.loc), t);
    var.comps = zero.comps;
    if (t.cls == Class::Struct) {
      for (const Field& f : t.st->fields) {
        const ast::StructDecl* sd = nullptr;
        for (const auto& s : unit_.structs)
          if (s.name == t.st->name) sd = &s;
        SourceLoc semLoc = p.loc;
        if (sd)
          for (const auto& fd : sd->fields)
            if (fd.name == f.name) semLoc = fd.semLoc.Valid() ? fd.semLoc : fd.loc;
        if (f.type.cls == Class::Array && Innermost(f.type).IsNumeric()) {
          // a member float2 t[2][2] : TEXCOORD0 takes TEXCOORD0..3, element by element (row by row)
          const Type& et = Innermost(f.type);
          auto [semName, semIndex] = SplitSemantic(f.semantic);
          for (int k = 0; k < Elements(f.type); ++k)
            bind(f.semantic.empty() ? f.semantic : fmt::format("{}{}", semName, semIndex + k), semLoc, et,
                 f.offset + k * et.Components(), fmt::format("{}.{}[{}]", p.name, f.name, k));
          continue;
        }
        bind(f.semantic, semLoc, f.type, f.offset, p.name + "." + f.name);
      }
    } else if (p.arraySize > 0) {
      // float4 t[4] : TEXCOORD0 is TEXCOORD0..TEXCOORD3, one register per element; float2 t[2][2] : TEXCOORD0 is
      // TEXCOORD0..3, row by row (t[0][0], t[0][1], t[1][0], t[1][1])
      Type arr = WithDims(t, p.arraySize, p.innerDims);
      if (arr.IsError()) continue;
      var.type = arr;
      var.comps = Splat(ConstVal(0, p.loc), arr).comps;
      ob.type = arr;
      auto [semName, semIndex] = SplitSemantic(p.semantic);
      int inner = Elements(arr) / p.arraySize;
      for (int k = 0; k < Elements(arr); ++k)
        bind(fmt::format("{}{}", semName, semIndex + k), p.semLoc.Valid() ? p.semLoc : p.loc, t, k * t.Components(),
             p.innerDims.empty() ? fmt::format("{}[{}]", p.name, k)
                                 : fmt::format("{}[{}][{}]", p.name, k / inner, k % inner));
    } else {
      bind(p.semantic, p.semLoc.Valid() ? p.semLoc : p.loc, t, 0, p.name);
    }
    Declared(var, p.name, 0);
    scopes_.back()[p.name] = var;
    if (isOut) outParams.push_back(std::move(ob));
  }

  BeginFrame(entryRet, entry->loc);
  Statement(*entry->body);
  Frame frame = EndFrame(entry->name, entry->loc);

  auto emitOutput = [&](int idx, const std::vector<Comp>& comps, const SourceLoc& loc) {
    ir::ValueId v = MaterializeComps(comps, loc);
    ir::Inst out;
    out.op = ir::Op::Output;
    out.width = uint8_t(comps.size());
    out.args = {v};
    out.param = idx;
    out.loc = loc;
    func_.insts.push_back(out);
  };
  const Type& rt = frame.retType;
  if (rt.cls != Class::Void && !rt.IsError()) {
    if (frame.returned && !frame.ret.IsError()) {
      if (rt.cls == Class::Struct) {
        const ast::StructDecl* sd = nullptr;
        for (const auto& s : unit_.structs)
          if (s.name == rt.st->name) sd = &s;
        for (const Field& f : rt.st->fields) {
          SourceLoc semLoc = entry->loc;
          if (sd)
            for (const auto& fd : sd->fields)
              if (fd.name == f.name) semLoc = fd.semLoc.Valid() ? fd.semLoc : fd.loc;
          if (f.type.cls == Class::Array && Innermost(f.type).IsNumeric() && !f.semantic.empty()) {
            // an array member: one output a element, the semantic's index counting up (row by row)
            const Type& et = Innermost(f.type);
            auto [semName, semIndex] = SplitSemantic(f.semantic);
            for (int k = 0; k < Elements(f.type); ++k) {
              int idx = addSignature(false, fmt::format("{}{}", semName, semIndex + k), semLoc, et, semLoc,
                                     fmt::format("{}[{}]", f.name, k));
              if (idx < 0) continue;
              auto first = frame.ret.comps.begin() + f.offset + k * et.Components();
              emitOutput(idx, std::vector<Comp>(first, first + et.Components()), semLoc);
            }
            continue;
          }
          int idx = addSignature(false, f.semantic, semLoc, f.type, semLoc, f.name);
          if (idx < 0) continue;
          std::vector<Comp> comps(frame.ret.comps.begin() + f.offset,
                                  frame.ret.comps.begin() + f.offset + f.type.Components());
          emitOutput(idx, comps, semLoc);
        }
      } else {
        int idx = addSignature(false, entry->semantic, entry->semLoc.Valid() ? entry->semLoc : entry->loc, rt,
                               entry->loc, entry->name);
        if (idx >= 0) emitOutput(idx, frame.ret.comps, entry->semLoc.Valid() ? entry->semLoc : entry->loc);
      }
    }
  }
  for (const OutBinding& ob : outParams) {
    Var* var = Lookup(ob.param);
    if (!var) continue;
    for (auto [idx, offset] : ob.slices) {
      int w = func_.outputs[size_t(idx)].width;
      std::vector<Comp> comps(var->comps.begin() + offset, var->comps.begin() + offset + w);
      emitOutput(idx, comps, func_.outputs[size_t(idx)].loc);
    }
  }
  if (diags_.HasErrors()) return std::nullopt;
  return std::move(func_);
}

int Lowerer::ArraySize(const ast::VarDecl& d) {
  if (!d.arraySizeExpr) return d.arraySize;
  // a constant expression over literals and static const scalars
  Val v = Expr(*d.arraySizeExpr);
  if (v.IsError()) return 1;
  auto k = ConstScalar(v);
  if (!k || !v.type.IsNumeric() || *k != std::floor(*k) || *k < 1 || *k > 65536) {
    diags_.Error(d.arraySizeExpr->loc, 3058, "array dimensions must be literal scalar expressions");
    return 1;
  }
  return int(*k);
}

Type Lowerer::DeclType(const ast::VarDecl& d) {
  Type t = ResolveType(d.typeName, d.typeLoc, d.packRowMajor, d.mods);
  int size = ArraySize(d);
  if (t.IsError() || size <= 0) return t;
  return WithDims(t, size, d.innerDims);
}

// elem[first][inner...]: float a[2][3] is an array of 2 arrays of 3 floats (the inner dimensions are constant
// expressions too, X3058).
Type Lowerer::WithDims(Type elem, int first, const std::vector<ast::ExprPtr>& inner) {
  for (auto it = inner.rbegin(); it != inner.rend(); ++it) {
    Val v = Expr(**it);
    auto k = v.IsError() ? std::optional<float>{} : ConstScalar(v);
    if (v.IsError()) return Type::Error();
    if (!k || !v.type.IsNumeric() || *k != std::floor(*k) || *k < 1 || *k > 65536) {
      diags_.Error((*it)->loc, 3058, "array dimensions must be literal scalar expressions");
      return Type::Error();
    }
    elem = ArrayOf(elem, int(*k));
  }
  return ArrayOf(elem, first);
}

Type ArrayOf(const Type& elem, int n) {
  Type arr = Type::Make(Class::Array, elem.base, 1, 1);
  arr.arrayLen = n;
  arr.elem = std::make_shared<Type>(elem);
  return arr;
}

int Elements(const Type& t) {
  int n = 1;
  for (const Type* x = &t; x->cls == Class::Array && x->elem; x = x->elem.get()) n *= x->arrayLen;
  return n;
}

const Type& Innermost(const Type& t) { return t.cls == Class::Array && t.elem ? Innermost(*t.elem) : t; }

Var* Lowerer::Lookup(const std::string& name) {
  for (auto it = scopes_.rbegin(); it != scopes_.rend(); ++it) {
    if (it->empty()) continue;  // the scopes of nested guards and branches are mostly empty
    auto f = it->find(name);
    if (f != it->end()) return &f->second;
  }
  auto s = statics_.find(name);
  if (s != statics_.end()) return &s->second;
  return nullptr;
}

bool Lowerer::GlobalVal(const std::string& name, const SourceLoc& loc, Val& out) {
  auto it = globals_.find(name);
  if (it == globals_.end()) return false;
  const ast::VarDecl& d = *it->second;
  Type t = DeclType(d);
  if (t.IsError()) {
    out = Error();
    return true;
  }
  UniformDecl u{name, d.typeName, d.mods, d.packRowMajor, d.reg, d.regLoc, d.loc};
  out = UniformValue(u, t, loc);
  return true;
}

Val Lowerer::UniformValue(const UniformDecl& d, const Type& t, const SourceLoc& loc) {
  const std::string& name = d.name;
  bool rowMajor = (d.mods & ast::kRowMajor) || (!(d.mods & ast::kColumnMajor) && (d.packRowMajor || req_.rowMajorDefault));
  auto idxIt = uniformIndex_.find(name);
  int index;
  if (idxIt == uniformIndex_.end()) {
    ir::Uniform u;
    u.name = name;
    u.typeText = d.typeText;
    u.loc = d.loc;
    u.rowMajor = rowMajor;
    // float4 a[2][3] is a constant of 6 elements (the table has one dimension)
    const Type& et = Innermost(t);
    u.elements = Elements(t);
    u.rows = et.rows;
    u.cols = et.cols;
    switch (et.cls) {
      case Class::Scalar: u.cls = ir::Uniform::Class::Scalar; break;
      case Class::Vector: u.cls = ir::Uniform::Class::Vector; break;
      case Class::Matrix: u.cls = rowMajor ? ir::Uniform::Class::MatrixRows : ir::Uniform::Class::MatrixColumns; break;
      case Class::Object: u.cls = ir::Uniform::Class::Object; break;
      default: u.cls = ir::Uniform::Class::Struct; break;
    }
    if (et.cls == Class::Struct) {
      // struct Light { float3 pos; float4 color; }; Light L;  each member starts a register (the table's Columns
      // of a struct: its number of values). int and bool members are values in the float registers (the table
      // types them INT / BOOL); a struct member has its own members. A sampler member takes no float register:
      // the struct's sampler members are a second uniform of the same name in the sampler registers (below).
      bool ok = true;
      std::vector<ir::Uniform::SamplerMember> samplers;
      int inArray = 0;  // members of an array member's struct: a sampler there would be one per element
      std::function<int(const StructInfo&, std::vector<ir::Uniform::Member>&, bool)> members =
          [&](const StructInfo& st, std::vector<ir::Uniform::Member>& out, bool rows) {
            const ast::StructDecl* sd = nullptr;
            for (const auto& s : unit_.structs)
              if (s.name == st.name) sd = &s;
            int values = 0;
            for (const Field& fl : st.fields) {
              const Type& ft = Innermost(fl.type);
              ir::Uniform::Member m;
              m.name = fl.name;
              m.elements = Elements(fl.type);
              if (sd)
                for (const auto& fd : sd->fields)
                  if (fd.name == fl.name) m.typeText = fd.typeName;
              bool memberRows = fl.major < 0 ? rows : fl.major == 1;
              if (ft.cls == Class::Struct && ft.st) {
                m.cls = ir::Uniform::Class::Struct;
                m.type = 0;
                m.rows = 1;
                inArray += m.elements > 1;
                m.cols = members(*ft.st, m.members, memberRows);
                inArray -= m.elements > 1;
                values += m.cols * m.elements;
                out.push_back(std::move(m));
                continue;
              }
              if (ft.cls == Class::Object && ft.base == Base::Sampler && fl.type.cls != Class::Array &&
                  t.cls != Class::Array && inArray == 0) {
                ir::Uniform::SamplerMember sm;
                sm.kind = SamplerKind(ft);
                sm.typeText = m.typeText.empty() ? ft.Name() : m.typeText;
                samplers.push_back(sm);
                m.cls = ir::Uniform::Class::Object;
                m.type = sm.kind == ir::Uniform::Kind::SamplerCube ? 14
                         : sm.kind == ir::Uniform::Kind::Sampler3D ? 13
                         : sm.kind == ir::Uniform::Kind::Sampler1D ? 11
                         : sm.kind == ir::Uniform::Kind::Sampler   ? 10
                                                                   : 12;
                m.rows = m.cols = 1;
                values += 1;  // the type's Columns count it as one component, as vkd3d's writer does
                out.push_back(std::move(m));
                continue;
              }
              if (!ft.IsNumeric()) {
                NotSupported(loc, fmt::format("struct uniform '{}' with the member '{}' of type '{}'{}", name, fl.name,
                                              fl.type.Name(), ft.cls == Class::Object && ft.base == Base::Sampler
                                                                  ? " (a sampler array, or in an array of structs)"
                                                                  : ""));
                ok = false;
                continue;
              }
              m.rows = ft.rows;
              m.cols = ft.cols;
              m.type = ft.base == Base::Bool ? 1 : (ft.base == Base::Int || ft.base == Base::Uint) ? 2 : 3;
              m.cls = ft.cls == Class::Scalar   ? ir::Uniform::Class::Scalar
                      : ft.cls == Class::Vector ? ir::Uniform::Class::Vector
                      : memberRows              ? ir::Uniform::Class::MatrixRows
                                                : ir::Uniform::Class::MatrixColumns;
              values += ft.rows * ft.cols * m.elements;
              out.push_back(std::move(m));
            }
            return values;
          };
      u.cols = members(*et.st, u.members, rowMajor);
      if (!ok) return Error();
      u.rows = 1;
      u.kind = ir::Uniform::Kind::Float;
      if (!samplers.empty() && req_.shaderMajor < 2) {
        NotSupported(loc, fmt::format("struct uniform '{}' with sampler members in {}", name, req_.profile));
        return Error();
      }
      u.samplerMembers = std::move(samplers);
    }
    if (et.cls == Class::Object) {
      if (et.base != Base::Sampler) {
        NotSupported(loc, fmt::format("'{}' of type '{}' used as a value", name, et.Name()));
        return Error();
      }
      u.kind = SamplerKind(et);
    } else if (et.cls != Class::Struct) {
      u.kind = et.base == Base::Bool ? ir::Uniform::Kind::Bool
               : (et.base == Base::Int || et.base == Base::Uint) ? ir::Uniform::Kind::Int
                                                                  : ir::Uniform::Kind::Float;
    }
    u.regCount = RegistersFor(t, rowMajor);
    char regKind = 0;
    if (!d.reg.empty()) {
      char kind = char(std::tolower(static_cast<unsigned char>(d.reg[0])));
      int n = std::atoi(d.reg.c_str() + 1);
      bool ok = d.reg.size() > 1 && std::isdigit(static_cast<unsigned char>(d.reg[1]));
      if (!ok || (kind != 'c' && kind != 's' && kind != 'i' && kind != 'b'))
        diags_.Error(d.regLoc, 3530, fmt::format("invalid register specification '{}'", d.reg));
      else
        u.explicitReg = n, regKind = kind;
    }
    // A struct's sampler members: the uniform after it (samplerMembers set there, cleared here), the numeric
    // part keeps register(c#), the sampler part register(s#).
    ir::Uniform su;
    if (!u.samplerMembers.empty()) {
      su = u;
      su.kind = u.samplerMembers[0].kind;
      su.regCount = int(u.samplerMembers.size());
      su.explicitReg = regKind == 's' ? u.explicitReg : -1;
      u.samplerMembers.clear();
      if (regKind == 's') u.explicitReg = -1;
    }
    func_.uniforms.push_back(u);
    index = int(func_.uniforms.size() - 1);
    uniformIndex_[name] = index;
    if (!su.samplerMembers.empty()) func_.uniforms.push_back(std::move(su));
  } else {
    index = idxIt->second;
  }
  Val v;
  v.type = t;
  v.type.isConst = true;
  if (t.cls == Class::Object) {
    v.object = index;
    return v;
  }
  // a struct with sampler members carries its sampler part in Val::object (Member adds the member's index)
  if (size_t(index + 1) < func_.uniforms.size() && !func_.uniforms[size_t(index + 1)].samplerMembers.empty() &&
      func_.uniforms[size_t(index + 1)].name == name)
    v.object = index + 1;
  auto reg = [&](int r) {
    auto key = std::make_pair(index, r);
    auto f = uniformRegs_.find(key);
    if (f != uniformRegs_.end()) return f->second;
    ir::Inst in;
    in.op = ir::Op::Uniform;
    in.width = 4;
    in.param = index;
    in.param2 = r;
    in.loc = loc;
    ir::ValueId id = b_.Add(in);
    uniformRegs_[key] = id;
    return id;
  };
  // The components in value order, each from its register: arrays element by element, struct members one after
  // the other, a matrix by rows (its registers are rows or columns).
  struct Layout {
    const std::function<ir::ValueId(int)>& reg;
    std::vector<Comp>& out;
    void Put(const Type& ty, int base, bool rowMajor) {
      if (ty.cls == Class::Array && ty.elem) {
        int stride = RegistersFor(*ty.elem, rowMajor);
        for (int e = 0; e < ty.arrayLen; ++e) Put(*ty.elem, base + e * stride, rowMajor);
      } else if (ty.cls == Class::Struct && ty.st) {
        for (const Field& fl : ty.st->fields) {
          if (Innermost(fl.type).cls == Class::Object) continue;  // no components, no float register
          bool rows = fl.major < 0 ? rowMajor : fl.major == 1;
          Put(fl.type, base, rows);
          base += RegistersFor(fl.type, rows);
        }
      } else if (ty.cls == Class::Matrix) {
        for (int r = 0; r < ty.rows; ++r)
          for (int c = 0; c < ty.cols; ++c)
            out.push_back(rowMajor ? Comp{reg(base + r), uint8_t(c)} : Comp{reg(base + c), uint8_t(r)});
      } else {
        for (int c = 0; c < ty.Components(); ++c) out.push_back({reg(base), uint8_t(c)});
      }
    }
  };
  const std::function<ir::ValueId(int)> regFn = reg;
  Layout{regFn, v.comps}.Put(t, 0, rowMajor);
  return v;
}

void Lowerer::DeclareLocal(const ast::VarDecl& d) {
  if (d.arraySize == 0 && !d.arraySizeExpr) {
    diags_.Error(d.loc, 3074, "implicit array missing initial value");
    return;
  }
  Type t = DeclType(d);
  if (t.IsError()) return;
  if (scopes_.back().count(d.name)) {
    diags_.Error(d.loc, 3003, fmt::format("redefinition of '{}'", d.name));
    return;
  }
  Var var;
  var.type = t;
  var.isConst = d.mods & ast::kConst;
  if (d.init) {
    Val init = InitializerFor(*d.init, t, d.loc);
    if (init.IsError()) {
      var.comps = Splat(ConstVal(0, d.loc), t).comps;
    } else {
      var.comps = init.comps;
      var.object = init.object;
    }
  } else {
    // Uninitialised locals read as 0 (fxc warns X4000 and uses an undefined value; 0 is deterministic).
    var.comps = Splat(ConstVal(0, d.loc), t).comps;
  }
  Declared(var, d.name, int(scopes_.size()) - 1);
  scopes_.back()[d.name] = std::move(var);
}

std::vector<Comp> Lowerer::Flatten(const ast::Expr& e, bool& error) {
  std::vector<Comp> out;
  if (e.kind == ExprKind::InitList) {
    for (const auto& a : e.args) {
      auto part = Flatten(*a, error);
      out.insert(out.end(), part.begin(), part.end());
    }
    return out;
  }
  Val v = Expr(e);
  if (v.IsError()) error = true;
  return v.comps;
}

Val Lowerer::InitializerFor(const ast::Expr& init, const Type& t, const SourceLoc& loc) {
  if (init.kind == ExprKind::InitList) {
    bool error = false;
    std::vector<Comp> comps = Flatten(init, error);
    if (error) return Error();
    if (int(comps.size()) != t.Components()) {
      diags_.Error(init.loc, 3017, fmt::format("initializer does not match type: '{}' needs {} values, {} given",
                                               t.Name(), t.Components(), comps.size()));
      return Error();
    }
    Val v;
    v.type = t;
    v.comps = std::move(comps);
    return v;
  }
  Val v = Expr(init);
  if (v.IsError()) return v;
  return Convert(v, t, loc, false);
}

Val Lowerer::Trunc(const Val& v, const SourceLoc& loc) {
  // toward zero: sign(x) * floor(|x|), floor(a) = a - frc(a); constants fold exactly
  bool allConst = true;
  for (const Comp& c : v.comps) allConst = allConst && func_.insts[c.id].op == ir::Op::Const;
  if (allConst) {
    Val r = v;
    for (Comp& c : r.comps) {
      float x = func_.insts[c.id].f[c.c];
      c = ConstVal(std::isfinite(x) ? std::trunc(x) : x, loc).comps[0];
    }
    return r;
  }
  Val a = Map(ir::Op::Abs, v, loc);
  Val fl = Map2(ir::Op::Add, a, Map(ir::Op::Neg, Map(ir::Op::Frc, a, loc), loc), loc);
  Val r = Map3(ir::Op::Cmp, v, fl, Map(ir::Op::Neg, fl, loc), loc);
  r.type = v.type;
  return r;
}

Val Lowerer::Convert(Val v, const Type& to, const SourceLoc& loc, bool explicitCast, const char* context) {
  Base from = Innermost(v.type).base;
  Val r = ConvertShape(std::move(v), to, loc, explicitCast, context);
  if (r.IsError() || r.type.cls == Class::Object || r.type.cls == Class::Struct || r.type.cls == Class::Void) return r;
  return ConvertBase(r, from, to, loc);
}

// The base-type half of a conversion (fxc emulates int and bool on floats): to int/uint truncates toward zero,
// to bool is != 0.
Val Lowerer::ConvertBase(Val r, Base from, const Type& to, const SourceLoc& loc) {
  Base tb = Innermost(to).base;
  bool fromFloat = from == Base::Float || from == Base::Half || from == Base::Double;
  Type keep = r.type;
  if ((tb == Base::Int || tb == Base::Uint) && fromFloat) {
    r = Trunc(r, loc);
  } else if (tb == Base::Bool && from != Base::Bool && from != Base::Error) {
    Val absx = Map(ir::Op::Abs, r, loc);
    r = Map2(ir::Op::Slt, Splat(ConstVal(0, loc), r.type), absx, loc);
  }
  r.type = keep;
  return r;
}

Val Lowerer::ConvertShape(Val v, const Type& to, const SourceLoc& loc, bool explicitCast, const char* context) {
  if (v.IsError() || to.IsError()) return Error();
  const Type& from = v.type;
  auto fail = [&] {
    diags_.Error(loc, 3017, fmt::format("cannot {}convert from '{}' to '{}'", explicitCast ? "" : "implicitly ",
                                        from.Name(), to.Name()));
    return Error();
  };
  auto truncWarn = [&] {
    if (!explicitCast)
      diags_.Warning(loc, 3206, context ? fmt::format("'{}': implicit truncation of vector type", context)
                                        : std::string("implicit truncation of vector type"));
  };
  if (to.cls == Class::Object || from.cls == Class::Object) {
    if (to.cls == from.cls && to.base == from.base) {
      Val r = v;
      r.type = to;
      return r;
    }
    return fail();
  }
  if (to.cls == Class::Void) return fail();
  Val r;
  r.type = to;
  r.type.isConst = false;
  if (from.cls == Class::Struct || to.cls == Class::Struct || from.cls == Class::Array || to.cls == Class::Array) {
    if (from.SameAs(to)) {
      r.comps = v.comps;
      r.object = v.object;  // a struct uniform's sampler part (its sampler members)
      return r;
    }
    if (explicitCast && from.cls == Class::Scalar) return Splat(v, to);
    if (explicitCast && int(v.comps.size()) == to.Components()) {
      r.comps = v.comps;
      return r;
    }
    // (float[2]) v4: a numeric value cast to a smaller array keeps its first components, as fxc casts
    if (explicitCast && to.cls == Class::Array && from.IsNumeric() && int(v.comps.size()) > to.Components() &&
        Innermost(to).IsNumeric()) {
      r.comps.assign(v.comps.begin(), v.comps.begin() + to.Components());
      return r;
    }
    return fail();
  }
  // numeric -> numeric
  if (from.cls == Class::Scalar) return Splat(v, to);
  if (to.cls == Class::Scalar) {
    truncWarn();
    r.comps = {v.comps[0]};
    return r;
  }
  if (from.cls == Class::Vector && to.cls == Class::Vector) {
    if (to.cols > from.cols) return fail();
    if (to.cols < from.cols) truncWarn();
    r.comps.assign(v.comps.begin(), v.comps.begin() + to.cols);
    return r;
  }
  if (from.cls == Class::Matrix && to.cls == Class::Matrix) {
    if (to.rows > from.rows || to.cols > from.cols) return fail();
    if (to.rows < from.rows || to.cols < from.cols) truncWarn();
    for (int i = 0; i < to.rows; ++i)
      for (int j = 0; j < to.cols; ++j) r.comps.push_back(v.comps[size_t(i * from.cols + j)]);
    return r;
  }
  // vector <-> matrix with the same number of components (float4 <-> float2x2), or 1xN / Nx1 matrices
  if (int(v.comps.size()) == to.Components()) {
    r.comps = v.comps;
    return r;
  }
  if (int(v.comps.size()) > to.Components() && (from.rows == 1 || from.cols == 1 || to.rows == 1)) {
    truncWarn();
    r.comps.assign(v.comps.begin(), v.comps.begin() + to.Components());
    return r;
  }
  return fail();
}

const ast::FuncDecl* Lowerer::FindFunction(const std::string& name, const std::vector<Val>& args, const SourceLoc& loc,
                                           bool& found) {
  found = false;
  std::vector<const ast::FuncDecl*> cands;
  if (auto it = funcsByName_.find(name); it != funcsByName_.end())
    for (const ast::FuncDecl* f : it->second) {
      found = true;
      if (f->body) cands.push_back(f);
    }
  if (!found) return nullptr;
  const ast::FuncDecl* best = nullptr;
  int bestScore = -1;
  for (const ast::FuncDecl* f : cands) {
    size_t required = 0;
    for (const ast::Param& p : f->params)
      if (!p.defaultValue) ++required;
    if (args.size() < required || args.size() > f->params.size()) continue;
    // per argument: the same type 5, the same shape of another base type 4 (F(3) takes F(int) over F(float), a
    // comparison F(bool)), a scalar splat 2, a truncation 1; a widening is not viable
    int score = 1;
    bool viable = true;
    for (size_t i = 0; i < args.size(); ++i) {
      const ast::Param& p = f->params[i];
      Type pt = BuiltinType(p.typeName);
      if (pt.IsError()) {
        auto st = structByName_.find(p.typeName);
        if (st != structByName_.end()) {
          pt = Type::Make(Class::Struct, Base::Struct, 1, 1);
          pt.st = st->second;
        }
      }
      if (pt.IsError() || p.arraySize > 0) {
        score += 2;  // arrays and unknown types: left to the conversion's diagnostics
        continue;
      }
      const Type& at = args[i].type;
      bool sameShape = at.IsNumeric() && pt.IsNumeric() && at.cls == pt.cls && at.rows == pt.rows && at.cols == pt.cols;
      if (pt.SameAs(at) && (!sameShape || at.base == pt.base)) score += 5;
      else if (sameShape) score += 4;
      else if (at.cls == Class::Scalar && pt.IsNumeric()) score += 2;
      else if (at.IsNumeric() && pt.IsNumeric() && at.Components() > pt.Components()) score += 1;
      else if (at.IsNumeric() && pt.IsNumeric()) viable = false;
    }
    if (!viable && cands.size() > 1) continue;  // one candidate: its conversion reports the mismatch
    if (score > bestScore) {
      best = f;
      bestScore = score;
    }
  }
  if (!best) {
    diags_.Error(loc, 3013, fmt::format("'{}': no matching {} parameter function", name, args.size()));
    return nullptr;
  }
  return best;
}

Val Lowerer::InlineCall(const ast::FuncDecl& f, const ast::Expr& call, const std::vector<Val>* evaluated) {
  if (std::find(callStack_.begin(), callStack_.end(), &f) != callStack_.end()) {
    diags_.Error(call.loc, 3500, fmt::format("'{}': recursive function calls are not allowed", f.name));
    return Error();
  }
  if (++inlinedCalls_ > kMaxInlinedCalls || func_.insts.size() > kMaxInlinedInsts) {
    if (!inlineLimitReported_)
      diags_.Error(call.loc, 5608, fmt::format("Compiled shader code uses too many instruction slots: inlining '{}' "
                                               "passes {} inlined calls or {} instructions, more than any profile "
                                               "runs", f.name, kMaxInlinedCalls, kMaxInlinedInsts));
    inlineLimitReported_ = true;
    return Error();
  }
  std::vector<Val> args;
  if (evaluated) args = *evaluated;
  else
    for (const auto& a : call.args) args.push_back(Expr(*a));
  for (const Val& a : args)
    if (a.IsError()) return Error();
  std::map<std::string, Var> scope;
  std::vector<std::pair<size_t, LValue>> writeBack;
  for (size_t i = 0; i < f.params.size(); ++i) {
    const ast::Param& p = f.params[i];
    Type pt = ResolveType(p.typeName, p.typeLoc, p.packRowMajor, p.mods);
    if (pt.IsError()) return Error();
    if (p.arraySize > 0) pt = WithDims(pt, p.arraySize, p.innerDims);
    Var var;
    var.type = pt;
    Val v;
    if (i < args.size()) {
      v = Convert(args[i], pt, call.args[i]->loc, false, f.name.c_str());
    } else {
      v = Convert(Expr(*p.defaultValue), pt, p.loc, false);
    }
    if (v.IsError()) return Error();
    var.comps = v.comps;
    var.object = v.object;
    if ((p.mods & ast::kOut) && i < args.size()) {
      auto lv = LExpr(*call.args[i]);
      if (!lv) {
        diags_.Error(call.args[i]->loc, 3025, "out parameters require l-value arguments");
        return Error();
      }
      writeBack.push_back({i, *lv});
      if (!(p.mods & ast::kIn)) var.comps = Splat(ConstVal(0, p.loc), pt).comps;
    }
    Declared(var, p.name, 0);
    scope[p.name] = std::move(var);
  }
  callStack_.push_back(&f);
  auto savedScopes = std::move(scopes_);
  scopes_.clear();
  scopes_.push_back(std::move(scope));
  BeginFrame(ResolveType(f.retType, f.retLoc, false, 0), f.loc);
  Statement(*f.body);
  Frame frame = EndFrame(f.name, f.loc);
  std::map<std::string, Var> calleeScope = std::move(scopes_.front());
  scopes_ = std::move(savedScopes);
  callStack_.pop_back();
  for (auto& [i, lv] : writeBack) {
    Val v;
    v.type = calleeScope[f.params[i].name].type;
    v.comps = calleeScope[f.params[i].name].comps;
    Store(lv, Convert(v, lv.type, call.args[i]->loc, false), call.args[i]->loc);
  }
  if (frame.retType.cls == Class::Void) {
    Val v;
    v.type = Type::Void();
    return v;
  }
  if (!frame.returned) return Error();  // EndFrame reported X3080
  return frame.ret;
}

void Lowerer::BeginFrame(const Type& retType, const SourceLoc& loc) {
  frames_.push_back({});
  Frame& fr = frames_.back();
  fr.retType = retType;
  fr.structBase = structDepth_;
  fr.retFlag = HiddenVar("$retf", Type::Scalar(Base::Bool), loc);
  if (retType.cls != Class::Void && !retType.IsError() && retType.Components() > 0)
    fr.retVal = HiddenVar("$ret", retType, loc);
}

Lowerer::Frame Lowerer::EndFrame(const std::string& name, const SourceLoc& loc) {
  Frame fr = std::move(frames_.back());
  frames_.pop_back();
  const Comp& flag = fr.retFlag->comps[0];
  bool never = func_.insts[flag.id].op == ir::Op::Const && func_.insts[flag.id].f[flag.c] == 0;
  if (fr.retType.cls != Class::Void && !fr.retType.IsError()) {
    if (never && !fr.returned) {
      if (!diags_.HasErrors()) diags_.Error(loc, 3080, fmt::format("'{}': function must return a value", name));
    } else if (fr.retVal && !fr.ret.IsError()) {
      // early returns merged into "$ret"
      fr.ret.type = fr.retType;
      fr.ret.comps = fr.retVal->comps;
      fr.ret.object = fr.retVal->object;
      fr.returned = true;
    }
  }
  fr.retVal = nullptr;
  fr.retFlag = nullptr;
  return fr;
}

void Lowerer::Statement(const ast::Stmt& s) {
  if (diags_.TooMany()) return;
  if (!frames_.empty() && (frames_.back().returned || Dead())) return;  // code after an exit is unreachable
  switch (s.kind) {
    case StmtKind::Empty: return;
    case StmtKind::Block:
      scopes_.emplace_back();
      StatementList(s.body, 0);
      {
        // Writes to outer variables survive the scope.
        auto inner = std::move(scopes_.back());
        scopes_.pop_back();
      }
      return;
    case StmtKind::Decl:
      for (const ast::VarDecl& d : s.decls) DeclareLocal(d);
      return;
    case StmtKind::Expr: Expr(*s.expr); return;
    case StmtKind::Return: {
      Frame& fr = frames_.back();
      if (s.expr) {
        Val v = Expr(*s.expr);
        if (fr.retType.cls == Class::Void) {
          diags_.Error(s.expr->loc, 3079, "void functions cannot return a value");
          return;
        }
        Val r = Convert(v, fr.retType, s.expr->loc, false);
        if (r.IsError()) return;
        if (fr.retVal && r.comps.size() == fr.retVal->comps.size()) {
          LValue lv;
          lv.var = fr.retVal;
          lv.type = fr.retVal->type;
          for (int k = 0; k < int(r.comps.size()); ++k) lv.indices.push_back(k);
          Store(lv, r, s.expr->loc);
          if (r.object >= 0) fr.retVal->object = r.object;
        }
        fr.ret = r;
      } else if (fr.retType.cls != Class::Void) {
        diags_.Error(s.loc, 3080, "function must return a value");
        return;
      }
      if (fr.retFlag) SetFlag(fr.retFlag, s.loc);
      if (fr.loops.empty() && structDepth_ == fr.structBase) fr.returned = true;
      return;
    }
    case StmtKind::Discard: {
      if (req_.stage != isa::ShaderType::Pixel) {
        diags_.Error(s.loc, 3537, "discard is only valid in pixel shaders");
        return;
      }
      // in an If [Flatten], opt::Flatten makes it the kill of -(the branch's condition)
      ir::ValueId v = b_.Const({-1, 0, 0, 0}, 1, s.loc);
      ir::Inst k;
      k.op = ir::Op::Kill;
      k.width = 1;
      k.args = {v};
      k.loc = s.loc;
      func_.insts.push_back(k);
      return;
    }
    case StmtKind::Break:
    case StmtKind::Continue: {
      Frame& fr = frames_.back();
      if (fr.loops.empty()) {
        diags_.Error(s.loc, 3518, fmt::format("{} must be inside a loop", s.kind == StmtKind::Break ? "break" : "continue"));
        return;
      }
      if (fr.loops.back().structured && flatDepth_ == fr.loops.back().flatBase) {
        StructuredBreak(s);
        return;
      }
      SetFlag(s.kind == StmtKind::Break ? fr.loops.back().brk : fr.loops.back().cont, s.loc);
      return;
    }
    case StmtKind::If: {
      Val c = Expr(*s.expr);
      if (c.IsError()) return;
      if (!c.type.IsNumeric() || c.comps.size() != 1) {
        if (c.type.IsNumeric()) {
          diags_.Warning(s.expr->loc, 3206, "implicit truncation of vector type");
          c.comps.resize(1);
          c.type = Type::Scalar(c.type.base);
        } else {
          diags_.Error(s.expr->loc, 3020, "type mismatch: if condition must be a scalar");
          return;
        }
      }
      if (auto k = ConstScalar(c, true, true)) {
        if (*k != 0) Statement(*s.body[0]);
        else if (s.body.size() > 1) Statement(*s.body[1]);
        return;
      }
      Val cond = Bool(c, s.expr->loc);
      std::function<void()> thenFn = [&] { Statement(*s.body[0]); };
      std::function<void()> elseFn = [&] { Statement(*s.body[1]); };
      // kept: D3D9 flow control; else an If [Flatten] that opt::Flatten turns into selects, or that opt::Unroll
      // folds (a condition computed from the counters of loops it unrolls: a break in it is a Break there)
      WriteSet w;
      for (const auto& b : s.body) CollectWrites(*b, w);
      bool keep = KeepIf(s, cond);
      if (!keep && cond.comps.size() == 1 && CounterOnly(cond.comps[0].id)) {
        std::erase(w.names, std::string("$brk"));
        counterIf_ = true;
        // a continue or return under it: sema's unrolling knows the flag in every iteration, opt::Unroll's copies
        // only after flatten forwards it (the same code, composed differently): sema's (unroll_loop.cpp)
        for (const std::string& n : w.names)
          if (n == "$cont" || n == "$retf") RejectUnroll();
      }
      StructuredIf(cond, thenFn, s.body.size() > 1 ? &elseFn : nullptr, w, s.expr->loc,
                   keep ? ir::FlowHint::Branch : ir::FlowHint::Flatten);
      return;
    }
    case StmtKind::For:
    case StmtKind::While:
    case StmtKind::Do:
      if (KeepLoop(s)) {
        StructuredLoop(s);
        return;
      }
      if (UnrollInPass(s)) {  // unrolled by opt::Unroll (unroll_loop.cpp)
        StructuredLoop(s, true);
        return;
      }
      Loop(s);
      return;
  }
}

}  // namespace hlslc::sema
