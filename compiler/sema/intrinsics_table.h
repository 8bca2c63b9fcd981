// Internal: the intrinsic functions as data. Each row gives the name, the argument counts, the argument rule,
// the profiles that can compute it and the lowering. intrinsics.cpp holds the core rows (and looks a call up in
// every table), intrinsics_math.cpp the rest of the math set (trigonometry, rounding, classification, ...),
// intrinsics_tex.cpp sampling (tex1D ... texCUBEgrad) and derivatives (ddx, ddy, fwidth).
// A new intrinsic is one row in one of the tables plus its lowering function (docs/architecture.md, "How to add
// ...", and "Intrinsics" for the expansions).
#pragma once
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace hlslc::ast {
struct Expr;
}

namespace hlslc::sema {

class Lowerer;
struct Val;

// Which arguments the call takes.
enum class IntrinsicArgs : uint8_t {
  Numeric,       // every argument numeric (scalar, vector or matrix)
  SamplerFirst,  // a sampler, then numeric coordinates
  NumericOut,    // numeric, the trailing arguments (past IntrinsicDef::inArgs) are out parameters (l-values)
};

// The profiles that can compute the intrinsic. Elsewhere the call is fxc's error for that profile (X4532 "cannot
// map expression to ... instruction set"), never an undeclared identifier.
enum class IntrinsicProfile : uint8_t {
  Any,
  NoPs1,  // needs arithmetic ps_1_x lacks (frc, rcp, rsq, exp, log, pow): ps_2_0+ and every vertex shader
};

struct IntrinsicCall {
  Lowerer& L;
  const std::string& name;
  std::vector<Val>& args;
  const ast::Expr& call;
};

using IntrinsicLowering = Val (*)(IntrinsicCall&);

struct IntrinsicDef {
  const char* name;
  uint8_t minArgs, maxArgs;
  IntrinsicArgs args;
  IntrinsicProfile profile;
  IntrinsicLowering lower;
  uint8_t inArgs = 0;  // NumericOut: the number of leading (in) arguments
};

std::span<const IntrinsicDef> CoreIntrinsics();  // intrinsics.cpp
std::span<const IntrinsicDef> MathIntrinsics();  // intrinsics_math.cpp
std::span<const IntrinsicDef> TexIntrinsics();   // intrinsics_tex.cpp
const IntrinsicDef* FindIntrinsic(std::string_view name);

}  // namespace hlslc::sema
