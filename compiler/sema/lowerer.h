// Internal: the state of lowering one entry point. Split across lower.cpp (declarations, statements,
// conversions), lower_expr.cpp (expressions) and intrinsics.cpp (intrinsic functions).
#pragma once
#include <deque>
#include <functional>
#include <map>
#include <unordered_map>

#include "compiler/sema/sema.h"
#include "compiler/sema/types.h"

namespace hlslc::sema {

using Comp = ir::CompRef;

struct Val {
  Type type;
  std::vector<Comp> comps;  // flattened scalars (matrices row by row)
  int object = -1;          // sampler: uniform index; a struct uniform with sampler members (or a member struct
                            // of one): its sampler part, plus (k << kObjectMemberShift) for its first sampler k
  bool IsError() const { return type.IsError(); }
};

// Val::object of a sampler member k of a struct uniform's sampler part: part + (k << kObjectMemberShift)
constexpr int kObjectMemberShift = 16;
// Val::object of a sampler variable that flow control on a run-time value (an if, a loop) assigned another
// sampler: which one it holds is not known while lowering, so sampling it is X3512.
constexpr int kAmbiguousObject = -2;
// The number of sampler members (at any depth) in a struct type, as ir::Uniform::samplerMembers counts them.
int SamplerLeaves(const Type& t);

struct Var {
  Type type;
  std::vector<Comp> comps;
  bool isConst = false;
  int object = -1;
  // Where the variable lives: `born` is the number of branch journals open when it was declared (journals
  // opened later record its writes), `level` its scope (statics last), `name` its name (IR variable names).
  int born = 0;
  int level = 0;
  std::string name;
};

// The values of the variables a branch writes, as they were before the branch (first write only).
struct Journal {
  std::vector<std::pair<Var*, std::pair<std::vector<Comp>, int>>> saved;  // var -> (comps, object) before
  std::unordered_map<const Var*, size_t> seen;
  std::unordered_map<const Var*, bool> objectChanged;  // sampler variables assigned another sampler in the region
};

// for (int i = A; i < N; i++) with A constant, N constant or an int uniform, and a step of i++ / ++i / i += k
// (structured.cpp)
struct CounterLoop {
  std::string var;
  int start = 0, step = 1;
  int trip = -1;                     // constant trip count
  const ast::Expr* bound = nullptr;  // i < bound
  bool inclusive = false;
};
std::optional<CounterLoop> MatchCounter(const ast::Stmt& s);

struct LValue {
  Var* var = nullptr;
  std::vector<int> indices;  // components of var written
  Type type;
  // a write through a run-time index: dynCount elements of dynStride components (dynAll: all their components);
  // dynOffsets: the components of the element written, in the order of `indices` (a[j].y = v writes offset 1)
  Comp dynIndex{0, 0};
  int dynCount = 0, dynStride = 0;
  std::vector<int> dynAll;
  std::vector<int> dynOffsets;
};

class Lowerer {
 public:
  Lowerer(const ast::TranslationUnit& unit, const EntryRequest& req, DiagEngine& diags);
  std::optional<ir::Function> Run();
  // The loops fxc could not unroll in an earlier run, kept as loops in this one (LowerEntry, flow_choice.cpp),
  // and the ones this run could not unroll (X3511) that the profile can keep.
  void KeepLoops(std::vector<const ast::Stmt*> loops) { keptLoops_ = std::move(loops); }
  const std::vector<const ast::Stmt*>& UnrollFailures() const { return unrollFailed_; }
  // EntryRequest::unrollPass (unroll_loop.cpp): the loops left to sema's unrolling (found in earlier runs), whether
  // this run emitted a loop for opt::Unroll, and the ones it found it cannot (a decision that may differ)
  void OldUnroll(std::vector<const ast::Stmt*> loops) { oldUnroll_ = std::move(loops); }
  bool UsedUnrollPass() const { return usedUnrollPass_; }
  const std::vector<const ast::Stmt*>& UnrollRejected() const { return unrollRejected_; }

  // ---- lower.cpp ----
  Type ResolveType(const std::string& name, const SourceLoc& loc, bool rowMajorDefault, uint32_t mods);
  Type DeclType(const ast::VarDecl& d);  // resolved type including the array dimension
  int ArraySize(const ast::VarDecl& d);
  Type WithDims(Type elem, int first, const std::vector<ast::ExprPtr>& inner);  // -1 not an array; a constant-expression dimension evaluated (X3058)
  void DeclareLocal(const ast::VarDecl& d);
  void Statement(const ast::Stmt& s);
  Val Convert(Val v, const Type& to, const SourceLoc& loc, bool explicitCast, const char* context = nullptr);
  Val ConvertShape(Val v, const Type& to, const SourceLoc& loc, bool explicitCast, const char* context);
  Val ConvertBase(Val r, Base from, const Type& to, const SourceLoc& loc);
  Val InitializerFor(const ast::Expr& init, const Type& t, const SourceLoc& loc);
  std::vector<Comp> Flatten(const ast::Expr& e, bool& error);
  Val InlineCall(const ast::FuncDecl& f, const ast::Expr& call, const std::vector<Val>* evaluated = nullptr);
  const ast::FuncDecl* FindFunction(const std::string& name, const std::vector<Val>& args, const SourceLoc& loc,
                                    bool& found);
  Var* Lookup(const std::string& name);
  bool GlobalVal(const std::string& name, const SourceLoc& loc, Val& out);
  // A uniform of the constant table: a global, or a uniform entry-point parameter ("$name").
  struct UniformDecl {
    std::string name, typeText;
    uint32_t mods = 0;
    bool packRowMajor = false;
    std::string reg;
    SourceLoc regLoc, loc;
  };
  Val UniformValue(const UniformDecl& d, const Type& t, const SourceLoc& loc);

  // ---- lower_expr.cpp ----
  Val Expr(const ast::Expr& e);
  Val DynamicIndex(const ast::Expr& e, const Val& base, const Val& idx);
  std::optional<LValue> LExpr(const ast::Expr& e);
  void Store(const LValue& lv, const Val& v, const SourceLoc& loc);
  Val Binary(const std::string& op, Val a, Val b, const SourceLoc& loc);
  Val Member(Val base, const std::string& name, const SourceLoc& loc, std::vector<int>* picked);
  Type CommonType(const Type& a, const Type& b, const SourceLoc& loc, bool& ok);

  // ---- intrinsics.cpp (the tables: intrinsics_table.h; the math set: intrinsics_math.cpp) ----
  bool IsIntrinsic(const std::string& name) const;
  Val Intrinsic(const std::string& name, std::vector<Val>& args, const ast::Expr& call);
  Val IntrinsicImpl(const std::string& name, std::vector<Val>& args, const ast::Expr& call);  // the core rows
  Val HalfResult(Val r);  // a half call's result: typed half, its instructions partial (out parameters too)
  size_t callFirstInst_ = 0;  // first instruction an intrinsic call created (for _pp marking)
  bool intrinsicHalf_ = false;  // the current intrinsic call computes in half (no float argument)
  // ---- intrinsics_tex.cpp: tex1D/2D/3D/CUBE and their proj/bias/lod/grad forms, ddx/ddy/fwidth ----
  Val TexIntrinsic(const std::string& name, std::vector<Val>& args, const ast::Expr& call);

  // ---- value helpers ----
  ir::ValueId Materialize(const Val& v, const SourceLoc& loc);
  ir::ValueId MaterializeComps(const std::vector<Comp>& comps, const SourceLoc& loc);
  Val FromValue(ir::ValueId id, const Type& t);
  Val Splat(const Val& scalar, const Type& t);
  Val ConstVal(float f, const SourceLoc& loc, Base b = Base::Float);
  Val ConstVec(const std::vector<float>& v, const SourceLoc& loc);
  // nullopt for a value that is not a constant. Inside a loop left to opt::Unroll, a value that would be a constant
  // in sema's unrolling (it depends on the counter or on a variable the loop writes) rejects the loop, unless
  // `counterOk` (the caller handles a counter-only value: unroll_loop.cpp)
  // counterOk: a counter-only value is no decision (opt::Unroll folds it); loadOk: nor is one computed from values
  // the loop carries (Loads: opt::Unroll forwards the copies' Stores to them while copying), an if's condition
  std::optional<float> ConstScalar(const Val& v, bool counterOk = false, bool loadOk = false);
  template <class F>
  Val Chunked(std::initializer_list<const Val*> ops, const Type& t, F&& one);
  Val Map(ir::Op op, const Val& a, const SourceLoc& loc);  // component-wise unary
  Val Map2(ir::Op op, const Val& a, const Val& b, const SourceLoc& loc);
  Val Map3(ir::Op op, const Val& a, const Val& b, const Val& c, const SourceLoc& loc);
  Val PerScalar(ir::Op op, const Val& a, const SourceLoc& loc);  // scalar op applied to each component
  Val Bool(const Val& v, const SourceLoc& loc);                 // != 0 as 0/1
  Val Error() { return Val{}; }
  void NotSupported(const SourceLoc& loc, const std::string& what);

  const ast::TranslationUnit& unit_;
  EntryRequest req_;
  DiagEngine& diags_;
  ir::Function func_;
  ir::Builder b_{func_};
  std::deque<StructInfo> structs_;
  std::map<std::string, const StructInfo*> structByName_;
  std::unordered_map<std::string, const ast::VarDecl*> globals_;
  std::unordered_map<std::string, std::vector<const ast::FuncDecl*>> funcsByName_;  // declaration order
  std::map<std::string, int> uniformIndex_;
  std::map<std::pair<int, int>, ir::ValueId> uniformRegs_;
  std::map<std::string, Var> statics_;
  std::vector<std::map<std::string, Var>> scopes_;
  std::vector<const ast::FuncDecl*> callStack_;
  // Inlining is bounded as unrolling is (lower_flow.cpp): past kMaxInlinedCalls calls, or with the function past
  // 2^18 instructions, a call is X5608 (a call tree doubling at each of 24 levels ran out of memory after 11 s)
  static constexpr size_t kMaxInlinedCalls = size_t(1) << 18, kMaxInlinedInsts = size_t(1) << 18;
  size_t inlinedCalls_ = 0;
  bool inlineLimitReported_ = false;
  // Exits in flattened code (break, continue, early return): each is a hidden 0/1 variable ("$brk", "$cont",
  // "$retf") that the exit sets; the statements after an exit that may have happened run guarded by "no exit
  // yet" (an If [Flatten]), so opt::Flatten merges them like any other variable.
  struct Mirror {
    Var* var = nullptr;
    int irVar = -1;  // ir::Function::vars index
  };
  struct LoopCtx {
    Var* brk = nullptr;
    Var* cont = nullptr;  // of the current iteration
    bool structured = false;       // an ir Loop (keepFlowControl, or opt::Unroll's), not unrolled here
    std::vector<Mirror> mirrors;   // its variables, stored before a Break
    int flatBase = 0;              // flatDepth_ at the loop (more: inside an If [Flatten])
    // An unrolled iteration that runs only where no break or return happened yet (a run-time exit): a constant
    // array index out of bounds there (X3504 elsewhere) means the iteration cannot run, so the loop ends before
    // it (fxc bounds `for (i = 0; i < N; i++) K[i]` by K's size); `outOfBounds` is set by the index.
    bool uncertain = false;
    bool outOfBounds = false;
  };
  // The state an unrolled iteration starts from, to drop the iteration (LoopCtx::outOfBounds).
  struct IterationSnapshot {
    std::vector<std::pair<Var*, std::pair<std::vector<Comp>, int>>> vars;
    std::vector<size_t> journalSizes;
    std::vector<Comp> guardKey;
    size_t insts = 0, irVars = 0, loops = 0;
  };
  IterationSnapshot TakeSnapshot();
  void RestoreSnapshot(const IterationSnapshot& snap);
  // At a constant index out of bounds: true when an enclosing unrolled iteration may not run (it is then marked to
  // be dropped and the index reads zeros), false when the index is an error (X3504).
  bool IndexEndsLoop();
  // The names a statement may assign (structured.cpp), for the IR variables around a structured construct.
  struct WriteSet {
    std::vector<std::string> names;
    bool callsUser = false;
  };
  // The names every statement list assigns (CollectWrites, deduplicated), once per list: the guards after each
  // exit in a list mirror the writes of the whole list (an over-approximation, as CollectWrites is), so n exits
  // in a list cost one scan of it, not n.
  std::unordered_map<const std::vector<ast::StmtPtr>*, WriteSet> listWrites_;
  int guardDepth_ = 0;        // Guarded blocks open now (X3095 past 1024)
  bool guardTooDeep_ = false;  // reported once
  // inlining state of the innermost function
  struct Frame {
    Val ret;
    bool returned = false;
    Type retType;
    Var* retVal = nullptr;   // "$ret" (non-void functions)
    Var* retFlag = nullptr;  // "$retf"
    std::vector<LoopCtx> loops;
    std::vector<Comp> guardKey;  // the exit flags' values under which the current statements already run
    int structBase = 0;          // structDepth_ when the function was entered
  };
  void BeginFrame(const Type& retType, const SourceLoc& loc);  // pushes a frame and its hidden variables
  Frame EndFrame(const std::string& name, const SourceLoc& loc);  // pops it; ret/returned from the variables
  std::deque<Frame> frames_;  // a deque: references to a frame stay valid while calls push more frames
  std::vector<Journal> journals_;  // open branches (StructuredIf restores what they wrote), innermost last
  void Declared(Var& v, const std::string& name, int level) {
    v.born = int(journals_.size());
    v.level = level;
    v.name = name;
  }
  int loopDepth_ = 0;

  // ---- flattened control flow (lower_flow.cpp) ----
  Comp Underlying(Comp c);               // through swizzles and composes to the computed component
  std::vector<Comp> ExitKey();          // current values of the exit flags that stop the innermost statements
  Val ExitFlag(const SourceLoc& loc);   // OR of those flags (0/1 scalar)
  bool Dead();                          // an exit certainly happened (the flags are the constant 1)
  // fn under "no exit yet": an If [Flatten] on 1 - exit flag over the variables `writes` names; a kept If where
  // StructuredGuards() (/Gfp, dynamic flow control) and `keepable` (not the guards inside an unrolled loop)
  void Guarded(const SourceLoc& loc, const std::function<void()>& fn, const WriteSet& writes, bool keepable = true);
  void StatementList(const std::vector<ast::StmtPtr>& body, size_t from);
  void Loop(const ast::Stmt& s);
  Var* HiddenVar(const std::string& name, const Type& t, const SourceLoc& loc);
  void SetFlag(Var* v, const SourceLoc& loc);
  Val Trunc(const Val& v, const SourceLoc& loc);  // float -> int: toward zero

  // ---- structured control flow (structured.cpp; the ifs and loops flow_choice.cpp keeps) ----
  void CollectWrites(const ast::Expr& e, WriteSet& w);
  void CollectWrites(const ast::Stmt& s, WriteSet& w);
  std::vector<Mirror> Track(const WriteSet& w);
  void StoreMirrors(const std::vector<Mirror>& ms, const SourceLoc& loc);
  void LoadMirrors(const std::vector<Mirror>& ms, const SourceLoc& loc);
  void Marker(ir::Op op, std::vector<ir::ValueId> args, int param, const SourceLoc& loc);
  void CloseBlock(size_t openedAt);
  bool CheckMirrored(const Journal& j, const std::vector<Mirror>& ms, const SourceLoc& loc);
  // hint Branch: kept as D3D9 flow control; Flatten: opt::Flatten turns it into selects
  void StructuredIf(const Val& cond, const std::function<void()>& thenFn, const std::function<void()>* elseFn,
                    const WriteSet& writes, const SourceLoc& loc, ir::FlowHint hint = ir::FlowHint::Branch);
  bool StructuredLoop(const ast::Stmt& s, bool unroll = false);
  void StructuredBreak(const ast::Stmt& s);
  bool WantsStructuredLoop(const ast::Stmt& s);
  bool IsBoolUniform(const Val& v);
  bool UniformTripCount(const ast::Stmt& s);  // for (int i = 0; i < n; i++), n an int uniform

  // ---- which ifs and loops stay flow control (flow_choice.cpp; docs/flow-control.md) ----
  bool KeepIf(const ast::Stmt& s, const Val& cond);  // [branch] the profile cannot keep: X3554 warning, flattened
  bool KeepLoop(const ast::Stmt& s);                 // [loop] the profile cannot keep: X3531
  bool StructuredGuards() const;                     // exit guards ("no exit yet") as structured ifs
  void UnrollFailed(const ast::Stmt& s);             // X3511 on s: remember it when the profile can keep it
  std::vector<const ast::Stmt*> keptLoops_, unrollFailed_;

  // ---- loops left to opt::Unroll (unroll_loop.cpp; EntryRequest::unrollPass) ----
  // A counted loop with a constant trip and no continue/return becomes Loop (hint Unroll) ... EndLoop; the
  // decisions sema's unrolling takes on the counter's constant value are taken on counter-only values instead:
  // an if becomes a structured If (hint Flatten) that opt::Unroll folds, ?: and run-time index selects are Lrps
  // marked as selects (ir::kLrpPick, kLrpSelect), a uniform index a UniformIndexed that opt::Unroll folds.
  bool UnrollInPass(const ast::Stmt& s);
  enum : int { kDepCounter = 1, kDepLoad = 2, kDepOther = 4 };
  int LoopDependence(ir::ValueId v);      // kDep* bits: what v depends on inside the outermost such loop
  bool CounterOnly(ir::ValueId v) { return !unrollStack_.empty() && LoopDependence(v) == kDepCounter; }
  void UnrollDecision(ir::ValueId v, bool counterOk, bool loadOk = false);  // ConstScalar's hook
  void RejectUnroll();                                  // the outermost such loop goes to sema's unrolling
  // true when the counter-only scalar v is an integer in [lo, hi) in every iteration (else the loop is rejected)
  bool CounterInRange(Comp v, int lo, int hi);
  void MarkSelects(size_t from, int kind);  // Lrps from `from` on whose weight is counter-only get param `kind`
  struct UnrollFrame {
    const ast::Stmt* stmt;
    size_t start;  // the Loop marker: values before it are loop-invariant
  };
  std::vector<UnrollFrame> unrollStack_;
  std::vector<const ast::Stmt*> oldUnroll_, unrollRejected_;
  bool usedUnrollPass_ = false;
  int unrollTrip_ = 0;      // UnrollInPass's trip count, for StructuredLoop
  bool counterIf_ = false;  // the next StructuredIf is on a counter-only condition (its breaks are Breaks)
  std::unordered_map<const Var*, int> irVarOf_;
  int structDepth_ = 0;
  int flatDepth_ = 0;  // open If [Flatten] blocks (a break inside one sets the flag: no Break marker)
};

int RegistersFor(const Type& t, bool rowMajor);
Type ArrayOf(const Type& elem, int n);
const Type& Innermost(const Type& t);
int Elements(const Type& t);  // float a[2][3]: 6; 1 for a non-array  // the element type of an array of arrays; t itself for a non-array

}  // namespace hlslc::sema
