// FXLC expressions: the code d3dx9 runs to compute a state's value from effect parameters (AlphaRef = Ref * 2).
// docs/effects.md "Expressions" is the layout and its source (Wine's d3dx9 preshader.c reader).
//
//   CompileExpression   a state's value expression over numeric parameters -> the expression blob (a version
//                       token 0x46580200, CTAB, CLIT and FXLC comments, the end token), scalar instructions that
//                       leave the value in output registers oc0.x, oc0.y, ...
//   DisassembleExpression  the blob -> a listing (inputs, literals, instructions), every count and offset checked
// No exceptions, no global state.
#pragma once
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "compiler/effect/effect.h"
#include "compiler/parse/ast.h"

namespace hlslc::effect {

inline constexpr uint32_t kExpressionVersion = 0x46580200u;  // D3DXFXL_VERSION(2, 0): 'F' 'X' 2.0

// A parameter an expression may read: its typedef (numeric, not an array), or null for any other name.
using ParameterLookup = std::function<const TypeDesc*(const std::string& name)>;
// An enumeration value name of the state (Ident -> number), or nullopt.
using ValueNameLookup = std::function<std::optional<uint32_t>(const std::string& name)>;

struct ExpressionError {
  SourceLoc loc;
  std::string what;  // "the operator '%'": completes "not supported by hlslc: ... in a state expression"
};

// The blob for `e` with exactly `components` result components (a scalar result is repeated; 0: as many as `e`
// has, and `components` is set to that); nullopt with
// `error` at the part that cannot be encoded (an unknown name, a non-numeric parameter, an unsupported operator).
std::optional<std::vector<uint32_t>> CompileExpression(const ast::Expr& e, uint32_t& components,
                                                       const ParameterLookup& params, const ValueNameLookup& names,
                                                       ExpressionError& error);

// The listing of an expression blob ("    mul r0.x, c0.x, (2)" lines after the inputs and literals); nullopt
// with `error` when the blob is malformed.
std::optional<std::string> DisassembleExpression(std::span<const uint32_t> blob, std::string& error);

}  // namespace hlslc::effect
