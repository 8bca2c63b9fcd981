// Internal to hlslc_parse: the desugaring of a parsed `switch` into ifs (and, where that cannot be done, a loop
// that runs once), compiler/parse/switch_lower.cpp. The parser (parser.cpp, Switch) reads the sections; this
// builds the statements.
#pragma once
#include <string>
#include <vector>

#include "compiler/parse/ast.h"

namespace hlslc::parse_detail {

struct SwitchSection {
  std::vector<ast::ExprPtr> values;  // the case labels (none for a section that is only `default:`)
  bool isDefault = false;
  SourceLoc loc;
  std::vector<ast::StmtPtr> body;
};

struct SwitchParts {
  ast::ExprPtr selector;
  std::vector<SwitchSection> sections;
  bool haveDefault = false;
  SourceLoc loc;  // the `switch` keyword
  int id = 0;     // distinct per switch of the unit: names the hidden variables ($swN, $swonN, ...)
};

// Rewrites `s` (the statement node the switch was parsed into) as the switch's lowering and returns it.
ast::StmtPtr LowerSwitch(SwitchParts parts, ast::StmtPtr s);

}  // namespace hlslc::parse_detail
