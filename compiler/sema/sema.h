// Semantic analysis and lowering: resolves names and types with HLSL's rules, inlines user functions, unrolls
// constant loops (the counted ones it leaves to opt::Unroll: EntryRequest::unrollPass), and produces the IR of one
// entry point: an if/else that does not stay flow control is an If [FlowHint::Flatten] that opt::Flatten turns
// into selects.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "compiler/ir/ir.h"
#include "compiler/parse/ast.h"

namespace hlslc::sema {

// Which ifs and loops stay D3D9 flow control where the profile has it (docs/flow-control.md, compiler/sema/
// flow_choice.cpp). Every policy honours [branch]/[loop] and [flatten]/[unroll], and keeps a loop that cannot be
// unrolled (X3511) as a loop where the profile can run it.
enum class FlowPolicy {
  Avoid,    // /Gfa: every other if flattened, every other loop unrolled
  Default,  // fxc's default: an if on a bool uniform is `if b#` in SM3 profiles, the rest as Avoid
  Prefer,   // /Gfp: every if on a condition the profile can branch on, every loop that does not fold, kept
};

struct EntryRequest {
  std::string name;
  isa::ShaderType stage = isa::ShaderType::Pixel;
  std::string profile;       // for messages (invalid ps_2_0 output semantic ...)
  int shaderMajor = 2;       // vs_3_0 / ps_3_0 use dcl'd o#/v# registers
  SourceLoc requestLoc;      // where the entry was named (technique pass), for X3501
  bool rowMajorDefault = false;  // /Zpr
  const std::vector<ast::ExprPtr>* uniformArgs = nullptr;  // compile vs_2_0 VS(true, 2)
  bool keepFlowControl = false;  // opt::Target::keepFlowControl: the profile has flow control; `flowPolicy` says
                                 // which ifs and loops become If/Loop (ir.h "Structure")
  FlowPolicy flowPolicy = FlowPolicy::Prefer;  // the driver passes the command line's (/Gfa, none, /Gfp)
  // Counted loops with a constant trip, no continue/return and breaks only on the counter are Loop (hint Unroll) for
  // opt::Unroll instead of being unrolled here (docs/architecture.md "Flattened control flow")
  bool unrollPass = false;
  bool dynamicFlow = true;       // opt::Target::dynamicFlow: false (vs_2_0 static flow control) keeps only ifs on
                                 // bool uniforms and counted loops without break/return; the rest is flattened
};

std::optional<ir::Function> LowerEntry(const ast::TranslationUnit& unit, const EntryRequest& request, DiagEngine& diags);

}  // namespace hlslc::sema
