#include "compiler/parse/ast.h"

namespace hlslc::ast {

namespace {

bool Flatten(const Expr& e, std::vector<double>& out, size_t maxCount, int depth) {
  if (depth > 64 || out.size() > maxCount) return false;
  switch (e.kind) {
    case ExprKind::IntLit: out.push_back(double(e.ival)); break;
    case ExprKind::BoolLit: out.push_back(e.ival ? 1 : 0); break;
    case ExprKind::FloatLit: out.push_back(e.fval); break;
    case ExprKind::Unary: {
      if (e.args.size() != 1 || !e.args[0] || (e.op != "-" && e.op != "+")) return false;
      size_t at = out.size();
      if (!Flatten(*e.args[0], out, maxCount, depth + 1)) return false;
      if (e.op == "-")
        for (size_t i = at; i < out.size(); ++i) out[i] = -out[i];
      break;
    }
    case ExprKind::InitList:
    case ExprKind::Construct:
      for (const auto& a : e.args)
        if (!a || !Flatten(*a, out, maxCount, depth + 1)) return false;
      break;
    default: return false;
  }
  return out.size() <= maxCount;
}

}  // namespace

bool FlattenLiterals(const Expr& e, std::vector<double>& out, size_t maxCount) { return Flatten(e, out, maxCount, 0); }

}  // namespace hlslc::ast
