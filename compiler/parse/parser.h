#pragma once
#include <vector>

#include "compiler/parse/ast.h"
#include "compiler/pp/token.h"

namespace hlslc {

// Recursive-descent parser. Reports X3000 syntax errors and resynchronises at ';' and '}', so one run reports
// several errors.
ast::TranslationUnit Parse(const std::vector<Token>& tokens, DiagEngine& diags);

// float, float4, half3x3, sampler2D, ...: names the parser treats as types.
bool IsBuiltinTypeName(const std::string& name);

}  // namespace hlslc
