// The fx_2_0 effect binary writer: the reflected effect (types, defaults, annotations, shaders) and the syntax
// tree (state values and source locations) to the layout Wine's d3dx9 effect loader reads (docs/effects.md).
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <map>

#include "compiler/effect/effect.h"
#include "compiler/effect/fxlc.h"
#include "compiler/effect/states.h"
#include "compiler/parse/parser.h"
#include "profiles/check.h"
#include "vm/isa/assemble.h"
#include "compiler/pp/preprocessor.h"
#include "compiler/sema/types.h"

namespace hlslc::effect {

namespace {

std::string Lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

uint32_t FloatBits(double d) {
  float f = float(d);
  uint32_t u;
  std::memcpy(&u, &f, 4);
  return u;
}

// The unstructured block: typedefs, values and strings, each 4-aligned; offset 0 is a zero dword ("absent").
struct Pool {
  std::string data = std::string(4, '\0');
  uint32_t Dwords(const std::vector<uint32_t>& v) {
    uint32_t off = uint32_t(data.size());
    data.append(reinterpret_cast<const char*>(v.data()), v.size() * 4);
    return off;
  }
  void Patch(uint32_t off, uint32_t v) { std::memcpy(data.data() + off, &v, 4); }
  // u32 length with the NUL, the bytes, the NUL, zero padding to 4. An empty name is offset 0.
  uint32_t String(const std::string& s) {
    if (s.empty()) return 0;
    uint32_t off = uint32_t(data.size());
    uint32_t n = uint32_t(s.size() + 1);
    data.append(reinterpret_cast<const char*>(&n), 4);
    data += s;
    data.append(1 + (4 - (n % 4)) % 4, '\0');
    return off;
  }
};

struct Stream {  // the structured block
  std::vector<uint32_t> w;
  void Put(uint32_t v) { w.push_back(v); }
  void Bytes(const std::string& b) {
    Put(uint32_t(b.size()));
    size_t at = w.size();
    w.resize(at + (b.size() + 3) / 4, 0);
    if (!b.empty()) std::memcpy(w.data() + at, b.data(), b.size());
  }
};

uint32_t TypeCode(const std::string& t) {
  static const std::map<std::string, uint32_t> kCodes = {
      {"void", kTypeVoid},          {"bool", kTypeBool},           {"int", kTypeInt},
      {"float", kTypeFloat},        {"string", kTypeString},       {"texture", kTypeTexture},
      {"texture1d", kTypeTexture1D}, {"texture2d", kTypeTexture2D}, {"texture3d", kTypeTexture3D},
      {"texturecube", kTypeTextureCube}, {"sampler", kTypeSampler}, {"sampler1d", kTypeSampler1D},
      {"sampler2d", kTypeSampler2D}, {"sampler3d", kTypeSampler3D}, {"samplercube", kTypeSamplerCube},
      {"pixelshader", kTypePixelShader}, {"vertexshader", kTypeVertexShader}};
  auto it = kCodes.find(t);
  return it == kCodes.end() ? 0xFFFFFFFFu : it->second;
}

bool IsTextureType(uint32_t t) { return t >= kTypeTexture && t <= kTypeTextureCube; }
bool IsSamplerType(uint32_t t) { return t >= kTypeSampler && t <= kTypeSamplerCube; }

class Writer {
 public:
  explicit Writer(DiagEngine& diags) : diags_(diags) {}

  std::optional<std::string> Run(const reflect::Reflection& r, const ast::TranslationUnit& unit) {
    size_t k = 0;
    for (const ast::VarDecl& v : unit.vars) {
      if (v.mods & ast::kStatic) continue;
      if (k >= r.parameters.size()) break;
      Parameter(v, r.parameters[k], uint32_t(k));
      ++k;
    }
    uint32_t passes = 0;
    for (size_t t = 0; t < unit.techniques.size() && t < r.techniques.size(); ++t) {
      const ast::Technique& at = unit.techniques[t];
      const reflect::Technique& rt = r.techniques[t];
      Technique tech;
      tech.name = pool_.String(at.name);
      tech.annotations = Annotations(at.annotations);
      for (size_t p = 0; p < at.passes.size() && p < rt.passes.size(); ++p) {
        const ast::Pass& ap = at.passes[p];
        Pass pass;
        pass.name = pool_.String(ap.name);
        pass.annotations = Annotations(ap.annotations);
        for (size_t s = 0; s < ap.states.size(); ++s) {
          const std::vector<uint32_t>* tokens = nullptr;
          if (s < rt.passes[p].states.size()) {
            int sh = rt.passes[p].states[s].shader;
            if (sh >= 0 && size_t(sh) < rt.passes[p].shaders.size()) tokens = &rt.passes[p].shaders[size_t(sh)].tokens;
          }
          Where where{uint32_t(t), uint32_t(p), uint32_t(s)};
          if (auto st = StateRecord(ap.states[s], tokens, where, false)) pass.states.push_back(*st);
        }
        tech.passes.push_back(std::move(pass));
        ++passes;
      }
      techniques_.push_back(std::move(tech));
    }
    if (diags_.HasErrors()) return std::nullopt;

    Stream out;
    out.Put(uint32_t(params_.size()));
    out.Put(uint32_t(techniques_.size()));
    out.Put(passes);  // the "shader count" Wine skips: vkd3d writes passes + shader parameters (hlslc has none)
    out.Put(nextObject_);
    for (const ParamRecord& p : params_) {
      out.Put(p.typedefOff);
      out.Put(p.valueOff);
      out.Put(p.flags);
      PutAnnotations(out, p.annotations);
    }
    for (const Technique& t : techniques_) {
      out.Put(t.name);
      out.Put(uint32_t(t.annotations.size()));
      out.Put(uint32_t(t.passes.size()));
      for (auto [td, val] : t.annotations) out.Put(td), out.Put(val);
      for (const Pass& p : t.passes) {
        out.Put(p.name);
        out.Put(uint32_t(p.annotations.size()));
        out.Put(uint32_t(p.states.size()));
        for (auto [td, val] : p.annotations) out.Put(td), out.Put(val);
        for (const StateRec& s : p.states) out.Put(s.op), out.Put(s.index), out.Put(s.typedefOff), out.Put(s.valueOff);
      }
    }
    out.Put(uint32_t(objectData_.size()));
    out.Put(uint32_t(resources_.size()));
    for (const ObjectData& o : objectData_) {
      out.Put(o.id);
      out.Bytes(o.bytes);
    }
    for (const Resource& res : resources_) {
      out.Put(res.technique);
      out.Put(res.index);
      out.Put(res.element);
      out.Put(res.state);
      out.Put(res.usage);
      out.Bytes(res.bytes);
    }
    std::string bin(8, '\0');
    uint32_t head[2] = {kEffectTag, uint32_t(pool_.data.size())};
    std::memcpy(bin.data(), head, 8);
    bin += pool_.data;
    bin.append(reinterpret_cast<const char*>(out.w.data()), out.w.size() * 4);
    return bin;
  }

 private:
  struct StateRec {
    uint32_t op = 0, index = 0, typedefOff = 0, valueOff = 0;
  };
  using AnnotationRec = std::pair<uint32_t, uint32_t>;  // typedef, value
  struct ParamRecord {
    uint32_t typedefOff = 0, valueOff = 0, flags = 0;
    std::vector<AnnotationRec> annotations;
  };
  struct Pass {
    uint32_t name = 0;
    std::vector<AnnotationRec> annotations;
    std::vector<StateRec> states;
  };
  struct Technique {
    uint32_t name = 0;
    std::vector<AnnotationRec> annotations;
    std::vector<Pass> passes;
  };
  struct Where {  // the state a resource belongs to: technique, pass, state (or kNoTechnique, parameter, state)
    uint32_t technique, index, state;
  };

  void Unsupported(const SourceLoc& loc, const std::string& what) {
    diags_.Error(loc, 9001, "not supported by hlslc: " + what);
  }

  static void PutAnnotations(Stream& out, const std::vector<AnnotationRec>& a) {
    out.Put(uint32_t(a.size()));
    for (auto [td, val] : a) out.Put(td), out.Put(val);
  }

  // A name or semantic whose offset is patched into a typedef once the string is written: fxc's order is the
  // typedef, the value, then the strings (Wine's test_effect_parameter_value_blob_float: typedef at 4, value at
  // 0x20, name at 0x24).
  struct PendingName {
    size_t at;  // dword index into the typedef
    std::string text;
  };

  // The typedef dwords; members inline.
  void TypedefDwords(const TypeDesc& t, std::vector<uint32_t>& w, std::vector<PendingName>& names) {
    names.push_back({w.size() + 2, t.name});
    names.push_back({w.size() + 3, t.semantic});
    w.insert(w.end(), {t.type, t.cls, 0, 0, t.elements});
    switch (t.cls) {
      case kClassVector: w.push_back(t.columns), w.push_back(t.rows); break;
      case kClassScalar:
      case kClassMatrixRows:
      case kClassMatrixColumns: w.push_back(t.rows), w.push_back(t.columns); break;
      case kClassStruct:
        w.push_back(uint32_t(t.members.size()));
        for (const TypeDesc& m : t.members) TypedefDwords(m, w, names);
        break;
      default: break;
    }
  }
  struct TypedefAt {
    uint32_t off;
    std::vector<PendingName> names;
  };
  TypedefAt Typedef(const TypeDesc& t) {
    std::vector<uint32_t> w;
    TypedefAt td;
    TypedefDwords(t, w, td.names);
    td.off = pool_.Dwords(w);
    return td;
  }
  // The typedef's strings after its value; returns the typedef's offset.
  uint32_t Names(const TypedefAt& td) {
    for (const PendingName& n : td.names)
      if (uint32_t off = pool_.String(n.text)) pool_.Patch(td.off + uint32_t(n.at) * 4, off);
    return td.off;
  }

  // reflect's description to a typedef; false (with an X9001) for what the format or hlslc cannot hold.
  bool Describe(const reflect::Type& in, const std::string& name, const std::string& semantic, const SourceLoc& loc,
                TypeDesc& out) {
    out.name = name;
    out.semantic = semantic;
    out.elements = uint32_t(std::max(0, in.elements));
    out.type = TypeCode(in.type);
    if (in.cls == "struct") {
      out.cls = kClassStruct;
      out.type = kTypeVoid;
      for (const reflect::Member& m : in.members) {
        TypeDesc md;
        if (!Describe(m.type, m.name, m.semantic, loc, md)) return false;
        // a struct's value is its numbers one after the other: an object member (a sampler with its states)
        // would need a value layout the sources do not describe
        if (md.cls == kClassObject) {
          Unsupported(loc, fmt::format("a struct parameter with the object member '{}' in an effect binary", m.name));
          return false;
        }
        out.members.push_back(std::move(md));
      }
      return true;
    }
    if (out.type == 0xFFFFFFFFu || in.cls == "unsupported") {
      Unsupported(loc, fmt::format("a parameter of type '{}' in an effect binary", in.name));
      return false;
    }
    if (in.cls == "object" || out.type >= kTypeString) {
      out.cls = kClassObject;
      return true;
    }
    out.cls = in.cls == "scalar" ? kClassScalar : in.cls == "vector" ? kClassVector : kClassMatrixRows;
    out.rows = uint32_t(in.rows);
    out.columns = uint32_t(in.columns);
    return true;
  }

  static uint64_t LeafCount(const TypeDesc& t) {  // saturating: float4 a[2000000000] must not be expanded
    uint64_t one = 0;
    if (t.cls == kClassStruct)
      for (const TypeDesc& m : t.members) one = std::min<uint64_t>(one + LeafCount(m), uint64_t(1) << 40);
    else
      one = uint64_t(t.rows) * t.columns;
    return std::min<uint64_t>(one * std::max<uint64_t>(1, t.elements), uint64_t(1) << 40);
  }
  static void Leaves(const TypeDesc& t, std::vector<uint32_t>& types) {
    for (uint32_t e = 0; e < std::max(1u, t.elements); ++e) {
      if (t.cls == kClassStruct)
        for (const TypeDesc& m : t.members) Leaves(m, types);
      else
        types.insert(types.end(), size_t(t.rows) * t.columns, t.type);
    }
  }

  // The numeric value dwords of a default or annotation value (zeros without one).
  bool Numeric(const TypeDesc& t, const std::optional<reflect::Value>& v, const SourceLoc& loc,
               std::vector<uint32_t>& out) {
    if (LeafCount(t) > (1u << 20)) {
      Unsupported(loc, "a parameter of more than 1048576 components in an effect binary");
      return false;
    }
    std::vector<uint32_t> types;
    Leaves(t, types);
    std::vector<double> nums;
    if (v) {
      switch (v->kind) {
        case reflect::Value::Kind::Number: nums = {v->number}; break;
        case reflect::Value::Kind::Bool: nums = {v->boolean ? 1.0 : 0.0}; break;
        case reflect::Value::Kind::Vector: nums = v->vector; break;
        case reflect::Value::Kind::String:
          Unsupported(loc, "a string value for a numeric parameter");
          return false;
        case reflect::Value::Kind::Expression:
          Unsupported(loc, fmt::format("the initializer '{}' (only literal numbers are encoded)", v->text));
          return false;
      }
      if (nums.size() == 1 && types.size() > 1) nums.assign(types.size(), nums[0]);
      if (nums.size() != types.size()) {
        Unsupported(loc, fmt::format("an initializer of {} numbers for a value of {}", nums.size(), types.size()));
        return false;
      }
    }
    out.clear();
    for (size_t i = 0; i < types.size(); ++i) {
      double d = i < nums.size() ? nums[i] : 0.0;
      if (types[i] == kTypeFloat) out.push_back(FloatBits(d));
      else if (types[i] == kTypeBool) out.push_back(d != 0 ? 1u : 0u);
      else out.push_back(uint32_t(int32_t(std::clamp(d, -2147483648.0, 2147483647.0))));
    }
    return true;
  }

  uint32_t NewObject(std::string bytes, bool record) {
    uint32_t id = nextObject_++;
    if (record) objectData_.push_back({id, std::move(bytes)});
    return id;
  }

  std::vector<AnnotationRec> Annotations(const std::vector<ast::Annotation>& in) {
    std::vector<AnnotationRec> out;
    for (const ast::Annotation& a : in) {
      if (!a.value) continue;
      sema::Type s = sema::BuiltinType(a.type);
      TypeDesc t;
      t.name = a.name;
      reflect::Value v;
      bool isString = a.value->kind == ast::ExprKind::StringLit;
      std::vector<double> nums;
      if (s.base == sema::Base::String && isString) {
        t.type = kTypeString;
        t.cls = kClassObject;
        uint32_t id = NewObject(reflect::StringValue(a.value->op) + std::string(1, '\0'), true);
        TypedefAt td = Typedef(t);
        uint32_t val = pool_.Dwords({id});
        out.push_back({Names(td), val});
        continue;
      }
      bool numeric = (s.base == sema::Base::Float || s.base == sema::Base::Half || s.base == sema::Base::Int ||
                      s.base == sema::Base::Uint || s.base == sema::Base::Bool) &&
                     (s.cls == sema::Class::Scalar || s.cls == sema::Class::Vector || s.cls == sema::Class::Matrix);
      if (!numeric || !ast::FlattenLiterals(*a.value, nums, 4096) || nums.empty()) {
        Unsupported(a.loc, fmt::format("the annotation '{}' of type '{}' with this value", a.name, a.type));
        continue;
      }
      t.type = s.base == sema::Base::Bool ? kTypeBool : (s.base == sema::Base::Int || s.base == sema::Base::Uint) ? kTypeInt : kTypeFloat;
      t.cls = s.cls == sema::Class::Scalar ? kClassScalar : s.cls == sema::Class::Vector ? kClassVector : kClassMatrixRows;
      t.rows = uint32_t(s.rows);
      t.columns = uint32_t(s.cols);
      v.kind = reflect::Value::Kind::Vector;
      v.vector = nums;
      std::vector<uint32_t> dw;
      if (!Numeric(t, v, a.loc, dw)) continue;
      TypedefAt td = Typedef(t);
      uint32_t val = pool_.Dwords(dw);
      out.push_back({Names(td), val});
    }
    return out;
  }

  void Parameter(const ast::VarDecl& v, const reflect::Parameter& rp, uint32_t index) {
    TypeDesc t;
    if (!Describe(rp.type, rp.name, rp.semantic, v.loc, t)) return;
    paramTypes_[rp.name] = t;
    ParamRecord rec;
    rec.flags = (v.mods & ast::kShared) ? 1u : 0u;
    TypedefAt td = Typedef(t);
    std::vector<uint32_t> value;
    if (t.cls == kClassObject) {
      if (t.elements && IsTextureType(t.type) && t.elements <= 65536) {  // an object per element, as d3dx9 reads
        for (uint32_t e = 0; e < t.elements; ++e) value.push_back(NewObject("", true));
      } else if (t.elements) {
        Unsupported(v.loc, fmt::format("an array of {} objects ('{}') in an effect binary", rp.type.name, v.name));
        return;
      }
      if (t.elements) {
        // the texture array's objects, above
      } else if (IsSamplerType(t.type)) {
        value.push_back(0);
        for (size_t s = 0; s < v.states.size(); ++s) {
          Where where{kNoTechnique, index, uint32_t(value[0])};
          auto st = StateRecord(v.states[s], nullptr, where, true);
          if (!st) continue;
          value.insert(value.end(), {st->op, st->index, st->typedefOff, st->valueOff});
          ++value[0];
        }
      } else if (t.type == kTypeString) {
        std::string text;
        if (rp.defaultValue && rp.defaultValue->kind == reflect::Value::Kind::String) text = rp.defaultValue->text + '\0';
        value.push_back(NewObject(text, true));
      } else if (IsTextureType(t.type)) {
        value.push_back(NewObject("", true));
      } else {
        Unsupported(v.loc, fmt::format("a {} parameter ('{}') in an effect binary", rp.type.name, v.name));
        return;
      }
    } else if (!Numeric(t, rp.defaultValue, v.init ? v.init->loc : v.loc, value)) {
      return;
    }
    rec.valueOff = value.empty() ? 0 : pool_.Dwords(value);
    rec.typedefOff = Names(td);
    rec.annotations = Annotations(v.annotations);
    params_.push_back(std::move(rec));
  }

  std::optional<uint32_t> EvalInt(const ast::Expr& e, StateEnum en, int depth = 0) {
    if (depth > 32) return std::nullopt;
    switch (e.kind) {
      case ast::ExprKind::IntLit:
      case ast::ExprKind::BoolLit: return uint32_t(e.ival);
      case ast::ExprKind::FloatLit:
        if (e.fval == std::floor(e.fval) && std::fabs(e.fval) < 4294967296.0) return uint32_t(int64_t(e.fval));
        return std::nullopt;
      case ast::ExprKind::Ident: {
        if (auto x = EnumValue(en, e.op)) return x;
        std::string l = Lower(e.op);
        if (l == "true") return 1u;
        if (l == "false") return 0u;
        return std::nullopt;
      }
      case ast::ExprKind::Unary:
        if (e.op == "-" && e.args.size() == 1 && e.args[0])
          if (auto x = EvalInt(*e.args[0], en, depth + 1)) return uint32_t(0u - *x);
        return std::nullopt;
      case ast::ExprKind::Binary:
        if ((e.op == "|" || e.op == "+") && e.args.size() == 2 && e.args[0] && e.args[1]) {
          auto a = EvalInt(*e.args[0], en, depth + 1), b = EvalInt(*e.args[1], en, depth + 1);
          if (a && b) return e.op == "|" ? (*a | *b) : (*a + *b);
        }
        return std::nullopt;
      default: return std::nullopt;
    }
  }

  // The shape of a numeric state's value of `n` numbers: fixed by the state, or (shader constants F, B, I) a
  // scalar, a vector of up to 4 or rows of 4. False when `n` does not fit.
  // The typedef of a parameter, an element or a struct member by its d3dx9 name (Colors[1], Fog.start,
  // Lights[0].dir), or null. Element and member typedefs are kept in pathTypes_ (stable addresses).
  const TypeDesc* ParameterPath(const std::string& name) {
    size_t end = name.find_first_of("[.");
    auto it = paramTypes_.find(name.substr(0, end));
    if (it == paramTypes_.end()) return nullptr;
    if (end == std::string::npos) return &it->second;
    TypeDesc t = it->second;
    size_t at = end;
    while (at < name.size()) {
      if (name[at] == '[') {
        size_t close = name.find(']', at);
        if (close == std::string::npos || !t.elements) return nullptr;
        unsigned long k = std::strtoul(name.c_str() + at + 1, nullptr, 10);
        if (k >= t.elements) return nullptr;
        t.elements = 0;
        at = close + 1;
      } else if (name[at] == '.') {
        size_t next = name.find_first_of("[.", at + 1);
        std::string field = name.substr(at + 1, next == std::string::npos ? std::string::npos : next - at - 1);
        if (t.cls != kClassStruct || t.elements) return nullptr;
        const TypeDesc* m = nullptr;
        for (const TypeDesc& x : t.members) m = x.name == field ? &x : m;
        if (!m) return nullptr;
        t = TypeDesc(*m);
        at = next == std::string::npos ? name.size() : next;
      } else {
        return nullptr;
      }
    }
    return &(pathTypes_[name] = std::move(t));
  }

  // The number of numbers a state takes, 0 when the shader-constant states F, B and I take any.
  static size_t WantCount(const StateInfo& info, uint32_t op) {
    switch (info.kind) {
      case StateKind::Bool:
      case StateKind::Int:
      case StateKind::Float: return 1;
      case StateKind::Vector3: return 3;
      case StateKind::Vector4: return 4;
      case StateKind::Matrix: return 16;
      case StateKind::ConstRows: return 4 * ((op - 148) % 8 - 3);  // ...Constant1 to 4
      default: return 0;
    }
  }
  static bool NumericShape(const StateInfo& info, uint32_t op, size_t n, TypeDesc& t) {
    t.type = info.kind == StateKind::Bool || info.kind == StateKind::ConstBool ? kTypeBool
             : info.kind == StateKind::Int || info.kind == StateKind::ConstInt ? kTypeInt
                                                                                 : kTypeFloat;
    size_t want = WantCount(info, op);
    if (!want) want = n;
    if (n != want || n == 0 || (n > 4 && n % 4) || n > 4 * 256) return false;
    t.cls = n == 1 ? kClassScalar : n <= 4 ? kClassVector : kClassMatrixRows;
    t.rows = n <= 4 ? 1 : uint32_t(n / 4);
    t.columns = n <= 4 ? uint32_t(n) : 4;
    return true;
  }
  static std::string ShapeText(const StateInfo& info, uint32_t op) {
    switch (info.kind) {
      case StateKind::Bool:
      case StateKind::Int:
      case StateKind::Float: return "1 number";
      case StateKind::Vector3: return "3 numbers";
      case StateKind::Vector4: return "4 numbers";
      case StateKind::Matrix: return "16 numbers";
      case StateKind::ConstRows: return fmt::format("{} numbers", 4 * ((op - 148) % 8 - 3));
      default: return "1 to 4 numbers or rows of 4";
    }
  }

  // A numeric state (render, stage, light, transform, shader-constant states): literal numbers or value names;
  // a parameter reference (<name>, usage-1 resource); or an expression over parameters (FXLC code, usage-0).
  bool NumericState(const ast::StateAssign& s, const StateInfo& info, TypeDesc& t, std::vector<uint32_t>& value,
                    std::string& resource, uint32_t& usage) {
    uint32_t op = *StateOpByName(s.name);
    if (s.isCompile || (!s.isRef && !s.value)) {
      Unsupported(s.loc, fmt::format("this form of value for the state '{}'", info.name));
      return false;
    }
    if (s.isRef) {  // State = <param>: d3dx9 reads the parameter's value
      auto it = paramTypes_.find(s.refName);
      const TypeDesc* p = it == paramTypes_.end() ? nullptr : &it->second;
      size_t n = p && p->cls <= kClassMatrixColumns && !p->elements ? size_t(p->rows) * p->columns : 0;
      if (!n || !NumericShape(info, op, n, t)) {
        Unsupported(s.loc, fmt::format("the state '{}' naming '{}' (a numeric parameter of {} is referenced)",
                                       info.name, s.refName, ShapeText(info, op)));
        return false;
      }
      value.assign(n, 0);
      resource = s.refName + std::string(1, '\0');
      usage = 1;
      return true;
    }
    const ast::Expr& e = *s.value;
    std::vector<double> nums;
    bool literal = false;
    if (info.kind == StateKind::Bool || info.kind == StateKind::Int) {
      if (auto x = EvalInt(e, info.values)) nums = {double(info.kind == StateKind::Bool ? (*x != 0) : int32_t(*x))}, literal = true;
    } else {
      literal = ast::FlattenLiterals(e, nums, 4096);
    }
    if (literal) {
      if (!NumericShape(info, op, nums.size(), t)) {
        Unsupported(e.loc, fmt::format("the value of the state '{}' ({} literal numbers; it takes {})", info.name,
                                       nums.size(), ShapeText(info, op)));
        return false;
      }
      for (double d : nums) {
        if (t.type == kTypeFloat) value.push_back(FloatBits(d));
        else if (t.type == kTypeBool) value.push_back(d != 0 ? 1u : 0u);
        else value.push_back(uint32_t(int64_t(std::clamp(d, -2147483648.0, 4294967295.0))));
      }
      return true;
    }
    // An expression: FXLC code d3dx9 evaluates when the pass is applied.
    ParameterLookup params = [this](const std::string& name) -> const TypeDesc* {
      const TypeDesc* found = ParameterPath(name);
      if (!found) return nullptr;
      const TypeDesc& p = *found;
      bool numeric = (p.type == kTypeFloat || p.type == kTypeInt || p.type == kTypeBool) &&
                     (p.cls == kClassScalar || p.cls == kClassVector || p.cls == kClassMatrixRows) && !p.elements;
      return numeric ? &p : nullptr;
    };
    StateEnum en = info.values;
    ValueNameLookup names = [en](const std::string& name) -> std::optional<uint32_t> {
      if (auto x = EnumValue(en, name)) return x;
      std::string l = Lower(name);
      if (l == "true") return 1u;
      if (l == "false") return 0u;
      return std::nullopt;
    };
    uint32_t n = uint32_t(WantCount(info, op));
    ExpressionError err;
    auto blob = CompileExpression(e, n, params, names, err);
    if (!blob) {
      Unsupported(err.loc.line ? err.loc : e.loc,
                  fmt::format("{} in the value of the state '{}'", err.what, info.name));
      return false;
    }
    if (!NumericShape(info, op, n, t)) {
      Unsupported(e.loc, fmt::format("the value of the state '{}' ({} components; it takes {})", info.name, n,
                                     ShapeText(info, op)));
      return false;
    }
    value.assign(n, 0);
    resource.assign(blob->size() * 4, '\0');
    std::memcpy(resource.data(), blob->data(), resource.size());
    usage = 0;
    return true;
  }

  // VertexShader = asm { ... }: the block assembled (the hlslc asm assembler), checked against the profile its
  // version names, encoded. nullopt after an error at the block.
  std::optional<std::vector<uint32_t>> AsmShader(const ast::StateAssign& s, bool pixel) {
    isa::AsmError ae;
    auto prog = isa::Assemble(s.asmText, ae);
    if (!prog) {
      diags_.Error(s.loc, 3000, fmt::format("syntax error: in the asm block, line {}: {}", ae.line, ae.message));
      return std::nullopt;
    }
    if (prog->version.IsPixel() != pixel) {
      diags_.Error(s.loc, 3020, fmt::format("type mismatch: {} assigned {} assembly", s.name, prog->version.Name()));
      return std::nullopt;
    }
    const profiles::Profile* profile = profiles::FindProfile(prog->version.Name());
    if (!profile) {
      Unsupported(s.loc, fmt::format("an asm block for {}", prog->version.Name()));
      return std::nullopt;
    }
    profiles::CheckResult check = profiles::Check(*prog, *profile);
    for (const profiles::Violation& v : check.violations)
      diags_.Error(s.loc, v.code, v.instruction >= 0 ? fmt::format("asm instruction {}: {}", v.instruction + 1, v.message)
                                                     : v.message);
    if (!check.Fits()) return std::nullopt;
    std::vector<uint32_t> code = isa::Encode(*prog);
    isa::DecodeError de;
    if (!isa::Decode(code, de)) {
      Unsupported(s.loc, "this asm block (its encoding does not decode: " + de.message + ")");
      return std::nullopt;
    }
    return code;
  }

  // One state of a pass or sampler_state: its typedef and value in the pool, a resource when it names a shader
  // or a texture. nullopt (after an X9001) for what cannot be encoded.
  std::optional<StateRec> StateRecord(const ast::StateAssign& s, const std::vector<uint32_t>* tokens, Where where,
                                      bool inSampler) {
    auto op = StateOpByName(s.name);
    const StateInfo* info = op ? StateByOp(*op) : nullptr;
    if (!info) {
      Unsupported(s.loc, fmt::format("the state '{}' (not in the fx_2_0 state table)", s.name));
      return std::nullopt;
    }
    if (inSampler && (*op < kFirstSamplerState || *op > 177)) {
      Unsupported(s.loc, fmt::format("the state '{}' inside sampler_state", s.name));
      return std::nullopt;
    }
    StateRec rec;
    rec.op = *op;
    rec.index = s.index >= 0 ? uint32_t(s.index) : StateDefaultIndex(s.name);
    if (s.index >= 0 && uint32_t(s.index) > info->maxIndex) {
      Unsupported(s.loc, fmt::format("the index [{}] on the state '{}' (at most {})", s.index, info->name, info->maxIndex));
      return std::nullopt;
    }
    TypeDesc t;
    std::vector<uint32_t> value;
    std::string resource;  // the bytes of the state's resource
    uint32_t usage = 0;
    bool hasResource = false;
    switch (info->kind) {
      case StateKind::Shader: {
        t.type = *op == 146 ? kTypeVertexShader : kTypePixelShader;
        t.cls = kClassObject;
        if (!s.isCompile && !s.isRef && s.value &&
            ((s.value->kind == ast::ExprKind::Ident && Lower(s.value->op) == "null") ||
             (s.value->kind == ast::ExprKind::IntLit && s.value->ival == 0))) {
          value.push_back(NewObject("", false));  // NULL: an object without data, which d3dx9 sets as no shader
          break;
        }
        if (s.isAsm) {
          auto code = AsmShader(s, *op == 147);
          if (!code) return std::nullopt;
          value.push_back(NewObject("", false));
          resource.assign(code->size() * 4, '\0');
          if (!resource.empty()) std::memcpy(resource.data(), code->data(), resource.size());
          hasResource = true;
          break;
        }
        if (!s.isCompile || !tokens) {
          Unsupported(s.loc, fmt::format("the state '{}' set other than by 'compile profile function()' or NULL",
                                         info->name));
          return std::nullopt;
        }
        value.push_back(NewObject("", false));
        resource.assign(tokens->size() * 4, '\0');
        if (!resource.empty()) std::memcpy(resource.data(), tokens->data(), resource.size());
        hasResource = true;
        break;
      }
      case StateKind::Texture:
      case StateKind::Sampler: {
        std::string name;
        if (s.isRef) name = s.refName;
        else if (s.value && s.value->kind == ast::ExprKind::Ident) name = s.value->op;
        bool texture = info->kind == StateKind::Texture;
        // an element of a texture array, Texture = (Maps[1]): the name "Maps[1]", which d3dx9 looks up as such
        const ast::Expr* x = s.value.get();
        if (texture && x && x->kind == ast::ExprKind::Index && x->args.size() == 2 && x->args[0] && x->args[1] &&
            x->args[0]->kind == ast::ExprKind::Ident && x->args[1]->kind == ast::ExprKind::IntLit) {
          auto it = paramTypes_.find(x->args[0]->op);
          if (it != paramTypes_.end() && IsTextureType(it->second.type) && x->args[1]->ival >= 0 &&
              uint64_t(x->args[1]->ival) < it->second.elements)
            name = fmt::format("{}[{}]", x->args[0]->op, x->args[1]->ival);
        }
        if (name.empty()) {
          Unsupported(s.loc, texture ? "a Texture state that does not name a texture parameter (Texture = <name>)"
                                     : "a Sampler state that does not name a sampler parameter (Sampler[n] = <name>)");
          return std::nullopt;
        }
        t.cls = kClassObject;
        if (texture) {
          t.type = kTypeTexture;
          value.push_back(NewObject("", false));
        } else {
          auto it = paramTypes_.find(name);
          if (it == paramTypes_.end() || !IsSamplerType(it->second.type) || it->second.elements) {
            Unsupported(s.loc, fmt::format("the Sampler state naming '{}' (a sampler parameter is referenced)", name));
            return std::nullopt;
          }
          t.type = it->second.type;
          value.push_back(0);  // a sampler value with no states of its own: d3dx9 applies the named sampler's
        }
        resource = name + std::string(1, '\0');
        usage = 1;
        hasResource = true;
        break;
      }
      default:
        if (!NumericState(s, *info, t, value, resource, usage)) return std::nullopt;
        hasResource = !resource.empty();
        break;
    }
    if (hasResource)
      resources_.push_back({where.technique, where.index, where.technique == kNoTechnique ? kNoTechnique : 0,
                            where.state, usage, std::move(resource)});
    TypedefAt td = Typedef(t);
    rec.valueOff = pool_.Dwords(value);
    rec.typedefOff = Names(td);
    return rec;
  }

  DiagEngine& diags_;
  Pool pool_;
  uint32_t nextObject_ = 1;  // object 0 is never used
  std::vector<ParamRecord> params_;
  std::map<std::string, TypeDesc> paramTypes_;  // the parameters written so far, by name
  std::map<std::string, TypeDesc> pathTypes_;   // elements and members named in expressions (ParameterPath)
  std::vector<Technique> techniques_;
  std::vector<ObjectData> objectData_;
  std::vector<Resource> resources_;
};

}  // namespace

std::optional<std::string> WriteEffect(const std::string& source, const driver::CompileOptions& options,
                                       SourceManager& sm, DiagEngine& diags) {
  // The reflection (types, defaults, compiled shaders) from a compilation whose diagnostics the caller has.
  SourceManager rsm;
  DiagEngine rdiags(rsm);
  reflect::Options ro;
  ro.compile = options;
  ro.target = "fx_2_0";
  auto r = reflect::FromSource(source, ro, rsm, rdiags);
  if (!r) {  // not expected after a successful compilation: report why, on the caller's engine
    reflect::FromSource(source, ro, sm, diags);
    if (!diags.HasErrors()) diags.Error(SourceLoc{}, 9001, "not supported by hlslc: this effect in an effect binary");
    return std::nullopt;
  }
  // The syntax tree again, on the caller's SourceManager: its locations name the caller's files.
  DiagEngine pdiags(sm);
  PreprocessOptions ppo;
  ppo.includeDirs = options.includeDirs;
  ppo.defines = options.defines;
  ppo.readFile = options.readFile;
  Preprocessor pp(sm, pdiags, ppo);
  std::vector<Token> tokens = pp.Run(options.file, source);
  if (pdiags.HasErrors()) return std::nullopt;
  ast::TranslationUnit unit = Parse(tokens, pdiags);
  if (pdiags.HasErrors()) return std::nullopt;
  Writer w(diags);
  return w.Run(*r, unit);
}

}  // namespace hlslc::effect
