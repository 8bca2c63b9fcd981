#include "compiler/sema/types.h"

#include <fmt/format.h>

#include <string_view>
#include <utility>

namespace hlslc::sema {

int Type::Components() const {
  switch (cls) {
    case Class::Scalar: return 1;
    case Class::Vector: return cols;
    case Class::Matrix: return rows * cols;
    case Class::Struct: return st ? st->components : 0;
    case Class::Array: return arrayLen * (elem ? elem->Components() : 0);
    default: return 0;
  }
}

static const char* BaseName(Base b) {
  switch (b) {
    case Base::Void: return "void";
    case Base::Bool: return "bool";
    case Base::Int: return "int";
    case Base::Uint: return "uint";
    case Base::Half: return "half";
    case Base::Float: return "float";
    case Base::Double: return "double";
    case Base::Sampler: return "sampler";
    case Base::Texture: return "texture";
    case Base::String: return "string";
    case Base::Struct: return "struct";
    case Base::Error: return "<error>";
  }
  return "?";
}

std::string Type::Name() const {
  std::string prefix = isConst ? "const " : "";
  switch (cls) {
    case Class::Scalar: return prefix + BaseName(base);
    case Class::Vector: return prefix + fmt::format("{}{}", BaseName(base), cols);
    case Class::Matrix: return prefix + fmt::format("{}{}x{}", BaseName(base), rows, cols);
    case Class::Struct: return prefix + "struct " + (st ? st->name : "?");
    case Class::Array: {  // float[2][3]: the outer dimension first, as declared
      std::string dims;
      const Type* t = this;
      for (; t->cls == Class::Array && t->elem; t = t->elem.get()) dims += fmt::format("[{}]", t->arrayLen);
      return prefix + (t->cls == Class::Array ? std::string("?") : t->Name()) + dims;
    }
    case Class::Object:
      if (base == Base::Sampler)
        return samplerDim == 4 ? "samplerCUBE" : samplerDim == 2 ? "sampler2D" : fmt::format("sampler{}D", samplerDim);
      return BaseName(base);
    case Class::Void: return "void";
    case Class::Error: return "<error>";
  }
  return "?";
}

bool Type::SameAs(const Type& o) const {
  if (cls != o.cls) return false;
  switch (cls) {
    case Class::Struct: return st == o.st;
    case Class::Array: return arrayLen == o.arrayLen && elem && o.elem && elem->SameAs(*o.elem);
    case Class::Scalar:
    case Class::Vector:
    case Class::Matrix: return rows == o.rows && cols == o.cols;
    default: return base == o.base;
  }
}

Type BuiltinType(const std::string& name) {
  // Compared as string_views (the size first, no strlen, no substring copies): asked of every declaration's type.
  const std::string_view n = name;
  if (n == "void") return Type::Void();
  if (n == "string") return Type::Make(Class::Object, Base::String, 1, 1);
  if (n.starts_with("texture") || n.starts_with("Texture")) return Type::Make(Class::Object, Base::Texture, 1, 1);
  if (n.starts_with("sampler") || n == "SamplerState") {
    Type t = Type::Make(Class::Object, Base::Sampler, 1, 1);
    if (n == "sampler1D") t.samplerDim = 1;
    else if (n == "sampler3D") t.samplerDim = 3;
    else if (n == "samplerCUBE") t.samplerDim = 4;
    else t.samplerDim = 2;
    return t;
  }
  static constexpr std::pair<std::string_view, Base> kBases[] = {
      {"min16float", Base::Half}, {"min10float", Base::Half}, {"min16int", Base::Int}, {"min12int", Base::Int},
      {"min16uint", Base::Uint}, {"float", Base::Float}, {"half", Base::Half}, {"double", Base::Double},
      {"int", Base::Int}, {"uint", Base::Uint}, {"dword", Base::Uint}, {"bool", Base::Bool}};
  for (auto& [sv, base] : kBases) {
    if (!n.starts_with(sv)) continue;
    const std::string_view rest = n.substr(sv.size());
    if (rest.empty()) return Type::Scalar(base);
    if (rest.size() == 1 && rest[0] >= '1' && rest[0] <= '4') return Type::Vector(base, rest[0] - '0');
    if (rest.size() == 3 && rest[1] == 'x' && rest[0] >= '1' && rest[0] <= '4' && rest[2] >= '1' && rest[2] <= '4')
      return Type::Matrix(base, rest[0] - '0', rest[2] - '0');
    return Type::Error();
  }
  return Type::Error();
}

}  // namespace hlslc::sema
