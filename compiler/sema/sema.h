// Semantic analysis and lowering: resolves names and types with HLSL's rules, inlines user functions, unrolls
// constant loops, flattens if/else into selects, and produces the IR of one entry point.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "compiler/ir/ir.h"
#include "compiler/parse/ast.h"

namespace hlslc::sema {

struct EntryRequest {
  std::string name;
  isa::ShaderType stage = isa::ShaderType::Pixel;
  std::string profile;       // for messages (invalid ps_2_0 output semantic ...)
  int shaderMajor = 2;       // vs_3_0 / ps_3_0 use dcl'd o#/v# registers
  SourceLoc requestLoc;      // where the entry was named (technique pass), for X3501
  bool rowMajorDefault = false;  // /Zpr
  const std::vector<ast::ExprPtr>* uniformArgs = nullptr;  // compile vs_2_0 VS(true, 2)
  bool keepFlowControl = false;  // opt::Target::keepFlowControl: emit If/Loop (ir.h "Structure") where fxc branches
  bool hasLoops = true;          // the profile has rep/loop (Profile::flow > 0): else [loop] is X3531
  bool dynamicFlow = true;       // opt::Target::dynamicFlow: false (vs_2_0 static flow control) keeps only ifs on
                                 // bool uniforms and counted loops without break/return; the rest is flattened
};

std::optional<ir::Function> LowerEntry(const ast::TranslationUnit& unit, const EntryRequest& request, DiagEngine& diags);

}  // namespace hlslc::sema
