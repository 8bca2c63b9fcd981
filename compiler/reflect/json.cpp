// The JSON form of a Reflection (docs/reflection.md, schema "hlslc-reflect/1").
#include <cmath>

#include "compiler/reflect/reflect.h"

namespace hlslc::reflect {

namespace {

using json = nlohmann::ordered_json;

// Numbers that are integers print as integers (1, not 1.0); NaN and infinities (not JSON) as strings.
json Num(double d) {
  if (!std::isfinite(d)) return std::isnan(d) ? "nan" : d > 0 ? "inf" : "-inf";
  if (d == std::floor(d) && std::fabs(d) < 9007199254740992.0) return json(static_cast<long long>(d));
  return json(d);
}

json Nums(const std::vector<double>& v) {
  json a = json::array();
  for (double d : v) a.push_back(Num(d));
  return a;
}

json Annotations(const std::vector<Annotation>& in) {
  json a = json::array();
  for (const Annotation& x : in) a.push_back({{"name", x.name}, {"type", x.type}, {"value", ToJson(x.value)}});
  return a;
}

json Reg(const RegisterRange& r) {
  return {{"set", r.set}, {"index", r.index}, {"count", r.count}, {"name", r.Name()}};
}

json Signature(const std::vector<SignatureElement>& in) {
  json a = json::array();
  for (const SignatureElement& e : in)
    a.push_back({{"semantic", e.semantic}, {"index", e.index}, {"register", e.reg}, {"mask", e.mask}});
  return a;
}

json States(const std::vector<State>& in) {
  json a = json::array();
  for (const State& s : in) {
    json j = {{"name", s.name}, {"value", s.value}};
    if (s.index >= 0) j["index"] = s.index;
    if (s.shader >= 0) j["shader"] = s.shader;
    a.push_back(std::move(j));
  }
  return a;
}

json ShaderJson(const Shader& s) {
  json j = {{"stage", s.stage}, {"profile", s.profile}};
  if (!s.entry.empty()) j["entry"] = s.entry;
  if (!s.entry.empty()) j["arguments"] = s.arguments;
  j["instruction_slots"] = s.instructionSlots;
  if (s.hasConstantTable) {
    json c = json::array();
    for (const Constant& k : s.constants) {
      json e = {{"name", k.name}, {"register", Reg(k.reg)}, {"type", ToJson(k.type)}};
      if (k.defaultValue) e["default"] = Nums(*k.defaultValue);
      c.push_back(std::move(e));
    }
    j["constant_table"] = {{"creator", s.creator}, {"target", s.target}, {"constants", std::move(c)}};
  } else {
    j["constant_table"] = nullptr;
  }
  j["inputs"] = Signature(s.inputs);
  j["outputs"] = Signature(s.outputs);
  return j;
}

}  // namespace

json ToJson(const Value& v) {
  switch (v.kind) {
    case Value::Kind::String: return {{"kind", "string"}, {"value", v.text}};
    case Value::Kind::Number: return {{"kind", "number"}, {"value", Num(v.number)}};
    case Value::Kind::Bool: return {{"kind", "bool"}, {"value", v.boolean}};
    case Value::Kind::Vector: return {{"kind", "vector"}, {"value", Nums(v.vector)}};
    case Value::Kind::Expression: return {{"kind", "expression"}, {"value", v.text}};
  }
  return nullptr;
}

json ToJson(const Type& t) {
  json j = {{"class", t.cls}, {"type", t.type}};
  if (!t.name.empty()) j["name"] = t.name;
  j["rows"] = t.rows;
  j["columns"] = t.columns;
  j["elements"] = t.elements;
  if (t.cls == "struct") {
    json m = json::array();
    for (const Member& x : t.members) {
      json e = {{"name", x.name}, {"type", ToJson(x.type)}};
      if (!x.semantic.empty()) e["semantic"] = x.semantic;
      m.push_back(std::move(e));
    }
    j["members"] = std::move(m);
  }
  return j;
}

json ToJson(const Reflection& r) {
  json j;
  j["schema"] = kSchema;
  j["kind"] = r.kind;
  if (!r.file.empty()) j["file"] = r.file;
  if (r.kind != "bytecode") {
    json params = json::array();
    for (const Parameter& p : r.parameters) {
      json e = {{"name", p.name}, {"type", ToJson(p.type)}};
      e["semantic"] = p.semantic.empty() ? json(nullptr) : json(p.semantic);
      e["modifiers"] = p.modifiers;
      e["register"] = p.reg ? Reg(*p.reg) : json(nullptr);
      e["default"] = p.defaultValue ? ToJson(*p.defaultValue) : json(nullptr);
      e["annotations"] = Annotations(p.annotations);
      params.push_back(std::move(e));
    }
    j["parameters"] = std::move(params);
    json samplers = json::array();
    for (const Sampler& s : r.samplers)
      samplers.push_back({{"name", s.name},
                          {"type", s.type},
                          {"texture", s.texture.empty() ? json(nullptr) : json(s.texture)},
                          {"states", States(s.states)}});
    j["samplers"] = std::move(samplers);
    json techs = json::array();
    for (const Technique& t : r.techniques) {
      json passes = json::array();
      for (const Pass& p : t.passes) {
        json shaders = json::array();
        for (const Shader& s : p.shaders) shaders.push_back(ShaderJson(s));
        passes.push_back({{"name", p.name},
                          {"annotations", Annotations(p.annotations)},
                          {"states", States(p.states)},
                          {"shaders", std::move(shaders)}});
      }
      techs.push_back({{"name", t.name}, {"annotations", Annotations(t.annotations)}, {"passes", std::move(passes)}});
    }
    j["techniques"] = std::move(techs);
  }
  json shaders = json::array();
  for (const Shader& s : r.shaders) shaders.push_back(ShaderJson(s));
  j["shaders"] = std::move(shaders);
  j["notes"] = r.notes;
  return j;
}

}  // namespace hlslc::reflect
