// HLSL types as sema sees them.
#pragma once
#include <memory>
#include <string>
#include <vector>

namespace hlslc::sema {

enum class Base : uint8_t { Void, Bool, Int, Uint, Half, Float, Double, Sampler, Texture, String, Struct, Error };
enum class Class : uint8_t { Scalar, Vector, Matrix, Struct, Array, Object, Void, Error };

struct StructInfo;

struct Type {
  Class cls = Class::Error;
  Base base = Base::Error;
  int rows = 1, cols = 1;  // vector: cols = size; matrix: rows x cols
  int arrayLen = 0;
  std::shared_ptr<const Type> elem;  // arrays
  const StructInfo* st = nullptr;
  int samplerDim = 2;  // 1, 2, 3, 4 = cube
  bool isConst = false;

  static Type Scalar(Base b) { return Make(Class::Scalar, b, 1, 1); }
  static Type Vector(Base b, int n) { return n == 1 ? Scalar(b) : Make(Class::Vector, b, 1, n); }
  static Type Matrix(Base b, int r, int c) { return Make(Class::Matrix, b, r, c); }
  static Type Error() { return {}; }
  static Type Void() { return Make(Class::Void, Base::Void, 1, 1); }
  static Type Make(Class cl, Base b, int r, int c) {
    Type t;
    t.cls = cl;
    t.base = b;
    t.rows = r;
    t.cols = c;
    return t;
  }
  bool IsNumeric() const { return cls == Class::Scalar || cls == Class::Vector || cls == Class::Matrix; }
  bool IsError() const { return cls == Class::Error; }
  int Components() const;  // scalar components when flattened
  std::string Name() const;
  bool SameAs(const Type& o) const;
};

struct Field {
  std::string name;
  Type type;
  std::string semantic;
  int offset = 0;  // component offset in the flattened struct
  int major = -1;  // a matrix member's layout in a uniform: 1 row_major, 0 column_major, -1 the uniform's
};

struct StructInfo {
  std::string name;
  std::vector<Field> fields;
  int components = 0;
};

// "float4x4", "half3", "sampler2D" -> type; Error when the name is not a builtin.
Type BuiltinType(const std::string& name);

}  // namespace hlslc::sema
