// The syntax tree. Nodes own their children; every node has a source location. Types are kept as names here
// (float4x4, VS_OUTPUT) and resolved by sema.
#pragma once
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "compiler/support/diag.h"

namespace hlslc::ast {

enum Modifier : uint32_t {
  kStatic = 1, kConst = 2, kUniform = 4, kExtern = 8, kShared = 16, kVolatile = 32, kRowMajor = 64,
  kColumnMajor = 128, kIn = 256, kOut = 512, kInline = 1024, kPrecise = 2048,
};

enum class ExprKind {
  IntLit, FloatLit, BoolLit, StringLit, Ident, Unary, Binary, Assign, Ternary, Call, Construct, Cast, Member,
  Index, InitList, PreIncDec, PostIncDec,
};

struct Expr;
using ExprPtr = std::unique_ptr<Expr>;

struct Expr {
  ExprKind kind = ExprKind::IntLit;
  SourceLoc loc;
  std::string op;    // operator, identifier, member name, call name, construct/cast type name
  double fval = 0;   // FloatLit
  long long ival = 0;  // IntLit, BoolLit; Cast: the array length of (float[3]) v (-1: not 1..2^20), 0 for other casts
  bool halfLit = false;
  uint32_t height = 1;        // levels in this subtree (the parser bounds it: kMaxExprHeight)
  std::vector<ExprPtr> args;  // operands / call arguments / list elements
};

// A new expression node without operands (the parser and the switch lowering build every node through this).
inline ExprPtr MakeExpr(ExprKind k, SourceLoc loc, std::string op = {}) {
  auto e = std::make_unique<Expr>();
  e->kind = k;
  e->loc = std::move(loc);
  e->op = std::move(op);
  return e;
}

struct Annotation {
  std::string type, name;
  SourceLoc loc;
  ExprPtr value;
};

struct StateAssign {
  std::string name;
  int index = -1;
  SourceLoc loc;
  ExprPtr value;            // plain value (identifier, literal, expression)
  bool isRef = false;       // Texture = <ColorMap>;
  std::string refName;
  bool isCompile = false;   // VertexShader = compile vs_1_1 VS(args);
  std::string profile;
  SourceLoc profileLoc;
  std::string func;
  SourceLoc funcLoc;
  std::vector<ExprPtr> compileArgs;
  bool isAsm = false;       // VertexShader = asm { vs_2_0 ... };
  std::string asmText;      // the block's tokens as text, one source line per line
};

struct VarDecl {
  uint32_t mods = 0;
  std::string typeName;
  SourceLoc typeLoc;
  std::string name;
  SourceLoc loc;
  int arraySize = -1;  // -1: not an array
  ExprPtr arraySizeExpr;  // the dimension when it is not a literal (arraySize is then 1 until sema evaluates it)
  std::vector<ExprPtr> innerDims;  // float a[2][3]: the dimensions after the first ([3]), evaluated by sema
  std::string semantic;
  SourceLoc semLoc;
  std::string reg;  // register(c0)
  SourceLoc regLoc;
  std::vector<Annotation> annotations;
  ExprPtr init;
  bool samplerState = false;
  std::vector<StateAssign> states;  // sampler_state { ... }
  bool packRowMajor = false;        // #pragma pack_matrix in effect at the declaration
};

enum class StmtKind { Block, Decl, Expr, Return, If, For, While, Do, Break, Continue, Discard, Empty };

struct Stmt;
using StmtPtr = std::unique_ptr<Stmt>;

struct Stmt {
  StmtKind kind = StmtKind::Empty;
  SourceLoc loc;
  std::vector<VarDecl> decls;
  ExprPtr expr;  // Expr / Return value / If, While, Do, For condition
  ExprPtr step;  // For
  StmtPtr init;  // For
  std::vector<StmtPtr> body;  // Block statements; If: [then, else?]; loops: [body]
  std::string attr;           // the last attribute before the statement, lower case: unroll, loop, branch, flatten
  int attrArg = -1;           // [unroll(n)]
  SourceLoc attrLoc;
};

struct Param {
  uint32_t mods = 0;
  std::string typeName;
  SourceLoc typeLoc;
  std::string name;
  SourceLoc loc;
  int arraySize = -1;
  std::vector<ExprPtr> innerDims;  // float a[2][3]: [3]
  std::string semantic;
  SourceLoc semLoc;
  ExprPtr defaultValue;
  bool packRowMajor = false;
};

struct FuncDecl {
  std::string retType;
  SourceLoc retLoc;
  std::string name;
  SourceLoc loc;
  std::vector<Param> params;
  std::string semantic;
  SourceLoc semLoc;
  StmtPtr body;  // null for a prototype
};

struct StructDecl {
  std::string name;
  SourceLoc loc;
  std::vector<VarDecl> fields;
};

struct Pass {
  std::string name;
  SourceLoc loc;
  std::vector<Annotation> annotations;
  std::vector<StateAssign> states;
};

struct Technique {
  std::string name;
  SourceLoc loc;
  std::vector<Annotation> annotations;
  std::vector<Pass> passes;
};

struct Typedef {
  std::string name, typeName;
  SourceLoc loc;
};

enum class TopKind { Var, Struct, Func, Technique, Typedef };

struct TopLevel {
  TopKind kind;
  size_t index;  // into the matching vector of TranslationUnit
};

struct TranslationUnit {
  std::vector<VarDecl> vars;
  std::vector<StructDecl> structs;
  std::vector<FuncDecl> funcs;
  std::vector<Technique> techniques;
  std::vector<Typedef> typedefs;
  std::vector<TopLevel> order;
};

// The numbers of a constant initializer (literals, +/- of them, initializer lists and constructors of them), in
// order: float3 Atten = {1, -0.5, 0} gives 1, -0.5, 0. False for anything else, past `maxCount` numbers or
// nested deeper than 64. Default values for the scene binder, reflection and the playground's controls.
bool FlattenLiterals(const Expr& e, std::vector<double>& out, size_t maxCount = SIZE_MAX);

}  // namespace hlslc::ast
