// The `hlslc disasm` listing of an fx_2_0 effect binary: parameters with their types, defaults and annotations,
// samplers with their states, techniques, passes and states by name, and the shaders disassembled.
#include <fmt/format.h>

#include <algorithm>
#include <cstring>

#include "compiler/effect/effect.h"
#include "compiler/effect/fxlc.h"
#include "compiler/effect/states.h"
#include "vm/isa/isa.h"

namespace hlslc::effect {

namespace {

const char* kTypeNames[] = {"void",      "bool",      "int",         "float",     "string",    "texture",
                            "texture1D", "texture2D", "texture3D",   "textureCUBE", "sampler", "sampler1D",
                            "sampler2D", "sampler3D", "samplerCUBE", "pixelshader", "vertexshader"};
const char* kClassNames[] = {"scalar", "vector", "matrix_rows", "matrix_columns", "object", "struct"};

std::string TypeText(const TypeDesc& t) {
  std::string base = t.type <= kTypeVertexShader ? kTypeNames[t.type] : "?";
  switch (t.cls) {
    case kClassScalar: return base;
    case kClassVector: return fmt::format("{}{}", base, t.columns);
    case kClassMatrixRows:
    case kClassMatrixColumns: return fmt::format("{}{}x{}", base, t.rows, t.columns);
    case kClassStruct: {
      std::string s = "struct {";
      for (const TypeDesc& m : t.members)
        s += " " + TypeText(m) + " " + m.name + (m.elements ? fmt::format("[{}]", m.elements) : "") + ";";
      return s + " }";
    }
    default: return base;
  }
}

std::string Quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\', out += c;
    else if (c == '\n') out += "\\n";
    else if (static_cast<unsigned char>(c) < 32) out += fmt::format("\\x{:02x}", static_cast<unsigned char>(c));
    else out += c;
  }
  return out + "\"";
}

// The numeric dwords as the leaf types say (float, int, bool), grouped in braces when more than one.
void LeafTypes(const TypeDesc& t, std::vector<uint32_t>& out) {
  for (uint32_t e = 0; e < std::max(1u, t.elements); ++e) {
    if (t.cls == kClassStruct)
      for (const TypeDesc& m : t.members) LeafTypes(m, out);
    else
      out.insert(out.end(), size_t(t.rows) * t.columns, t.type);
  }
}

std::string Dword(uint32_t type, uint32_t v) {
  if (type == kTypeFloat) {
    float f;
    std::memcpy(&f, &v, 4);
    return fmt::format("{}", f);
  }
  if (type == kTypeBool) return v ? "true" : "false";
  return fmt::format("{}", int32_t(v));
}

const ObjectData* FindObject(const Binary& b, uint32_t id) {
  for (const ObjectData& o : b.objectData)
    if (o.id == id) return &o;
  return nullptr;
}

std::string ObjectText(const Binary& b, uint32_t type, uint32_t id) {
  const ObjectData* o = FindObject(b, id);
  if (type == kTypeString && o) return Quote(o->bytes.empty() ? "" : o->bytes.substr(0, o->bytes.find('\0')));
  return fmt::format("object {}", id);
}

std::string ValueText(const Binary& b, const TypeDesc& t, const Value& v) {
  if (t.cls == kClassObject) {
    std::string s;
    for (size_t i = 0; i < v.objects.size(); ++i) s += (i ? ", " : "") + ObjectText(b, t.type, v.objects[i]);
    return v.objects.size() > 1 ? "{" + s + "}" : s;
  }
  std::vector<uint32_t> types;
  LeafTypes(t, types);
  std::string s;
  for (size_t i = 0; i < v.dwords.size(); ++i) s += (i ? ", " : "") + Dword(i < types.size() ? types[i] : kTypeInt, v.dwords[i]);
  return v.dwords.size() > 1 ? "{" + s + "}" : s;
}

void AnnotationsText(const Binary& b, const std::vector<Annotation>& in, const std::string& indent, std::string& out) {
  for (const Annotation& a : in)
    out += fmt::format("{}<{} {} = {}>\n", indent, TypeText(a.type), a.type.name, ValueText(b, a.type, a.value));
}

// A state by name with its value; the resource (shader or parameter name) that belongs to it.
// `expression` gets the listing of an expression state's code (lines indented 4).
std::string StateText(const Binary& b, const State& s, const Resource* res, bool inSampler, std::string& expression) {
  const StateInfo* info = StateByOp(s.operation);
  std::string name = info ? info->name : fmt::format("state{}", s.operation);
  if (info && info->maxIndex > 0 && (!inSampler || s.index)) name += fmt::format("[{}]", s.index);
  std::string value;
  if (res && res->usage == 1) {
    value = "<" + res->bytes.substr(0, res->bytes.find('\0')) + ">";
  } else if (res && res->usage == 0 && (s.type.type == kTypeVertexShader || s.type.type == kTypePixelShader)) {
    std::vector<uint32_t> tokens(res->bytes.size() / 4);
    if (!tokens.empty()) std::memcpy(tokens.data(), res->bytes.data(), tokens.size() * 4);
    std::string version = "?";
    if (!tokens.empty()) {
      uint32_t t = tokens[0];
      version = fmt::format("{}_{}_{}", (t >> 16) == 0xFFFE ? "vs" : (t >> 16) == 0xFFFF ? "ps" : "?", (t >> 8) & 0xFF, t & 0xFF);
    }
    value = fmt::format("object {}: {} ({} bytes)", s.value.objects.empty() ? 0 : s.value.objects[0], version,
                        res->bytes.size());
  } else if (res && res->usage == 0 && s.type.cls != kClassObject) {
    value = fmt::format("expression ({} bytes)", res->bytes.size());
    std::vector<uint32_t> w(res->bytes.size() / 4);
    if (!w.empty()) std::memcpy(w.data(), res->bytes.data(), w.size() * 4);
    std::string why;
    auto text = DisassembleExpression(w, why);
    expression = text ? *text : "    // (malformed: " + why + ")\n";
  } else if (!res && s.value.objects.size() == 1 && (s.type.type == kTypeVertexShader || s.type.type == kTypePixelShader)) {
    value = fmt::format("NULL (object {})", s.value.objects[0]);
  } else {
    value = ValueText(b, s.type, s.value);
    if (info && info->values != StateEnum::None && s.value.dwords.size() == 1) {
      uint32_t x = s.value.dwords[0];
      std::string n = EnumName(info->values, x);
      if (n.empty() && x && (info->values == StateEnum::ColorWrite || info->values == StateEnum::Wrap)) {
        for (uint32_t bit = 1; bit && bit <= x; bit <<= 1) {  // flags: RED | GREEN | BLUE
          if (!(x & bit)) continue;
          std::string f = EnumName(info->values, bit);
          if (f.empty()) {
            n.clear();
            break;
          }
          n += (n.empty() ? "" : " | ") + f;
        }
      }
      if (!n.empty()) value = n + " (" + value + ")";
    }
  }
  return name + " = " + value;
}

// The state line and, under it, its expression code indented by `indent` more.
std::string StateLines(const Binary& b, const State& s, const Resource* res, bool inSampler, const std::string& indent) {
  std::string expression;
  std::string out = indent + StateText(b, s, res, inSampler, expression) + ";\n";
  size_t at = 0;
  while (at < expression.size()) {
    size_t nl = expression.find('\n', at);
    if (nl == std::string::npos) nl = expression.size();
    out += indent + expression.substr(at, nl - at) + "\n";
    at = nl + 1;
  }
  return out;
}

}  // namespace

std::string Listing(const Binary& b) {
  std::string out = "// fx_2_0 effect (D3DX9 effect binary, tag 0xFEFF0901)\n";
  out += fmt::format("// parameters: {}, techniques: {}, objects: {}, unstructured data: {} bytes\n",
                     b.parameters.size(), b.techniques.size(), b.objectCount, b.unstructuredSize);
  out += "\n// parameters\n";
  for (size_t i = 0; i < b.parameters.size(); ++i) {
    const Parameter& p = b.parameters[i];
    std::string line = (p.flags & 1 ? "shared " : "") + TypeText(p.type) + " " + p.type.name;
    if (p.type.elements) line += fmt::format("[{}]", p.type.elements);
    if (!p.type.semantic.empty()) line += " : " + p.type.semantic;
    bool sampler = p.type.type >= kTypeSampler && p.type.type <= kTypeSamplerCube;
    if (!sampler) line += " = " + ValueText(b, p.type, p.value);
    out += line + fmt::format(";  // {}\n", kClassNames[std::min<uint32_t>(p.type.cls, 5)]);
    AnnotationsText(b, p.annotations, "    ", out);
    for (size_t s = 0; s < p.value.samplerStates.size(); ++s) {
      const Resource* res = nullptr;
      for (const Resource& r : b.resources)
        if (r.technique == kNoTechnique && r.index == i && r.state == s) res = &r;
      out += StateLines(b, p.value.samplerStates[s], res, true, "    ");
    }
  }
  struct Shader {
    std::string label;
    const Resource* res;
  };
  std::vector<Shader> shaders;
  for (size_t t = 0; t < b.techniques.size(); ++t) {
    const Technique& tech = b.techniques[t];
    out += fmt::format("\ntechnique {}\n", tech.name.empty() ? "<unnamed>" : tech.name);
    AnnotationsText(b, tech.annotations, "  ", out);
    for (size_t p = 0; p < tech.passes.size(); ++p) {
      const Pass& pass = tech.passes[p];
      out += fmt::format("  pass {}\n", pass.name.empty() ? "<unnamed>" : pass.name);
      AnnotationsText(b, pass.annotations, "    ", out);
      for (size_t s = 0; s < pass.states.size(); ++s) {
        const Resource* res = nullptr;
        for (const Resource& r : b.resources)
          if (r.technique == t && r.index == p && r.state == s) res = &r;
        out += StateLines(b, pass.states[s], res, false, "    ");
        bool shader = pass.states[s].type.type == kTypeVertexShader || pass.states[s].type.type == kTypePixelShader;
        if (res && res->usage == 0 && shader && !res->bytes.empty())
          shaders.push_back({fmt::format("technique {}, pass {}, {}", tech.name.empty() ? "<unnamed>" : tech.name,
                                         pass.name.empty() ? "<unnamed>" : pass.name,
                                         StateByOp(pass.states[s].operation)->name),
                             res});
      }
    }
  }
  for (const Shader& s : shaders) {
    out += "\n// " + s.label + "\n";
    if (s.res->bytes.size() % 4) {
      out += "// (not a whole number of tokens)\n";
      continue;
    }
    std::vector<uint32_t> tokens(s.res->bytes.size() / 4);
    std::memcpy(tokens.data(), s.res->bytes.data(), s.res->bytes.size());
    isa::DecodeError err;
    auto prog = isa::Decode(tokens, err);
    if (!prog) {
      out += fmt::format("// (does not decode: token {}: {})\n", err.tokenOffset, err.message);
      continue;
    }
    out += isa::Disassemble(*prog);
    out += fmt::format("// approximately {} instruction slots used\n", isa::CountSlots(*prog).Total());
  }
  return out;
}

}  // namespace hlslc::effect
